#include "test_suite.hpp"

#include <algorithm>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

namespace vecusim::cli {
namespace {

std::string text_of(const nlohmann::json& object, const char* key) {
  const auto it = object.find(key);
  return it != object.end() && it->is_string() ? it->get<std::string>() : std::string();
}

// "violations at 1.2 s, 1.5 s (the first 100 of 250)": the times summary.json kept.
std::string violation_details(const nlohmann::json& check) {
  const auto times = check.find("violation_times_s");
  if (times == check.end() || !times->is_array() || times->empty()) return {};
  std::string text = "violations at";
  bool first = true;
  for (const auto& t : *times) {
    if (!t.is_number()) continue;
    text += fmt::format("{} {} s", first ? "" : ",", t.get<double>());
    first = false;
  }
  const auto count = check.find("violations");
  if (count != check.end() && count->is_number_unsigned() && count->get<std::uint64_t>() > times->size())
    text += fmt::format(" (the first {} of {})", times->size(), count->get<std::uint64_t>());
  return text;
}

CheckResult read_check(const nlohmann::json& check, std::size_t index) {
  CheckResult c;
  if (!check.is_object()) {
    c.name = fmt::format("check #{}", index + 1);
    c.verdict = Verdict::error;
    c.message = "summary.json: this entry of \"checks\" is not an object";
    return c;
  }
  c.name = text_of(check, "name");
  if (c.name.empty()) c.name = fmt::format("check #{}", index + 1);
  c.kind = text_of(check, "kind");
  c.message = text_of(check, "message");
  c.details = violation_details(check);
  const std::string verdict = text_of(check, "verdict");
  if (const auto v = parse_verdict(verdict)) {
    c.verdict = *v;
  } else {
    c.verdict = Verdict::error;
    c.message =
        fmt::format("summary.json gives this check the verdict '{}', which is not pass, fail or error", verdict);
  }
  return c;
}

}  // namespace

Verdict TestCaseResult::verdict() const noexcept {
  Verdict worst = run_error ? Verdict::error : Verdict::pass;
  for (const CheckResult& c : checks) worst = std::max(worst, c.verdict);
  return worst;
}

Tally tally(const TestCaseResult& result) {
  Tally t;
  for (const CheckResult& c : result.checks) {
    switch (c.verdict) {
      case Verdict::pass: ++t.passed; break;
      case Verdict::fail: ++t.failed; break;
      case Verdict::error: ++t.errors; break;
    }
  }
  if (result.run_error) ++t.errors;
  return t;
}

Tally tally(const std::vector<TestCaseResult>& results) {
  Tally sum;
  for (const TestCaseResult& r : results) {
    const Tally t = tally(r);
    sum.passed += t.passed;
    sum.failed += t.failed;
    sum.errors += t.errors;
  }
  return sum;
}

std::optional<Verdict> parse_verdict(std::string_view text) {
  for (const Verdict v : {Verdict::pass, Verdict::fail, Verdict::error})
    if (text == to_string(v)) return v;
  return std::nullopt;
}

void read_summary(std::string_view summary_text, TestCaseResult& result) {
  const nlohmann::json summary = nlohmann::json::parse(summary_text, nullptr, false);
  if (!summary.is_object()) {
    result.run_error = "the run's summary.json is not a JSON object";
    return;
  }
  result.trace_hash = text_of(summary, "trace_hash");
  const auto checks = summary.find("checks");
  if (checks != summary.end() && checks->is_array())
    for (std::size_t i = 0; i < checks->size(); ++i) result.checks.push_back(read_check((*checks)[i], i));

  const std::string status = text_of(summary, "status");
  if (status != "ok" && status != "completed") {
    const std::string message = text_of(summary, "message");
    if (status == "failed" && !message.empty())
      result.run_error = fmt::format("the run failed: {}", message);
    else if (status == "interrupted" && message.starts_with("interrupted"))
      result.run_error = fmt::format("the run was {}", message);
    else
      result.run_error = fmt::format("the run ended with status '{}'{}", status, message.empty() ? "" : ": " + message);
  } else if (checks == summary.end() || !checks->is_array()) {
    result.run_error = "the run's summary.json has no \"checks\" (this vecusim does not evaluate [[check]])";
  }
}

}  // namespace vecusim::cli
