#include <algorithm>
#include <functional>
#include <map>
#include <optional>

#include <fmt/format.h>

#include "report_sections.hpp"
#include "vecusim/error.hpp"
#include "vecusim/report/bus_load.hpp"
#include "vecusim/report/csv_reader.hpp"
#include "vecusim/report/svg_chart.hpp"

namespace vecusim::report {
namespace {

// The columns of can_frames.csv that the page reads. `kind` ("frame" or "error") is in the
// files of runs with error handling; an error frame has a line per node that took part.
struct FrameColumns {
  std::size_t bus, id, queued, start, end;
  std::optional<std::size_t> kind;

  bool error_line(const CsvReader& csv) const { return kind && csv.field(*kind) == "error"; }

  explicit FrameColumns(const CsvReader& csv) {
    auto need = [&](const char* name) {
      const auto c = csv.column(name);
      if (!c) throw Error(errc::bad_input_file, fmt::format("{}: error: no {} column", csv.file().string(), name));
      return *c;
    };
    bus = need("bus"), id = need("id"), queued = need("t_queued"), start = need("t_arb_start"), end = need("t_end");
    kind = csv.column("kind");
  }
};

// What the first pass finds of one id's response times (queued to end of frame, in us).
struct IdFrames {
  std::size_t frames = 0;
  ValueRange range;
  double max = 0;                        // as std::max_element finds it, for the chart's title
  std::optional<HistogramCounter> bins;  // the second pass', for the ids shown
};

struct BusFrames {
  std::map<std::string, IdFrames, std::less<>> ids;
  std::vector<std::pair<const std::string, IdFrames>*> shown;  // of ids, in id order
  std::optional<BusyWindows> load;                             // the second pass'
};

using Buses = std::map<std::string, BusFrames, std::less<>>;

template <class Map>
typename Map::mapped_type& entry(Map& map, std::string_view key) {
  const auto it = map.find(key);
  return it != map.end() ? it->second : map.try_emplace(std::string(key)).first->second;
}

// First pass: every bus and id, their frame counts and ranges, and the last end of frame.
std::optional<double> count_frames(const std::filesystem::path& file, Buses& buses) {
  CsvReader csv(file);
  const FrameColumns col(csv);
  std::optional<double> last_end;
  while (csv.next()) {
    const double queued = csv.number(col.queued), end = csv.number(col.end);
    csv.number(col.start);  // checked here, used in the second pass
    if (!last_end || *last_end < end) last_end = end;
    if (col.error_line(csv)) {
      entry(buses, csv.field(col.bus));  // a bus with error frames only still has its load chart
      continue;                          // not a frame: no response time
    }
    IdFrames& id = entry(entry(buses, csv.field(col.bus)).ids, csv.field(col.id));
    const double response_us = (end - queued) * 1e6;
    if (id.frames++ == 0 || id.max < response_us) id.max = response_us;
    id.range.add(response_us);
  }
  return last_end;
}

// An entry the first pass made; the file changed since where there is none.
template <class Map>
typename Map::mapped_type& counted(Map& map, std::string_view key, const CsvReader& csv) {
  const auto it = map.find(key);
  if (it == map.end())
    throw Error(errc::bad_input_file,
                fmt::format("{}:{}: error: the file changed while it was read", csv.file().string(), csv.line()));
  return it->second;
}

// Second pass: the load windows and the histograms of the ids shown.
void bin_frames(const std::filesystem::path& file, Buses& buses) {
  CsvReader csv(file);
  const FrameColumns col(csv);
  // The error frame whose first line was the last line seen: its other lines add no load.
  std::string last_error;
  while (csv.next()) {
    BusFrames& bus = counted(buses, csv.field(col.bus), csv);
    if (col.error_line(csv)) {
      std::string key = fmt::format("{},{},{}", csv.field(col.bus), csv.field(col.start), csv.field(col.end));
      if (key != last_error) bus.load->add(csv.number(col.start), csv.number(col.end));  // error frames load the bus
      last_error = std::move(key);
      continue;
    }
    last_error.clear();
    bus.load->add(csv.number(col.start), csv.number(col.end));
    IdFrames& id = counted(bus.ids, csv.field(col.id), csv);
    if (id.bins) id.bins->add((csv.number(col.end) - csv.number(col.queued)) * 1e6);
  }
}

// The ids of a bus that the page shows: the max_ids with the most frames (ties in id
// order), in id order.
void choose_shown(BusFrames& bus, int max_ids) {
  for (auto& id : bus.ids) bus.shown.push_back(&id);
  std::stable_sort(bus.shown.begin(), bus.shown.end(),
                   [](auto* x, auto* y) { return x->second.frames > y->second.frames; });
  bus.shown.resize(std::min(bus.shown.size(), static_cast<std::size_t>(std::max(0, max_ids))));
  std::sort(bus.shown.begin(), bus.shown.end(), [](auto* x, auto* y) { return x->first < y->first; });
}

std::string load_charts(const Buses& buses) {
  std::string html = "<h2>Bus load over time</h2>\n";
  for (const auto& [name, bus] : buses) {
    const std::vector<double> share = bus.load->shares();
    Series s{name, {}, {}};
    for (std::size_t w = 0; w < share.size(); ++w) {
      s.x.push_back((static_cast<double>(w) + 0.5) * bus.load->width());
      s.y.push_back(100.0 * share[w]);
    }
    html +=
        "<figure>" +
        line_chart(std::span(&s, 1), {fmt::format("{}: bus load ({:.3g} ms windows)", name, bus.load->width() * 1e3),
                                      "time [s]", "load [%]", 760, 200}) +
        "</figure>\n";
  }
  return html;
}

}  // namespace

std::string frames_section(const std::filesystem::path& file, const nlohmann::json& summary,
                           const RunReportOptions& options) {
  Buses buses;
  const std::optional<double> last_end = count_frames(file, buses);
  const double run_end = summary.value("sim_time_s", last_end.value_or(1.0));
  for (auto& [name, bus] : buses) {
    bus.load.emplace(run_end, options.load_windows);
    choose_shown(bus, options.max_ids);
    for (auto* id : bus.shown) id->second.bins.emplace(id->second.range, options.histogram_bins);
  }
  bin_frames(file, buses);

  std::string html = load_charts(buses);
  html += "<h2>Response times per CAN id</h2>\n<p class=\"note\">Queued to end of frame.</p>\n";
  for (const auto& [name, bus] : buses) {
    if (bus.shown.size() < bus.ids.size())
      html += fmt::format("<p class=\"note\">{}: the {} ids with the most frames of {}.</p>\n", escape_html(name),
                          bus.shown.size(), bus.ids.size());
    for (const auto* id : bus.shown) {
      const Histogram& h = id->second.bins->histogram();
      html +=
          "<figure>" +
          histogram_chart(
              h.edges, h.counts,
              {fmt::format("{} id {}: {} frames, max {:.1f} us", name, id->first, id->second.frames, id->second.max),
               "response time [us]", "frames", 560, 170}) +
          "</figure>\n";
    }
  }
  return html;
}

}  // namespace vecusim::report
