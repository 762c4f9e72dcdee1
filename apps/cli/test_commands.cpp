// vecusim test: every scenario with [[check]] tables under the given paths, run in parallel
// child processes, with a line per scenario as it ends, a table, junit.xml and report.html.
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <thread>

#include <fmt/format.h>

#include "commands.hpp"
#include "test_collect.hpp"
#include "test_console.hpp"
#include "test_golden.hpp"
#include "test_index.hpp"
#include "test_junit.hpp"
#include "test_runner.hpp"
#include "test_suite.hpp"
#include "vecusim/app/modules.hpp"
#include "vecusim/error.hpp"
#include "vecusim/results.hpp"
#include "vecusim/scenario.hpp"

namespace vecusim::cli {
namespace {

struct TestArgs {
  std::vector<std::string> paths;
  std::string jobs;
  std::string out = "results/test";
  std::string golden;
  bool update_golden = false;
  std::vector<std::string> overrides;
};

unsigned parse_jobs(const std::string& text) {
  if (text.empty()) return std::max(1U, std::thread::hardware_concurrency());
  unsigned n = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), n);
  if (ec != std::errc() || end != text.data() + text.size() || n == 0 || n > 1024)
    throw CommandFailed(2, fmt::format("error: -j is '{}': give the number of runs at a time, 1 to 1024", text));
  return n;
}

// Lines for the user as the runs end. Nobody reading (a closed pipe) must not stop the
// runs, nor leave junit.xml unwritten: printing then stops quietly.
class Console {
 public:
  void say(const std::string& text) {
    if (closed_) return;
    if (std::fputs(text.c_str(), stdout) < 0 || std::fflush(stdout) != 0) closed_ = true;
  }

 private:
  bool closed_ = false;
};

// A scenario named on the command line is checked as `vecusim check --no-load` does, so
// that an invalid one stops everything with its located errors (exit 2) before any run.
void check_named_scenario(const std::filesystem::path& file, const std::vector<std::string>& overrides, bool golden) {
  const Scenario scenario = Scenario::load(file, overrides);
  ScenarioBuilder builder;
  app::register_modules(builder);
  BuildOptions options;
  options.load_code = false;
  builder.build(scenario, options);
  if (golden) read_golden_settings(scenario);
}

