// "Faults and error states": what the run's [[fault]] entries did and what the CAN
// controllers went through, from summary.json alone ("faults", "buses.<bus>.errors"): a
// timeline over the run (each fault from its first to its last firing, each node's first
// error-passive and bus-off and its last return to error-active), then the figures as
// tables.
#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "report_sections.hpp"
#include "vecusim/report/svg_chart.hpp"

namespace vecusim::report {
namespace {

struct Row {
  std::string label;
  std::optional<double> from, until;                  // a bar (a fault's firings)
  std::vector<std::pair<double, const char*>> marks;  // time, colour
};

std::optional<double> seconds(const nlohmann::json& j, const char* key) {
  if (!j.contains(key) || !j[key].is_number()) return std::nullopt;
  return j[key].get<double>();
}

std::string timeline(const std::vector<Row>& rows, double run_end) {
  constexpr int width = 1000, label = 260, row_height = 22;
  const double plot = width - label - 20;
  const auto x = [&](double t) { return label + plot * std::clamp(t / run_end, 0.0, 1.0); };
  std::string svg = fmt::format(R"(<svg class="timeline" viewBox="0 0 {} {}" width="100%">)", width,
                                row_height * (static_cast<int>(rows.size()) + 1));
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const double y = row_height * static_cast<double>(i) + 4;
    svg += fmt::format(R"(<text x="0" y="{:.0f}" font-size="12">{}</text>)", y + 12, escape_html(rows[i].label));
    svg += fmt::format(R"(<line x1="{}" x2="{}" y1="{:.0f}" y2="{:.0f}" stroke="#ccc"/>)", label, width - 20, y + 8,
                       y + 8);
    if (rows[i].from)
      svg += fmt::format(R"(<rect x="{:.1f}" y="{:.0f}" width="{:.1f}" height="12" fill="#c0392b"/>)", x(*rows[i].from),
                         y + 2, std::max(2.0, x(rows[i].until.value_or(*rows[i].from)) - x(*rows[i].from)));
    for (const auto& [t, colour] : rows[i].marks)
      svg += fmt::format(R"(<circle cx="{:.1f}" cy="{:.0f}" r="5" fill="{}"/>)", x(t), y + 8, colour);
  }
  const double axis = row_height * static_cast<double>(rows.size()) + 14;
  svg += fmt::format(R"(<text x="{}" y="{:.0f}" font-size="12">0 s</text><text x="{}" y="{:.0f}" font-size="12" )"
                     R"(text-anchor="end">{:.6g} s</text></svg>)",
                     label, axis, width - 20, axis, run_end);
  return svg;
}

}  // namespace

std::string faults_section(const nlohmann::json& summary) {
  const bool faults = summary.contains("faults") && !summary["faults"].empty();
  std::vector<std::pair<std::string, const nlohmann::json*>> buses;
  if (summary.contains("buses"))
    for (const auto& [name, bus] : summary["buses"].items())
      if (bus.contains("errors")) buses.emplace_back(name, &bus["errors"]);
  if (!faults && buses.empty()) return {};
  const double run_end = std::max(1e-9, summary.value("sim_time_s", 1.0));

  std::vector<Row> rows;
  std::string tables;
  if (faults) {
    tables +=
        "<table>\n<tr><th>fault</th><th>kind</th><th>target</th><th>fired</th><th>first [s]</th><th>last "
        "[s]</th></tr>\n";
    for (const auto& [name, f] : summary["faults"].items()) {
      Row row{"fault: " + name, seconds(f, "first_s"), seconds(f, "last_s"), {}};
      rows.push_back(row);
      tables += fmt::format("<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
                            escape_html(name), escape_html(f.value("kind", "")), escape_html(f.value("target", "")),
                            f.value("fired", 0), row.from ? fmt::format("{:.6g}", *row.from) : "-",
                            row.until ? fmt::format("{:.6g}", *row.until) : "-");
    }
    tables += "</table>\n";
  }
  for (const auto& [bus, e] : buses) {
    const nlohmann::json& k = (*e)["by_kind"];
    tables += fmt::format(
        "<p>bus {}: {} error frames (bit {}, stuff {}, CRC {}, form {}, ACK {}), {} lost and {} delayed "
        "deliveries.</p>\n<table>\n<tr><th>node</th><th>state at the end</th><th>TEC / REC</th><th>max TEC / "
        "REC</th><th>error-passive</th><th>bus-off</th><th>recovered</th></tr>\n",
        escape_html(bus), e->value("error_frames", 0), k.value("bit", 0), k.value("stuff", 0), k.value("crc", 0),
        k.value("form", 0), k.value("ack", 0), e->value("lost_deliveries", 0), e->value("delayed_deliveries", 0));
    for (const auto& [node, n] : (*e)["nodes"].items()) {
      Row row{"bus " + bus + ", node " + node, std::nullopt, std::nullopt, {}};
      if (auto t = seconds(n, "first_error_passive_s")) row.marks.emplace_back(*t, "#e67e22");
      if (auto t = seconds(n, "first_bus_off_s")) row.marks.emplace_back(*t, "#000000");
      if (auto t = seconds(n, "last_recovered_s")) row.marks.emplace_back(*t, "#27ae60");
      if (!row.marks.empty()) rows.push_back(row);
      auto when = [&](const char* count, const char* time) {
        const int c = n.value(count, 0);
        return c == 0 ? std::string("-")
                      : fmt::format("{} x, {} {:.6g} s", c, time[0] == 'l' ? "last" : "first",
                                    seconds(n, time).value_or(0.0));
      };
      tables += fmt::format(
          "<tr><td>{}</td><td>{}</td><td>{} / {}</td><td>{} / {}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
          escape_html(node), escape_html(n.value("state", "")), n.value("tec", 0), n.value("rec", 0),
          n.value("max_tec", 0), n.value("max_rec", 0), when("error_passive", "first_error_passive_s"),
          when("bus_off", "first_bus_off_s"), when("recovered", "last_recovered_s"));
    }
    tables += "</table>\n";
  }
  std::string html = "<h2>Faults and error states</h2>\n";
  if (!rows.empty())
    html += "<figure>" + timeline(rows, run_end) +
            "<figcaption>Red: from a fault's first to its last firing. Nodes: orange, first error-passive; black, "
            "first bus-off; green, last back to error-active.</figcaption></figure>\n";
  return html + tables;
}

}  // namespace vecusim::report
