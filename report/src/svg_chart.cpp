#include "vecusim/report/svg_chart.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include <fmt/format.h>

namespace vecusim::report {
namespace {

constexpr std::array<std::string_view, 8> palette{"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e",
                                                  "#9467bd", "#8c564b", "#e377c2", "#17becf"};
constexpr int margin_left = 64, margin_right = 16, margin_top = 28, margin_bottom = 40;
// Black and dashed: no series has it, and it still stands out from the curves in greyscale.
constexpr std::string_view marker_colour = "#000000";

std::string tick_label(double v, double step) {
  if (std::abs(v) < step * 1e-9) v = 0;
  return fmt::format("{:.6g}", v);
}

// The frame, ticks, labels and title; returns the mapping's plot area in the caller's terms.
struct Frame {
  double x0, x1, y0, y1;  // data range
  int left, right, top, bottom;
  double px(double x) const { return left + (x - x0) / (x1 - x0) * (right - left); }
  double py(double y) const { return bottom - (y - y0) / (y1 - y0) * (bottom - top); }
};

void draw_frame(std::string& svg, const Frame& f, const ChartStyle& style) {
  const auto xt = nice_ticks(f.x0, f.x1);
  const auto yt = nice_ticks(f.y0, f.y1);
  const double xs = xt.size() > 1 ? xt[1] - xt[0] : 1, ys = yt.size() > 1 ? yt[1] - yt[0] : 1;
  for (double y : yt) {
    if (y < f.y0 || y > f.y1) continue;
    svg += fmt::format(R"(<line x1="{}" y1="{:.1f}" x2="{}" y2="{:.1f}" stroke="#e4e4e4"/>)", f.left, f.py(y), f.right,
                       f.py(y));
    svg += fmt::format(R"(<text x="{}" y="{:.1f}" text-anchor="end" font-size="10">{}</text>)", f.left - 4, f.py(y) + 3,
                       tick_label(y, ys));
  }
  for (double x : xt) {
    if (x < f.x0 || x > f.x1) continue;
    svg += fmt::format(R"(<line x1="{:.1f}" y1="{}" x2="{:.1f}" y2="{}" stroke="#e4e4e4"/>)", f.px(x), f.top, f.px(x),
                       f.bottom);
    svg += fmt::format(R"(<text x="{:.1f}" y="{}" text-anchor="middle" font-size="10">{}</text>)", f.px(x),
                       f.bottom + 13, tick_label(x, xs));
  }
  svg += fmt::format(R"(<rect x="{}" y="{}" width="{}" height="{}" fill="none" stroke="#888"/>)", f.left, f.top,
                     f.right - f.left, f.bottom - f.top);
  if (!style.title.empty())
    svg += fmt::format(R"(<text x="{}" y="16" font-size="12" font-weight="bold">{}</text>)", f.left,
                       escape_html(style.title));
  if (!style.x_label.empty())
    svg += fmt::format(R"(<text x="{}" y="{}" text-anchor="middle" font-size="11">{}</text>)", (f.left + f.right) / 2,
                       f.bottom + 30, escape_html(style.x_label));
  if (!style.y_label.empty())
    svg += fmt::format(
        R"svg(<text x="12" y="{}" text-anchor="middle" font-size="11" transform="rotate(-90 12 {})">{}</text>)svg",
        (f.top + f.bottom) / 2, (f.top + f.bottom) / 2, escape_html(style.y_label));
}

std::string open_svg(const ChartStyle& style) {
  return fmt::format(R"(<svg xmlns="http://www.w3.org/2000/svg" width="{0}" height="{1}" viewBox="0 0 {0} {1}" )"
                     R"(font-family="sans-serif" role="img">)",
                     style.width, style.height);
}

}  // namespace

std::string escape_html(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::vector<double> nice_ticks(double low, double high, int target_count) {
  std::vector<double> ticks;
  if (!(high > low) || !std::isfinite(low) || !std::isfinite(high)) return ticks;
  const double raw = (high - low) / std::max(1, target_count);
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  double step = magnitude;
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * magnitude >= raw) {
      step = m * magnitude;
      break;
    }
  for (double t = std::ceil(low / step) * step; t <= high + step * 1e-9; t += step) ticks.push_back(t);
  return ticks;
}

int plot_columns(const ChartStyle& style) { return std::max(1, style.width - margin_right - margin_left); }

std::string line_chart(std::span<const Series> series, const ChartStyle& style) {
  ValueRange xr, yr;
  for (const Series& s : series) {
    for (double x : s.x) xr.add(x);
    for (double y : s.y) yr.add(y);
  }
  xr.settle();
  std::vector<ReducedSeries> reduced;
  for (const Series& s : series) {
    ColumnReducer r(xr.low, xr.high, plot_columns(style));
    const std::size_t n = std::min(s.x.size(), s.y.size());
    for (std::size_t i = 0; i < n; ++i) r.add(s.x[i], s.y[i]);
    reduced.push_back({s.label, r.columns()});
  }
  return line_chart(reduced, xr, yr, style);
}

std::string line_chart(std::span<const ReducedSeries> series, ValueRange xr, ValueRange yr, const ChartStyle& style,
                       std::span<const Marker> markers) {
  xr.settle();
  yr.settle();
  const double pad = (yr.high - yr.low) * 0.05;
  Frame f{xr.low,       xr.high,
          yr.low - pad, yr.high + pad,
          margin_left,  style.width - margin_right,
          margin_top,   style.height - margin_bottom};
  std::string svg = open_svg(style);
  draw_frame(svg, f, style);

  for (std::size_t k = 0; k < series.size(); ++k) {
    std::string points;
    for (const ColumnReducer::Column& c : series[k].columns) {
      for (std::size_t i = 0; i < 3; ++i) points += fmt::format("{:.1f},{:.1f} ", f.px(c.x_first), f.py(c.y[i]));
      points += fmt::format("{:.1f},{:.1f} ", f.px(c.x_last), f.py(c.y[3]));
    }
    svg += fmt::format(R"(<polyline fill="none" stroke="{}" stroke-width="1.3" points="{}"/>)",
                       palette[k % palette.size()], points);
  }
  for (const Marker& m : markers) {
    if (!(m.x >= f.x0 && m.x <= f.x1)) continue;  // NaN too
    // The line is thin and dashed; a wide transparent one over it is what the pointer finds,
    // so that the tooltip shows near the line and in its gaps too.
    const double x = f.px(m.x);
    svg += fmt::format(R"(<g class="marker" data-t="{}"><title>{}</title>)", m.x, escape_html(m.label));
    svg += fmt::format(R"(<line x1="{:.1f}" y1="{}" x2="{:.1f}" y2="{}" stroke="{}" stroke-dasharray="4 3"/>)", x,
                       f.top, x, f.bottom, marker_colour);
    svg += fmt::format(R"(<line x1="{:.1f}" y1="{}" x2="{:.1f}" y2="{}" stroke="transparent" stroke-width="7"/></g>)",
                       x, f.top, x, f.bottom);
  }
  if (series.size() > 1) {
    int x = f.left + 8;
    for (std::size_t k = 0; k < series.size(); ++k) {
      svg += fmt::format(R"(<rect x="{}" y="{}" width="10" height="3" fill="{}"/>)", x, f.top + 8,
                         palette[k % palette.size()]);
      svg += fmt::format(R"(<text x="{}" y="{}" font-size="10">{}</text>)", x + 13, f.top + 12,
                         escape_html(series[k].label));
      x += 24 + 6 * static_cast<int>(series[k].label.size());
    }
  }
  svg += "</svg>";
  return svg;
}

HistogramCounter::HistogramCounter(ValueRange range, int bins) : range_(range) {
  range_.settle();
  bins = std::max(1, bins);
  for (int i = 0; i <= bins; ++i) h_.edges.push_back(range_.low + (range_.high - range_.low) * i / bins);
  h_.counts.assign(static_cast<std::size_t>(bins), 0);
}

void HistogramCounter::add(double v) {
  if (!std::isfinite(v)) return;
  const auto bins = static_cast<double>(h_.counts.size());
  auto b = static_cast<std::size_t>((v - range_.low) / (range_.high - range_.low) * bins);
  ++h_.counts[std::min(b, h_.counts.size() - 1)];
}

Histogram make_histogram(std::span<const double> values, int bins) {
  ValueRange r;
  for (double v : values) r.add(v);
  HistogramCounter counter(r, bins);
  for (double v : values) counter.add(v);
  return counter.histogram();
}

std::string histogram_chart(std::span<const double> edges, std::span<const std::size_t> counts,
                            const ChartStyle& style) {
  std::size_t peak = 1;
  for (std::size_t c : counts) peak = std::max(peak, c);
  Frame f{edges.empty() ? 0 : edges.front(),
          edges.empty() ? 1 : edges.back(),
          0,
          static_cast<double>(peak) * 1.05,
          margin_left,
          style.width - margin_right,
          margin_top,
          style.height - margin_bottom};
  if (f.x1 <= f.x0) f.x1 = f.x0 + 1;
  std::string svg = open_svg(style);
  draw_frame(svg, f, style);
  for (std::size_t i = 0; i < counts.size() && i + 1 < edges.size(); ++i) {
    if (counts[i] == 0) continue;
    const double x = f.px(edges[i]), w = std::max(1.0, f.px(edges[i + 1]) - x - 1);
    const double y = f.py(static_cast<double>(counts[i]));
    svg += fmt::format(R"(<rect x="{:.1f}" y="{:.1f}" width="{:.1f}" height="{:.1f}" fill="{}"/>)", x, y, w,
                       f.bottom - y, palette[0]);
  }
  svg += "</svg>";
  return svg;
}

}  // namespace vecusim::report
