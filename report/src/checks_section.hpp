// "Checks": the run's [[check]] results (summary.json "verdict" and "checks",
// check_section.hpp) at the top of report.html, and the marks their violations leave on the
// signal charts: a failing check's violation times are drawn on the chart of every signal it
// reads, so the page shows where a check failed next to what it looked at.
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "vecusim/report/run_report.hpp"
#include "vecusim/report/svg_chart.hpp"

namespace vecusim::report {

/// A failing check with violation times, as the charts of the signals it reads mark it.
struct CheckMark {
  std::string anchor;  ///< its row's id in the Checks table: "check-<n>", n counted from 1
  std::string name;
  std::vector<double> times_s;   ///< the violation times summary.json kept (at most 100)
  std::uint64_t violations = 0;  ///< all of them, which may be more
  std::vector<std::string> reads;
};

/// The anchor of the `index`-th (from 0) entry of summary.json "checks".
std::string check_anchor(std::size_t index);

/// The verdict and a table row per check; empty when summary.json has no checks.
std::string checks_section(const nlohmann::json& summary);

/// The failing checks of summary.json that have violation times, in the order of "checks".
std::vector<CheckMark> check_marks(const nlohmann::json& summary);

/// What the chart of `signal` draws of `marks`: a marker per violation time of each check
/// that reads it, and a caption that names those checks with links to their rows (empty
/// when none reads it).
struct ChartMarks {
  std::vector<Marker> markers;
  std::string caption_html;
};
ChartMarks chart_marks(std::span<const CheckMark> marks, std::string_view signal);

/// signals_section() (report_sections.hpp) with the violations of `marks` drawn on the
/// charts of the signals they read.
std::string signals_section(const std::filesystem::path& dir, const RunReportOptions& options,
                            std::span<const CheckMark> marks);

}  // namespace vecusim::report
