#include "test_console.hpp"

#include <algorithm>
#include <cctype>

#include <fmt/format.h>

namespace vecusim::cli {
namespace {

std::string label(Verdict v) {
  std::string text(to_string(v));
  for (char& c : text) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return text;
}

// The check whose message explains the verdict: the first with the test case's verdict.
const CheckResult* first_with(const TestCaseResult& result, Verdict verdict) {
  const auto it = std::find_if(result.checks.begin(), result.checks.end(),
                               [verdict](const CheckResult& c) { return c.verdict == verdict; });
  return it == result.checks.end() ? nullptr : &*it;
}

std::string plural(std::size_t n, std::string_view word) { return fmt::format("{} {}{}", n, word, n == 1 ? "" : "s"); }

}  // namespace

std::string result_line(const TestCaseResult& result) {
  const Verdict verdict = result.verdict();
  const Tally t = tally(result);
  // A run that did not complete may have no checks to count (its scenario did not load).
  std::string counts = result.checks.empty() && result.run_error ? "" : plural(result.checks.size(), "check") + ", ";
  if (t.failed > 0) counts += fmt::format("{} failed, ", t.failed);
  const std::size_t check_errors = t.errors - (result.run_error ? 1 : 0);
  if (check_errors > 0) counts += fmt::format("{} error, ", check_errors);
  std::string line = fmt::format("{:<6} {}  ({}{:.2f} s)", label(verdict), result.scenario, counts, result.wall_time_s);

  std::string why;
  if (verdict == Verdict::error && result.run_error) {
    why = *result.run_error;
  } else if (const CheckResult* c = verdict == Verdict::pass ? nullptr : first_with(result, verdict)) {
    why = c->message.empty() ? c->name : fmt::format("{}: {}", c->name, c->message);
  }
  if (why.empty()) return line + "\n";
  // The first line of the reason on the result line, the others (more load errors) below it.
  const std::size_t end = why.find('\n');
  line += fmt::format(": {}\n", why.substr(0, end));
  for (std::size_t begin = end; begin != std::string::npos && begin + 1 < why.size();) {
    const std::size_t next = why.find('\n', begin + 1);
    line += fmt::format("       {}\n", why.substr(begin + 1, next - begin - 1));
    begin = next;
  }
  return line;
}

std::string results_table(const std::vector<TestCaseResult>& results) {
  std::size_t width = std::string_view("scenario").size();
  for (const TestCaseResult& r : results) width = std::max(width, r.scenario.size());
  // Counted as junit.xml counts its testcases: the checks, and a run that did not complete.
  std::string text = fmt::format("{:<{}}  {:>6}  {:>6}  {:>6}  {:>6}  {}\n", "scenario", width, "tests", "passed",
                                 "failed", "error", "verdict");
  std::size_t by_verdict[3] = {0, 0, 0};
  for (const TestCaseResult& r : results) {
    const Tally t = tally(r);
    text += fmt::format("{:<{}}  {:>6}  {:>6}  {:>6}  {:>6}  {}\n", r.scenario, width, t.total(), t.passed, t.failed,
                        t.errors, label(r.verdict()));
    ++by_verdict[static_cast<std::size_t>(r.verdict())];
  }
  text += fmt::format("{}: {} passed, {} failed, {} error\n", plural(results.size(), "scenario"),
                      by_verdict[static_cast<std::size_t>(Verdict::pass)],
                      by_verdict[static_cast<std::size_t>(Verdict::fail)],
                      by_verdict[static_cast<std::size_t>(Verdict::error)]);
  return text;
}

}  // namespace vecusim::cli
