#include "vecusim/report/run_report.hpp"

#include <fstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "checks_section.hpp"
#include "html_page.hpp"
#include "report_sections.hpp"
#include "vecusim/error.hpp"
#include "vecusim/report/bus_load.hpp"
#include "vecusim/report/run_signals.hpp"
#include "vecusim/report/svg_chart.hpp"

namespace vecusim::report {
namespace {

nlohmann::json read_json(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw Error(errc::bad_input_file, fmt::format("error: cannot read '{}'", file.string()));
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw Error(errc::bad_input_file, fmt::format("{}: error: not valid JSON: {}", file.string(), e.what()));
  }
}

std::string value_text(const nlohmann::json& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number_float()) return fmt::format("{:.6g}", v.get<double>());
  return v.dump();
}

std::string summary_section(const nlohmann::json& s) {
  std::string html = "<h2>Summary</h2>\n<table>\n";
  const bool ok = s.value("status", "") == "ok";
  html += fmt::format("<tr><th>status</th><td class=\"{}\">{}</td></tr>\n", ok ? "ok" : "failed",
                      escape_html(s.value("status", "?")));
  if (s.contains("message"))
    html += fmt::format("<tr><th>message</th><td>{}</td></tr>\n", escape_html(s["message"].get<std::string>()));
  for (const char* key : {"scenario", "scenario_file", "sim_time_s", "stop_time_s", "macro_step_s", "coupling", "seed",
                          "wall_time_s", "realtime_factor", "events", "trace_hash"})
    if (s.contains(key)) html += fmt::format("<tr><th>{}</th><td>{}</td></tr>\n", key, escape_html(value_text(s[key])));
  html += "</table>\n";
  return html;
}

}  // namespace

std::vector<double> busy_share(const std::vector<double>& start_s, const std::vector<double>& end_s, double run_end_s,
                               int windows) {
  BusyWindows load(run_end_s, windows);
  for (std::size_t i = 0; i < start_s.size() && i < end_s.size(); ++i) load.add(start_s[i], end_s[i]);
  return load.shares();
}

std::string run_report_html(const std::filesystem::path& dir, const RunReportOptions& options) {
  const auto summary_file = dir / "summary.json";
  const nlohmann::json summary =
      std::filesystem::exists(summary_file) ? read_json(summary_file) : nlohmann::json::object();
  std::string body = summary_section(summary);
  body += checks_section(summary);  // first after the summary: whether the run passed is what a test run is for
  body += faults_section(summary);
  if (run_signals_file(dir)) body += signals_section(dir, options, check_marks(summary));
  if (std::filesystem::exists(dir / "can_frames.csv")) body += frames_section(dir / "can_frames.csv", summary, options);
  return html_page(fmt::format("vecusim run: {}", summary.value("scenario", dir.filename().string())), body);
}

}  // namespace vecusim::report
