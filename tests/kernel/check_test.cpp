// [[check]] kinds over signals: verdicts, violation counts and times on hand-made signals
// whose values at each step are known (a counter reads k at the step at k ms, a step source
// its final value from its time on), and the located errors of expressions and keys.
#include <gtest/gtest.h>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "check_run.hpp"
#include "vecusim/check_section.hpp"
#include "vecusim/error.hpp"
#include "vecusim/plants/basic_models.hpp"
#include "vecusim/scenario.hpp"
#include "vecusim/signal_checks.hpp"

namespace vecusim {
namespace {

// c.n is k at the commit at k ms (it counts from 0); s.y is 0 before 5 ms and 1 from 5 ms on.
// 20 ms in steps of 1 ms: commits at 0, 1, ..., 20 ms.
std::string scenario(const std::string& checks) {
  return R"([simulation]
stop_time = "20ms"
[[plant]]
name = "c"
model = "counter"
[[plant]]
name = "s"
model = "source"
params = { shape = "step", initial = 0.0, final = 1.0, at = "5ms" }
)" + checks;
}

using check_test::check;

std::unique_ptr<System> build(const std::string& checks) {
  ScenarioBuilder builder;
  plants::register_basic_models(builder.models());
  auto section = std::make_unique<CheckSection>();
  register_signal_check_kinds(*section);
  builder.add_section(std::move(section));
  return builder.build(Scenario::parse(scenario(checks), "checks.toml"));
}

class Checks : public check_test::CheckedRun {
 public:
  explicit Checks(const std::string& checks) : CheckedRun(build(checks), time_zero + std::chrono::milliseconds(20)) {}
};

std::string error_of(const std::string& checks) {
  return check_test::error_of([&] { build(checks); });
}

std::vector<double> times_ms(const CheckRecord& r) {
  std::vector<double> out;
  for (TimePoint t : r.violation_times()) out.push_back(static_cast<double>((t - time_zero).count()) / 1e6);
  return out;
}

TEST(SignalChecks, AlwaysCountsEachRunOfStepsWhereTheConditionFailsOnce) {
  const Checks run(check("below five", "always", "condition = \"c.n < 5\"") +
                   check("not three or seven", "always", "condition = \"c.n != 3 and c.n != 7\"") +
                   check("holds", "always", "condition = \"c.n >= 0\""));
  const CheckRecord& below = run.record("below five");
  EXPECT_EQ(below.verdict(), Verdict::fail);
  EXPECT_EQ(below.violations(), 1u);  // 5 ms to the end is one run of steps
  EXPECT_EQ(times_ms(below), std::vector<double>{5});
  EXPECT_EQ(below.message(), "at 0.005 s: does not hold (c.n = 5); in violation for 15ms in all");
  const CheckRecord& gaps = run.record("not three or seven");
  EXPECT_EQ(gaps.violations(), 2u);
  EXPECT_EQ(times_ms(gaps), (std::vector<double>{3, 7}));
  EXPECT_EQ(gaps.message(), "at 0.003 s: does not hold (c.n = 3) (2 violations); in violation for 2ms in all");
  EXPECT_EQ(run.record("holds").verdict(), Verdict::pass);
  EXPECT_EQ(run.record("holds").message(), "held at all 21 steps");  // the commits at 0, 1, ..., 20 ms
  EXPECT_EQ(run.report().verdict(), Verdict::fail);
}

TEST(SignalChecks, NeverLooksOnlyInsideItsWindowUntilExcluded) {
  const Checks run(check("twelve inside", "never", "condition = \"c.n == 12\"\nfrom = \"10ms\"\nuntil = \"15ms\"") +
                   check("twelve excluded", "never", "condition = \"c.n == 12\"\nuntil = \"12ms\"") +
                   check("two before", "never", "condition = \"c.n == 2\"\nfrom = \"3ms\""));
  EXPECT_EQ(times_ms(run.record("twelve inside")), std::vector<double>{12});
  EXPECT_EQ(run.record("twelve excluded").verdict(), Verdict::pass);
  EXPECT_EQ(run.record("two before").verdict(), Verdict::pass);
}

TEST(SignalChecks, EventuallyPassesAtItsFirstStepFailsAtTheEndOrErrsBeforeItsWindow) {
  const Checks run(check("reaches eight", "eventually", "condition = \"c.n >= 8\"\nfrom = \"2ms\"") +
                   check("never a hundred", "eventually", "condition = \"c.n > 100\"") +
                   check("too late", "eventually", "condition = \"c.n > 0\"\nfrom = \"30ms\""));
  EXPECT_EQ(run.record("reaches eight").verdict(), Verdict::pass);
  EXPECT_EQ(run.record("reaches eight").message(), "first held at 0.008 s");
  const CheckRecord& never = run.record("never a hundred");
  EXPECT_EQ(never.verdict(), Verdict::fail);
  EXPECT_EQ(times_ms(never), std::vector<double>{20});  // the run's last step
  EXPECT_EQ(run.record("too late").verdict(), Verdict::error);
  EXPECT_EQ(run.report().verdict(), Verdict::error);
}

TEST(SignalChecks, AtComparesAValueWithItsToleranceAtTheFirstStepAtOrAfterItsTime) {
  const Checks run(
      check("ten at five", "at", "at = \"5ms\"\nvalue = \"c.n * 2\"\nexpected = 10.0") +
      check("eleven at five", "at", "at = \"5ms\"\nvalue = \"c.n * 2\"\nexpected = 11.0\ntolerance = 0.5") +
      check("within one", "at", "at = \"5ms\"\nvalue = \"c.n * 2\"\nexpected = 11.0\ntolerance = 1.0") +
      check("condition", "at", "at = \"7.5ms\"\ncondition = \"c.n == 8 and s.y == 1\"") +
      check("after the end", "at", "at = \"50ms\"\ncondition = \"c.n > 0\""));
  EXPECT_EQ(run.record("ten at five").verdict(), Verdict::pass);
  EXPECT_EQ(run.record("ten at five").message(), "c.n * 2 = 10 (expected 10 ± 0)");
  EXPECT_EQ(times_ms(run.record("eleven at five")), std::vector<double>{5});
  EXPECT_EQ(run.record("within one").verdict(), Verdict::pass);
  EXPECT_EQ(run.record("condition").verdict(), Verdict::pass);  // the step at 8 ms
  EXPECT_EQ(run.record("after the end").verdict(), Verdict::error);
  EXPECT_EQ(run.record("after the end").message(), "the run ended at 0.02 s before 0.05 s");
}

TEST(SignalChecks, ResponseMeasuresEachReactionAndReportsTheLateOnesAtTheirTrigger) {
  // The trigger rises at 5 ms; c.n >= 8 from 8 ms on: a reaction of 3 ms.
  const Checks run(
      check("late", "response", "trigger = \"s.y > 0.5\"\nresponse = \"c.n >= 8\"\nwithin = \"2ms\"") +
      check("in time", "response", "trigger = \"s.y > 0.5\"\nresponse = \"c.n >= 8\"\nwithin = \"3ms\"") +
      check("short", "response",
            "trigger = \"s.y > 0.5\"\nresponse = \"c.n >= 8 and c.n < 11\"\nwithin = \"3ms\"\nhold = \"5ms\"") +
      check("held", "response",
            "trigger = \"s.y > 0.5\"\nresponse = \"c.n >= 8 and c.n < 11\"\nwithin = \"3ms\"\nhold = \"3ms\""));
  const CheckRecord& late = run.record("late");
  EXPECT_EQ(late.verdict(), Verdict::fail);
  EXPECT_EQ(times_ms(late), std::vector<double>{5});
  EXPECT_EQ(late.message(), "at 0.005 s: no response within 2ms (at the trigger: s.y = 1); 1 trigger");
  const CheckRecord& in_time = run.record("in time");
  EXPECT_EQ(in_time.verdict(), Verdict::pass);
  EXPECT_EQ(in_time.message(), "1 trigger, max reaction 3ms (trigger at 0.005 s)");
  // True at 8, 9 and 10 ms, false at 11: held 3 ms.
  EXPECT_EQ(times_ms(run.record("short")), std::vector<double>{11});
  EXPECT_EQ(run.record("held").verdict(), Verdict::pass);
}

TEST(SignalChecks, SummaryListsEveryCheckAndTheWorstVerdict) {
  const Checks run(check("a", "always", "condition = \"c.n < 5\"") + check("b", "never", "condition = \"c.n > 100\""));
  const nlohmann::json& s = run.summary();
  EXPECT_EQ(s["verdict"], "fail");
  ASSERT_EQ(s["checks"].size(), 2u);
  EXPECT_EQ(s["checks"][0]["name"], "a");
  EXPECT_EQ(s["checks"][0]["verdict"], "fail");
  EXPECT_EQ(s["checks"][0]["violations"], 1);
  EXPECT_DOUBLE_EQ(s["checks"][0]["first_violation_s"].get<double>(), 0.005);
  EXPECT_EQ(s["checks"][0]["reads"], nlohmann::json::array({"c.n"}));
  EXPECT_EQ(s["checks"][1]["verdict"], "pass");
  EXPECT_TRUE(s["checks"][1]["first_violation_s"].is_null());
}

TEST(SignalChecks, NotAndOrAndFunctionsAreThereAsWords) {
  const Checks run(check("words", "always", "condition = \"not (c.n > 3) or c.n >= 4\"") +
                   check("functions", "always", "condition = \"abs(min(c.n, 3) - max(3, 2)) <= 3 && !false\""));
  EXPECT_EQ(run.record("words").verdict(), Verdict::pass);
  EXPECT_EQ(run.record("functions").verdict(), Verdict::pass);
}

TEST(SignalChecks, AnUnknownSignalIsLocatedInTheStringWithTheClosestName) {
  // Line 13 of the scenario; `condition = "` is 13 characters and 'c.m' the 13th of the string.
  const std::string message = error_of(check("x", "always", "condition = \"c.n > 0 and c.m >= 0\""));
  EXPECT_NE(message.find("checks.toml:13:26: error: [[check]] 'x': 'condition' no signal 'c.m'; did you mean 'c.n'?"),
            std::string::npos)
      << message;
}

TEST(SignalChecks, ASyntaxErrorIsLocatedWhereTheExpressionBreaks) {
  const std::string message = error_of(check("x", "always", "condition = \"c.n >= \""));
  EXPECT_NE(message.find("checks.toml:13:21: error: [[check]] 'x': 'condition' unexpected end of expression"),
            std::string::npos)
      << message;
  EXPECT_NE(error_of(check("x", "always", "condition = \"sqr(c.n) > 1\"")).find("'sqr' is no function"),
            std::string::npos);
  EXPECT_NE(error_of(check("x", "always", "condition = \" \"")).find("'condition' is empty"), std::string::npos);
}

TEST(SignalChecks, KindsAndKeysAreChecked) {
  EXPECT_NE(error_of(check("x", "alway", "condition = \"c.n > 0\""))
                .find("is 'alway', which is not a check kind; did you mean 'always'?"),
            std::string::npos);
  EXPECT_NE(error_of(check("x", "always", "condition = \"c.n > 0\"\nconditon = 1")).find("unknown key 'conditon'"),
            std::string::npos);
  const std::string twice =
      error_of(check("x", "always", "condition = \"c.n > 0\"") + check("x", "never", "condition = \"c.n > 0\""));
  EXPECT_NE(twice.find("'name' is 'x', which names the check at checks.toml:11:8 already"), std::string::npos) << twice;
  EXPECT_NE(error_of(check("x", "at", "at = \"1ms\"\nfrom = \"1ms\"\ncondition = \"c.n > 0\""))
                .find("'from' is no key of an 'at' check"),
            std::string::npos);
  EXPECT_NE(error_of(check("x", "at", "at = \"1ms\"")).find("needs 'condition', or 'value' and 'expected'"),
            std::string::npos);
  EXPECT_NE(error_of(check("x", "response", "trigger = \"c.n > 0\"\nresponse = \"c.n > 1\"")).find("'within'"),
            std::string::npos);
}

}  // namespace
}  // namespace vecusim
