#include <optional>

#include <fmt/format.h>

#include "checks_section.hpp"
#include "report_sections.hpp"
#include "vecusim/report/column_reducer.hpp"
#include "vecusim/report/signal_stream.hpp"
#include "vecusim/report/svg_chart.hpp"

namespace vecusim::report {
namespace {

// One chart of the page, or the note that its signal is not in the file.
struct SignalChart {
  std::string name;
  std::optional<std::size_t> column;
  std::optional<ColumnReducer> reducer;  // once the time axis is known
};

const ChartStyle signal_style{"", "time [s]", "", 760, 200};

}  // namespace

std::string signals_section(const std::filesystem::path& dir, const RunReportOptions& options) {
  return signals_section(dir, options, {});
}

std::string signals_section(const std::filesystem::path& dir, const RunReportOptions& options,
                            std::span<const CheckMark> marks) {
  const std::unique_ptr<SignalStream> stream = SignalStream::open(dir);
  std::vector<SignalChart> charts;
  for (const std::string& name : options.signals.empty() ? stream->names() : options.signals)
    charts.push_back({name, stream->column(name), std::nullopt});

  // The time axis spans the first sample to the last, as the chart of all samples would.
  ValueRange time_axis;
  if (const auto last = stream->last_time()) time_axis.add(to_seconds(*last));
  std::size_t samples = 0;
  const bool any = stream->next();
  if (any) time_axis.add(to_seconds(stream->time()));
  time_axis.settle();
  for (SignalChart& c : charts)
    if (c.column) c.reducer.emplace(time_axis.low, time_axis.high, plot_columns(signal_style));
  for (bool more = any; more; more = stream->next()) {
    ++samples;
    const double t = to_seconds(stream->time());
    const std::span<const double> values = stream->values();
    for (SignalChart& c : charts)
      if (c.column) c.reducer->add(t, values[*c.column]);
  }

  const std::string file = stream->file().filename().string();
  std::string html =
      fmt::format("<h2>Signals</h2>\n<p class=\"note\">{} samples from {}.</p>\n", samples, escape_html(file));
  for (const SignalChart& c : charts) {
    if (!c.column) {
      html += fmt::format("<p class=\"note\">{} is not in {}.</p>\n", escape_html(c.name), escape_html(file));
      continue;
    }
    const ReducedSeries s{c.name, c.reducer->columns()};
    ChartStyle style = signal_style;
    style.title = c.name;
    style.y_label = stream->units()[*c.column];
    const ChartMarks m = chart_marks(marks, c.name);
    html += "<figure>" + line_chart(std::span(&s, 1), time_axis, c.reducer->y_range(), style, m.markers) +
            m.caption_html + "</figure>\n";
  }
  return html;
}

}  // namespace vecusim::report
