#include "test_golden.hpp"

#include <chrono>
#include <cmath>
#include <memory>
#include <optional>
#include <system_error>
#include <vector>

#include <fmt/format.h>

#include "vecusim/error.hpp"
#include "vecusim/report/csv_reader.hpp"
#include "vecusim/report/run_signals.hpp"
#include "vecusim/report/signal_stream.hpp"

namespace vecusim::cli {
namespace {

// One difference found, as a line of the check's details; `at` orders them for the
// message, which names the earliest.
struct Difference {
  std::optional<TimePoint> at;
  std::string text;
};

struct Findings {
  std::vector<Difference> differences;  // the run differs: the check fails
  std::vector<std::string> problems;    // the comparison cannot be trusted: the check is an error
  // What was compared, for the message of a pass.
  std::size_t signals = 0, samples = 0, frames = 0;
};

bool same_value(double golden, double run, double tolerance) {
  if (std::isnan(golden) || std::isnan(run)) return std::isnan(golden) && std::isnan(run);
  return golden == run || std::fabs(golden - run) <= tolerance;
}

// The first difference of one signal and how many samples differ.
struct SignalTally {
  std::string name;
  std::size_t golden_column = 0, run_column = 0;
  double tolerance = 0;
  std::size_t differing = 0;
  TimePoint first{};
  double golden = 0, run = 0;
};

std::string describe(const SignalTally& s, std::size_t samples) {
  return fmt::format("{}: at {} s: golden {}, run {} (differs by {}, tolerance {}); {} of {} samples differ", s.name,
                     format_seconds(s.first), s.golden, s.run, std::fabs(s.golden - s.run), s.tolerance, s.differing,
                     samples);
}

// Reads the rest of a stream, for the sample count of the longer run.
std::size_t count_rest(report::SignalStream& stream) {
  std::size_t n = 0;
  while (stream.next()) ++n;
  return n;
}

void compare_signals(const std::filesystem::path& golden_dir, const std::filesystem::path& run_dir,
                     const GoldenSettings& settings, Findings& findings) {
  const auto golden_file = report::run_signals_file(golden_dir);
  const auto run_file = report::run_signals_file(run_dir);
  if (!golden_file && !run_file) return;
  if (!golden_file || !run_file) {
    findings.differences.push_back(
        {std::nullopt,
         golden_file
             ? fmt::format("the golden run recorded signals ({}), this run none", golden_file->filename().string())
             : fmt::format("this run recorded signals ({}), the golden run none", run_file->filename().string())});
    return;
  }
  const auto golden = report::SignalStream::open(golden_dir);
  const auto run = report::SignalStream::open(run_dir);

  std::vector<SignalTally> tallies;
  for (std::size_t g = 0; g < golden->names().size(); ++g) {
    const std::string& name = golden->names()[g];
    if (const auto r = run->column(name))
      tallies.push_back({name, g, *r, settings.tolerance_of(name)});
    else
      findings.differences.push_back(
          {std::nullopt, fmt::format("{}: in the golden run, not recorded by this run", name)});
  }
  for (const std::string& name : run->names())
    if (!golden->column(name))
      findings.differences.push_back(
          {std::nullopt, fmt::format("{}: recorded by this run, not in the golden run", name)});
  for (const auto& [name, tolerance] : settings.signal_tolerances)
    if (!golden->column(name) && !run->column(name)) {
      std::vector<std::string> names = golden->names();
      const auto near = closest_match(name, names);
      findings.problems.push_back(
          fmt::format("[golden.signals] gives a tolerance for '{}', which neither run recorded{}", name,
                      near ? fmt::format("; did you mean '{}'?", *near) : ""));
    }

  std::size_t samples = 0;
  for (;;) {
    const bool golden_row = golden->next();
    const bool run_row = run->next();
    if (!golden_row || !run_row) {
      if (golden_row != run_row) {
        const std::size_t golden_count = samples + (golden_row ? 1 + count_rest(*golden) : 0);
        const std::size_t run_count = samples + (run_row ? 1 + count_rest(*run) : 0);
        findings.differences.push_back(
            {std::nullopt, fmt::format("the golden run has {} samples, this run {}", golden_count, run_count)});
      }
      break;
    }
    if (golden->time() != run->time()) {
      findings.differences.push_back(
          {std::min(golden->time(), run->time()),
           fmt::format("the sample times differ from sample {} on: {} s in the golden run, {} s in this run",
                       samples + 1, format_seconds(golden->time()), format_seconds(run->time()))});
      break;
    }
    for (SignalTally& s : tallies) {
      const double g = golden->values()[s.golden_column];
      const double r = run->values()[s.run_column];
      if (same_value(g, r, s.tolerance)) continue;
      if (s.differing++ == 0) {
        s.first = golden->time();
        s.golden = g;
        s.run = r;
      }
    }
    ++samples;
  }
  for (const SignalTally& s : tallies)
    if (s.differing > 0) findings.differences.push_back({s.first, describe(s, samples)});
  findings.signals = tallies.size();
  findings.samples = samples;
}

bool is_time_column(std::string_view name) { return name.starts_with("t_"); }

bool same_field(const report::CsvReader& golden, const report::CsvReader& run, std::size_t column, bool time,
                Duration tolerance) {
  if (golden.field(column) == run.field(column)) return true;
  if (!time || tolerance <= Duration::zero()) return false;
  try {
    const Duration d = golden.time(column) - run.time(column);
    return (d < Duration::zero() ? -d : d) <= tolerance;
  } catch (const Error&) {
    return false;  // a field that is not a time differs unless it is the same text
  }
}

void compare_frames(const std::filesystem::path& golden_dir, const std::filesystem::path& run_dir,
                    Duration time_tolerance, Findings& findings) {
  const std::filesystem::path golden_file = golden_dir / "can_frames.csv";
  const std::filesystem::path run_file = run_dir / "can_frames.csv";
  const bool in_golden = std::filesystem::exists(golden_file);
  const bool in_run = std::filesystem::exists(run_file);
  if (!in_golden && !in_run) return;
  if (!in_golden || !in_run) {
    findings.differences.push_back({std::nullopt, in_golden
                                                      ? "can_frames.csv: in the golden run, not written by this run"
                                                      : "can_frames.csv: written by this run, not in the golden run"});
    return;
  }
  report::CsvReader golden(golden_file);
  report::CsvReader run(run_file);
  if (golden.header() != run.header()) {
    findings.differences.push_back({std::nullopt, "can_frames.csv: the columns differ from the golden run's"});
    return;
  }
  std::vector<bool> time_columns;
  for (const std::string& name : golden.header()) time_columns.push_back(is_time_column(name));
  const std::optional<std::size_t> end_column = golden.column("t_end");

  std::size_t frames = 0, differing = 0;
  std::string first;
  std::optional<TimePoint> first_at;
  std::size_t golden_count = 0, run_count = 0;
  for (;;) {
    const bool golden_row = golden.next();
    const bool run_row = run.next();
    golden_count += golden_row ? 1 : 0;
    run_count += run_row ? 1 : 0;
    if (!golden_row || !run_row) {
      while (golden_row && golden.next()) ++golden_count;
      while (run_row && run.next()) ++run_count;
      break;
    }
    ++frames;
    for (std::size_t c = 0; c < golden.header().size(); ++c) {
      if (same_field(golden, run, c, time_columns[c], time_tolerance)) continue;
      if (differing++ == 0) {
        first = fmt::format("frame {} (line {}): {} is {} in the golden run, {} in this run", frames, golden.line(),
                            golden.header()[c], golden.field(c), run.field(c));
        if (time_columns[c] && time_tolerance > Duration::zero())
          first += fmt::format(" (tolerance {})", format(time_tolerance));
        if (end_column) {
          try {
            first_at = golden.time(*end_column);
          } catch (const Error&) {
          }
        }
      }
      break;  // a frame counts once
    }
  }
  std::vector<std::string> parts;
  if (differing > 0) parts.push_back(fmt::format("{}; {} of {} frames differ", first, differing, frames));
  if (golden_count != run_count)
    parts.push_back(fmt::format("the golden run has {} frames, this run {}", golden_count, run_count));
  for (std::string& part : parts) findings.differences.push_back({first_at, "can_frames.csv: " + part});
  findings.frames = frames;
}

bool has_golden_files(const std::filesystem::path& dir) {
  for (const char* name : golden_files)
    if (std::filesystem::exists(dir / name)) return true;
  return false;
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

CheckResult golden_check() {
  CheckResult c;
  c.name = "golden";
  c.kind = "golden";
  return c;
}

std::string joined_lines(const std::vector<std::string>& lines) {
  std::string text;
  for (const std::string& line : lines) text += (text.empty() ? "" : "\n") + line;
  return text;
}

}  // namespace

CheckResult compare_golden(const std::filesystem::path& golden_dir, const std::filesystem::path& run_dir,
                           const GoldenSettings& settings) {
  const auto start = std::chrono::steady_clock::now();
  CheckResult c = golden_check();
  if (!has_golden_files(golden_dir)) {
    c.verdict = Verdict::error;
    c.message = fmt::format("no golden run in {} (--update-golden writes one)", golden_dir.string());
    return c;
  }
  Findings findings;
  try {
    compare_signals(golden_dir, run_dir, settings, findings);
    if (settings.compare_frames) compare_frames(golden_dir, run_dir, settings.frame_time_tolerance, findings);
  } catch (const Error& e) {
    findings.problems.push_back(e.what());
  }
  c.wall_time_s = seconds_since(start);

  // The details list every difference when the message cannot name them all.
  std::vector<std::string> lines = findings.problems;
  for (const Difference& d : findings.differences) lines.push_back(d.text);
  if (lines.size() > 1) c.details = joined_lines(lines);
  if (!findings.problems.empty()) {
    c.verdict = Verdict::error;
    c.message = findings.problems.front();
    return c;
  }
  if (findings.differences.empty()) {
    c.message = fmt::format("the same as the golden run: {} samples of {} signals, {} frames", findings.samples,
                            findings.signals, settings.compare_frames ? std::to_string(findings.frames) : "no");
    return c;
  }
  // The message names the earliest difference in time; those without a time (a signal
  // missing, a different count) come first, as they explain the rest.
  const Difference* earliest = &findings.differences.front();
  for (const Difference& d : findings.differences)
    if (earliest->at && (!d.at || *d.at < *earliest->at)) earliest = &d;
  c.verdict = Verdict::fail;
  c.message = findings.differences.size() == 1
                  ? earliest->text
                  : fmt::format("{} (and {} more differences)", earliest->text, findings.differences.size() - 1);
  return c;
}

CheckResult update_golden(const std::filesystem::path& golden_dir, const std::filesystem::path& run_dir) {
  const auto start = std::chrono::steady_clock::now();
  CheckResult c = golden_check();
  std::vector<std::string> written, removed;
  try {
    std::filesystem::create_directories(golden_dir);
    for (const char* name : golden_files) {
      const std::filesystem::path from = run_dir / name;
      const std::filesystem::path to = golden_dir / name;
      if (std::filesystem::exists(from)) {
        // Under a temporary name first, so that a full disk leaves the old file, not half a new one.
        const std::filesystem::path partial = golden_dir / fmt::format(".{}.partial", name);
        std::filesystem::copy_file(from, partial, std::filesystem::copy_options::overwrite_existing);
        std::filesystem::rename(partial, to);
        written.emplace_back(name);
      } else if (std::filesystem::remove(to)) {
        removed.emplace_back(name);  // the golden run is this run: no file of an older one stays
      }
    }
  } catch (const std::filesystem::filesystem_error& e) {
    c.verdict = Verdict::error;
    c.message = fmt::format("the golden run in {} could not be written: {}", golden_dir.string(), e.what());
    return c;
  }
  c.wall_time_s = seconds_since(start);
  if (written.empty()) {
    c.verdict = Verdict::error;
    c.message = fmt::format("the run wrote none of signals.csv, signals.mf4 and can_frames.csv: no golden run to keep");
    return c;
  }
  std::string list;
  for (const std::string& name : written) list += (list.empty() ? "" : ", ") + name;
  c.message = fmt::format("golden run updated in {}: {}", golden_dir.string(), list);
  if (!removed.empty()) {
    std::string gone;
    for (const std::string& name : removed) gone += (gone.empty() ? "" : ", ") + name;
    c.message += fmt::format(" (removed: {})", gone);
  }
  return c;
}

}  // namespace vecusim::cli
