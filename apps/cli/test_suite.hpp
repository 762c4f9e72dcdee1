// `vecusim test`: what one scenario's run says about its checks, read back from the run's
// summary.json, as the console lines, junit.xml and the index page show it.
//
// A scenario with [[check]] tables is a test case; each check is one verdict in it (a
// JUnit testcase), and so is the comparison with a golden run ("golden") when one is asked
// for. A run that did not complete (a scenario that does not load, a failed or interrupted
// run, no summary) is an error of the test case itself, besides what its checks say.
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "vecusim/check_section.hpp"

namespace vecusim::cli {

struct CheckResult {
  std::string name;
  std::string kind;  ///< the [[check]] kind ("always"), or "golden"
  Verdict verdict = Verdict::pass;
  std::string message;     ///< one line: the first violation, the reason of an error, the first difference
  std::string details;     ///< more lines for junit.xml (every violation time kept, every golden difference)
  double wall_time_s = 0;  ///< what it took apart from the run (a golden comparison); a check costs nothing apart
};

/// One scenario: one line of the console, one <testsuite> of junit.xml, one section of the index.
struct TestCaseResult {
  std::string scenario;                  ///< its name: the run's folder, the golden run's folder, the suite's name
  std::filesystem::path file;            ///< the scenario file
  std::filesystem::path run_dir;         ///< where the run wrote its results
  std::vector<CheckResult> checks;       ///< in the order of summary.json, then "golden"
  std::optional<std::string> run_error;  ///< why the run did not complete, when it did not
  std::string trace_hash;                ///< from summary.json, "" when it has none
  std::string started_at;                ///< wall-clock start, ISO 8601 UTC ("2024-05-01T12:00:00")
  double wall_time_s = 0;                ///< the run's, as measured by `vecusim test`

  /// The worst of the checks' verdicts, and error when the run did not complete.
  Verdict verdict() const noexcept;
};

/// Counts of verdicts, over the JUnit testcases of one or more test cases: each check,
/// and the run's own error.
struct Tally {
  std::size_t passed = 0, failed = 0, errors = 0;
  std::size_t total() const noexcept { return passed + failed + errors; }
};
Tally tally(const TestCaseResult& result);
Tally tally(const std::vector<TestCaseResult>& results);

/// "pass", "fail" or "error" as summary.json writes them; nullopt for anything else.
std::optional<Verdict> parse_verdict(std::string_view text);

/// Fills `result.checks`, `run_error` and `trace_hash` from `summary_text`, the content
/// of a run's summary.json. A summary that is not JSON, whose status is not "ok" or
/// "completed", or that has no "checks" gives run_error; checks that it does have are
/// kept all the same (a failed run's checks say what they saw up to the failure).
void read_summary(std::string_view summary_text, TestCaseResult& result);

}  // namespace vecusim::cli
