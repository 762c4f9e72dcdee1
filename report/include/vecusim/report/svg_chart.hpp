// Charts as inline SVG, for self-contained HTML reports (no scripts, no external files;
// they print as they show). Long series are reduced to the minimum and maximum per pixel
// column, so a 60 000-sample signal draws exactly as the full data would at that width;
// a caller that reads its samples from a file reduces them as it reads (ColumnReducer) and
// draws the reduction, so that no series is held whole.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "vecusim/report/column_reducer.hpp"

namespace vecusim::report {

struct Series {
  std::string label;
  std::vector<double> x;
  std::vector<double> y;
};

struct ChartStyle {
  std::string title;
  std::string x_label;
  std::string y_label;
  int width = 760;
  int height = 230;
};

/// One line per series on shared axes, with a legend when there is more than one.
std::string line_chart(std::span<const Series> series, const ChartStyle& style);

/// A series as ColumnReducer reduced it, over the plot_columns() of the chart it is drawn in.
struct ReducedSeries {
  std::string label;
  std::vector<ColumnReducer::Column> columns;
};
/// The pixel columns of a chart's plot area, which its series are reduced to.
int plot_columns(const ChartStyle& style);

/// A moment to point at on a line chart (a check's violation): a thin dashed vertical line
/// across the plot, over the curves, in a colour no series has, with `label` as its
/// tooltip: `<g class="marker" data-t="x"><title>label</title>...</g>`, data-t giving `x`
/// exactly. Markers outside the x range are not drawn.
struct Marker {
  double x = 0;
  std::string label;
};

/// The same chart from reduced series: `x` is the range they were reduced over, `y` the
/// range of their values (ColumnReducer::y_range()). Without markers the SVG is what it was
/// before markers existed (reports are compared byte for byte).
std::string line_chart(std::span<const ReducedSeries> series, ValueRange x, ValueRange y, const ChartStyle& style,
                       std::span<const Marker> markers = {});

/// A histogram: `counts[i]` values fell in [edges[i], edges[i+1]).
std::string histogram_chart(std::span<const double> edges, std::span<const std::size_t> counts,
                            const ChartStyle& style);

/// Evenly spaced edges over [min, max] of `values` for `bins` bins, and the counts.
struct Histogram {
  std::vector<double> edges;
  std::vector<std::size_t> counts;
};
Histogram make_histogram(std::span<const double> values, int bins);

/// make_histogram() for values that are read twice instead of held: the range from a first
/// pass (ValueRange::add), the counts from a second.
class HistogramCounter {
 public:
  HistogramCounter(ValueRange range, int bins);
  void add(double v);
  const Histogram& histogram() const noexcept { return h_; }

 private:
  ValueRange range_;
  Histogram h_;
};

/// "Nice" tick positions (1, 2, 5 times a power of ten) covering [low, high].
std::vector<double> nice_ticks(double low, double high, int target_count = 5);

/// Text for HTML and SVG: & < > " escaped.
std::string escape_html(std::string_view text);

}  // namespace vecusim::report