std::string file_text(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string trimmed(std::string text) {
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  return text;
}

// Why a run that wrote no summary did not complete, from how it ended and what it printed.
std::string run_without_summary(const RunEnd& end, const std::filesystem::path& log) {
  const std::string printed = trimmed(file_text(log));
  if (end.signal != 0)
    return fmt::format("the run was ended by signal {} ({}){}", end.signal, strsignal(end.signal),
                       printed.empty() ? "" : ": " + printed);
  if (end.exit_code == 2 && !printed.empty()) return printed;  // the scenario's errors, located
  return fmt::format("the run ended with exit status {} without a summary{}", end.exit_code,
                     printed.empty() ? "" : ": " + printed);
}

class TestSession {
 public:
  TestSession(const TestArgs& args, std::vector<TestScenario> scenarios)
      : args_(args), scenarios_(std::move(scenarios)), results_(scenarios_.size()) {
    for (std::size_t i = 0; i < scenarios_.size(); ++i) {
      results_[i].scenario = scenarios_[i].name;
      results_[i].file = scenarios_[i].file;
      results_[i].run_dir = std::filesystem::path(args_.out) / scenarios_[i].name;
    }
  }

  // Returns the signal that interrupted the runs, or 0.
  int run(unsigned workers) {
    std::vector<RunJob> jobs;
    std::vector<std::size_t> job_scenario;
    for (std::size_t i = 0; i < scenarios_.size(); ++i) {
      if (scenarios_[i].load_error) {  // its result is known already
        results_[i].run_error = scenarios_[i].load_error;
        results_[i].started_at = utc_timestamp_now();
        console_.say(result_line(results_[i]));
        continue;
      }
      jobs.push_back({scenarios_[i].file, results_[i].run_dir, args_.overrides});
      job_scenario.push_back(i);
    }
    std::error_code ec;
    std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (ec) exe = "/proc/self/exe";
    return run_all(exe, jobs, workers, [&](std::size_t job, const RunEnd& end) { finish(job_scenario[job], end); });
  }

  const std::vector<TestCaseResult>& results() const noexcept { return results_; }

 private:
  // The run of scenario `i` ended: its result, its golden comparison, its line. Nothing may
  // leave this function: the other runs are still going.
  void finish(std::size_t i, const RunEnd& end) {
    TestCaseResult& r = results_[i];
    r.wall_time_s = end.wall_time_s;
    r.started_at = end.started_at;
    try {
      if (!end.started) {
        r.run_error = end.start_error;
      } else if (const auto summary = r.run_dir / "summary.json"; std::filesystem::exists(summary)) {
        read_summary(file_text(summary), r);
      } else {
        r.run_error = run_without_summary(end, r.run_dir / run_log_name);
      }
      if (!args_.golden.empty() && !r.run_error) r.checks.push_back(golden_of(i));
    } catch (const std::exception& e) {
      r.run_error = fmt::format("the results of the run could not be read: {}", e.what());
    }
    console_.say(result_line(r));
  }

  CheckResult golden_of(std::size_t i) {
    const std::filesystem::path dir = std::filesystem::path(args_.golden) / scenarios_[i].name;
    if (args_.update_golden) return update_golden(dir, results_[i].run_dir);
    try {
      const GoldenSettings settings = read_golden_settings(Scenario::load(scenarios_[i].file, args_.overrides));
      return compare_golden(dir, results_[i].run_dir, settings);
    } catch (const Error& e) {
      CheckResult c;
      c.name = "golden";
      c.kind = "golden";
      c.verdict = Verdict::error;
      c.message = e.what();
      return c;
    }
  }

  const TestArgs& args_;
  std::vector<TestScenario> scenarios_;
  std::vector<TestCaseResult> results_;
  Console console_;
};

std::string host_name() {
  char name[256] = {};
  if (gethostname(name, sizeof name - 1) != 0) return {};
  return name;
}

void test_command(const TestArgs& args) {
  if (args.update_golden && args.golden.empty())
    throw CommandFailed(2, "error: --update-golden needs --golden DIR: the folder of the golden runs");
  const unsigned workers = parse_jobs(args.jobs);
  std::vector<std::filesystem::path> paths(args.paths.begin(), args.paths.end());
  std::vector<TestScenario> scenarios = collect_test_scenarios(paths, args.overrides);
  for (const TestScenario& s : scenarios)
    if (std::find(paths.begin(), paths.end(), s.file) != paths.end())
      check_named_scenario(s.file, args.overrides, !args.golden.empty());

  ResultFiles out(args.out);  // held to the end: a second `vecusim test` into the same folder is refused
  TestSession session(args, std::move(scenarios));
  const int interrupted_by = session.run(workers);
  const std::vector<TestCaseResult>& results = session.results();

  JunitOptions junit;
  junit.hostname = host_name();
  out.write_now("junit.xml", junit_xml(results, junit));
  out.write_now("report.html", index_html(results, out.dir()));
  Console console;
  console.say("\n" + results_table(results));
  console.say(
      fmt::format("written: {} and {}\n", (out.dir() / "junit.xml").string(), (out.dir() / "report.html").string()));

  if (interrupted_by != 0) throw CommandFailed(128 + interrupted_by, "");
  for (const TestCaseResult& r : results)
    if (r.verdict() != Verdict::pass) throw CommandFailed(1, "");
}

}  // namespace

void add_test_commands(CLI::App& app) {
  auto args = std::make_shared<TestArgs>();
  CLI::App* cmd = app.add_subcommand(
      "test", "Run every scenario with [[check]] tables under the given paths; junit.xml and report.html");
  cmd->add_option("paths", args->paths, "Scenario files or folders (searched recursively for *.toml)")->required();
  cmd->add_option("-j,--jobs", args->jobs, "Runs at a time (default: the number of processors)");
  cmd->add_option("--out", args->out, "Folder of the runs, junit.xml and report.html (default: results/test)");
  cmd->add_option("--golden", args->golden, "Folder of golden runs, one folder per scenario name, to compare with");
  cmd->add_flag("--update-golden", args->update_golden, "Make each run the golden run instead of comparing");
  cmd->add_option("--set", args->overrides, "Override a value in every scenario: KEY.PATH=VALUE (repeatable)");
  cmd->callback([args] { test_command(*args); });
}

}  // namespace vecusim::cli
