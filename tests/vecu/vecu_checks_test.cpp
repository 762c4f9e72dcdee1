// The vECU host's [[check]] kinds (vecu-overrun, vecu-executions) on the test plug-ins, with
// the located errors of their keys. Expected values come from the task periods, the
// execution times and the vecu-overrun fault, counted by hand in the comments. At one
// instant the macro step's commit (where a check samples) comes before the vECUs' tasks
// (kernel/include/vecusim/event.hpp), and a run to T runs the events at T too.
#include <gtest/gtest.h>

#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "check_run.hpp"
#include "vecu_test_support.hpp"
#include "vecusim/check_section.hpp"
#include "vecusim/fault_section.hpp"
#include "vecusim/vecu/task_scheduler.hpp"
#include "vecusim/vecu/vecu_checks.hpp"
#include "vecusim/vecu/vecu_faults.hpp"

namespace vecusim::vecu {
namespace {

using namespace std::chrono_literals;
using testing::at;
using testing::test_plugin;

// The vECU and bus sections, the vecu-* faults and the vecu-* checks.
std::unique_ptr<System> build(const std::string& text) {
  ScenarioBuilder builder;
  plants::register_basic_models(builder.models());
  bus::register_sections(builder);
  register_sections(builder);
  auto faults = std::make_unique<FaultSection>();
  register_vecu_fault_kinds(*faults);
  builder.add_section(std::move(faults));
  auto checks = std::make_unique<CheckSection>();
  register_vecu_check_kinds(*checks);
  builder.add_section(std::move(checks));
  return builder.build(Scenario::parse(text, "test.toml"));
}

std::string error_of(const std::string& text) {
  return check_test::error_of([&] { build(text); });
}

class Checked : public check_test::CheckedRun {
 public:
  explicit Checked(const std::string& text)
      : CheckedRun(build(text), ScenarioBuilder::read_simulation(Scenario::parse(text, "test.toml")).stop_time) {}
  const TaskScheduler::TaskStats& task(const std::string& name) const {
    const auto& s = testing::vecu(system(), "c").scheduler();
    for (std::size_t i = 0; i < s.tasks().size(); ++i)
      if (s.tasks()[i].name == name) return s.stats()[i];
    throw std::logic_error("no task " + name);
  }
};

// counter_vecu as "c" (Task_1ms every 1 ms from 0, its runnable "add"), run for `stop`;
// `extra` goes into the [[vecu]] entry, `rest` after it.
std::string counter(const std::string& stop, const std::string& extra, const std::string& rest,
                    const std::string& plugin = "counter_vecu") {
  return fmt::format("[simulation]\nstop_time = \"{}\"\n\n[[vecu]]\nname = \"c\"\nplugin = \"{}\"\n{}\n", stop,
                     test_plugin(plugin), extra) +
         rest;
}

std::string check(const std::string& name, const std::string& kind, const std::string& keys) {
  return fmt::format("[[check]]\nname = \"{}\"\nkind = \"{}\"\nvecu = \"c\"\n{}\n", name, kind, keys);
}

const std::string execution_time = "[vecu.runnables.add]\nexecution_time = \"400us\"\n";

std::string stretched(const std::string& window) {
  return "[[fault]]\nname = \"slow\"\nkind = \"vecu-overrun\"\nvecu = \"c\"\ntask = \"Task_1ms\"\nfactor = 3\n" +
         window + "\n";
}

// ---- vecu-overrun ---------------------------------------------------------------------------

TEST(VecuOverrunCheck, ReportsEachOverrunAtItsActivation) {
  // 400 us every 1 ms; x3 for the jobs that start in [10 ms, 20 ms): the job of 10 ms takes
  // 1.2 ms and is still running at 11 ms, whose activation is the overrun (and is lost); the
  // next job starts at 12 ms and overruns 13 ms, and so on: 11, 13, 15, 17, 19 ms. The job of
  // 20 ms is not stretched.
  const std::vector<TimePoint> overruns{at(11ms), at(13ms), at(15ms), at(17ms), at(19ms)};
  const Checked run(
      counter("30ms", execution_time,
              stretched("from = \"10ms\"\nuntil = \"20ms\"") + check("any", "vecu-overrun", "") +
                  check("one task", "vecu-overrun", "task = \"Task_1ms\"") +
                  check("window", "vecu-overrun", "task = \"Task_1ms\"\nfrom = \"14ms\"\nuntil = \"19ms\"")));
  ASSERT_EQ(run.task("Task_1ms").overrun_times, overruns);
  const CheckRecord& any = run.record("any");
  EXPECT_EQ(any.verdict(), Verdict::fail);
  EXPECT_EQ(any.violation_times(), overruns);
  EXPECT_EQ(any.message(),
            "at 0.011 s: task 'Task_1ms' of vECU 'c' was activated before its last activation ended (5 violations)");
  EXPECT_EQ(any.reads(), std::vector<std::string>{"c"});
  EXPECT_EQ(run.record("one task").violation_times(), overruns);
  EXPECT_EQ(run.record("one task").reads(), std::vector<std::string>{"c.Task_1ms"});
  // [14 ms, 19 ms): 15 and 17 ms; 19 ms is the window's end, outside.
  EXPECT_EQ(run.record("window").violation_times(), (std::vector<TimePoint>{at(15ms), at(17ms)}));
}

TEST(VecuOverrunCheck, PassesWithoutOverruns) {
  // x2: 800 us still fits the 1 ms period.
  const Checked run(counter("30ms", execution_time,
                            "[[fault]]\nname = \"slow\"\nkind = \"vecu-overrun\"\nvecu = \"c\"\ntask = "
                            "\"Task_1ms\"\nfactor = 2\n\n" +
                                check("any", "vecu-overrun", "")));
  EXPECT_EQ(run.task("Task_1ms").overruns, 0u);
  EXPECT_EQ(run.record("any").verdict(), Verdict::pass);
  EXPECT_EQ(run.record("any").message(), "no overrun");
}

TEST(VecuOverrunCheck, CountsEveryOverrunNotOnlyThoseTheOsKeptTimesFor) {
  // x3 from 0 on: overruns at 1, 3, .., 299 ms, 150 in 300 ms; the OS keeps the times of the
  // first 100 (1 .. 199 ms), the check counts all 150 (and keeps 100 times too).
  const Checked run(counter("300ms", execution_time, stretched("") + check("any", "vecu-overrun", "")));
  ASSERT_EQ(run.task("Task_1ms").overruns, 150u);
  const CheckRecord& any = run.record("any");
  EXPECT_EQ(any.violations(), 150u);
  EXPECT_EQ(any.first_violation(), at(1ms));
  EXPECT_EQ(any.violation_times().back(), at(199ms));  // the check keeps 100 times too
  EXPECT_NE(any.message().find("(150 violations)"), std::string::npos) << any.message();
}

// After the 100th overrun the OS keeps no times, but the check sees every overrun as it
// happens: a window there has its 25 overruns (251, 253, .., 299 ms).
TEST(VecuOverrunCheck, FailsForOverrunsInItsWindowAfterTheOsStoppedKeepingTimes) {
  const Checked run(
      counter("300ms", execution_time, stretched("") + check("late", "vecu-overrun", "from = \"250ms\"")));
  const CheckRecord& late = run.record("late");
  EXPECT_EQ(late.verdict(), Verdict::fail);
  EXPECT_EQ(late.violations(), 25u);
  EXPECT_EQ(late.first_violation(), at(251ms));
}

// ---- vecu-executions ------------------------------------------------------------------------

TEST(VecuExecutions, CountsTheActivationsThatEndedInTheWindow) {
  // Without execution times a job ends at its activation. 20 ms: activations at 0, 1, .., 20
  // ms. The whole run (the run does the tasks at 20 ms too): 21. Until 20 ms: the commit at
  // 20 ms comes before the task of 20 ms, 0 .. 19 ms: 20. [5 ms, 15 ms): 5 .. 14 ms, 10.
  const Checked run(counter(
      "20ms", "",
      check("run", "vecu-executions", "task = \"Task_1ms\"\nmin = 21\nmax = 21") +
          check("until", "vecu-executions", "task = \"Task_1ms\"\nmin = 20\nmax = 20\nuntil = \"20ms\"") +
          check("middle", "vecu-executions",
                "task = \"Task_1ms\"\nmin = 10\nmax = 10\nfrom = \"5ms\"\nuntil = \"15ms\"") +
          check("too many", "vecu-executions", "task = \"Task_1ms\"\nmax = 20") +
          check("too few", "vecu-executions", "task = \"Task_1ms\"\nmin = 22") +
          check("window too many", "vecu-executions",
                "task = \"Task_1ms\"\nmax = 9\nfrom = \"5ms\"\nuntil = \"15ms\"") +
          check("runnable", "vecu-executions", "runnable = \"add\"\nmin = 21\nmax = 21") +
          check("after the run", "vecu-executions", "task = \"Task_1ms\"\nmin = 1\nfrom = \"30ms\"") +
          // No commit at 10.5 ms: the count stops at the commit of 10 ms (jobs of 0 .. 9 ms).
          check("between steps", "vecu-executions", "task = \"Task_1ms\"\nmin = 10\nmax = 10\nuntil = \"10.5ms\"")));
  ASSERT_EQ(run.task("Task_1ms").completions, 21u);
  EXPECT_EQ(run.record("run").verdict(), Verdict::pass);
  EXPECT_EQ(run.record("run").message(), "task 'Task_1ms' ran 21 times");
  EXPECT_EQ(run.record("run").reads(), std::vector<std::string>{"c.Task_1ms"});
  EXPECT_EQ(run.record("until").message(), "task 'Task_1ms' ran 20 times");
  EXPECT_EQ(run.record("middle").message(), "task 'Task_1ms' ran 10 times");
  EXPECT_EQ(run.record("between steps").message(), "task 'Task_1ms' ran 10 times");
  // A count out of range is one violation, when the window ends: the run's end, or `until`.
  const CheckRecord& many = run.record("too many");
  EXPECT_EQ(many.violation_times(), std::vector<TimePoint>{at(20ms)});
  EXPECT_EQ(many.message(), "at 0.02 s: task 'Task_1ms' ran 21 times, not 0 to 20");
  EXPECT_EQ(run.record("too few").message(), "at 0.02 s: task 'Task_1ms' ran 21 times, not at least 22");
  const CheckRecord& window = run.record("window too many");
  EXPECT_EQ(window.violation_times(), std::vector<TimePoint>{at(15ms)});
  EXPECT_EQ(window.message(), "at 0.015 s: task 'Task_1ms' ran 10 times, not 0 to 9");
  // The runnable runs once per activation of its task.
  EXPECT_EQ(run.record("runnable").message(), "runnable 'add' (task 'Task_1ms') ran 21 times");
  EXPECT_EQ(run.record("runnable").reads(), std::vector<std::string>{"c.add"});
  EXPECT_EQ(run.record("after the run").verdict(), Verdict::error);
  EXPECT_EQ(run.record("after the run").message(), "the run ended before the check's window began");
}

TEST(VecuExecutions, WithAnExecutionTimeAJobCountsAtItsEnd) {
  // 400 us: the jobs of 0 .. 19 ms end at 0.4 .. 19.4 ms, the one of 20 ms after the run: 20.
  // [5 ms, 15 ms): the jobs that end at 5.4 .. 14.4 ms, 10.
  const Checked run(
      counter("20ms", execution_time,
              check("run", "vecu-executions", "task = \"Task_1ms\"\nmin = 0") +
                  check("middle", "vecu-executions", "runnable = \"add\"\nmin = 0\nfrom = \"5ms\"\nuntil = \"15ms\"")));
  EXPECT_EQ(run.record("run").message(), "task 'Task_1ms' ran 20 times");
  EXPECT_EQ(run.record("middle").message(), "runnable 'add' (task 'Task_1ms') ran 10 times");
}

TEST(VecuExecutions, ARunnableCountsAsItsTask) {
  // two_rates: Fast every 2 ms (fast_step), Slow every 4 ms (slow_step). 20 ms: Fast at 0, 2,
  // .., 20 ms (11), Slow at 0, 4, .., 20 ms (6).
  const Checked run(counter("20ms", "",
                            check("slow", "vecu-executions", "runnable = \"slow_step\"\nmin = 6\nmax = 6") +
                                check("fast", "vecu-executions", "runnable = \"fast_step\"\nmin = 11\nmax = 11") +
                                check("slow task", "vecu-executions", "task = \"Slow\"\nmin = 6\nmax = 6"),
                            "two_rates"));
  EXPECT_EQ(run.record("slow").message(), "runnable 'slow_step' (task 'Slow') ran 6 times");
  EXPECT_EQ(run.record("fast").message(), "runnable 'fast_step' (task 'Fast') ran 11 times");
  EXPECT_EQ(run.record("slow task").verdict(), Verdict::pass);
  EXPECT_EQ(run.report().verdict(), Verdict::pass);
  EXPECT_EQ(run.summary()["verdict"], "pass");
}

// ---- located errors -------------------------------------------------------------------------

struct BadKeys {
  const char* name;  // of the test case
  const char* keys;  // of the [[check]] 'x' from its kind on
  int line;          // in the check: 1 is its [[check]] line, 2 its name, 3 its kind, ...
  int column;
  const char* message;
};

class VecuCheckErrors : public ::testing::TestWithParam<BadKeys> {};

TEST_P(VecuCheckErrors, NameTheKeyAndItsPlace) {
  // Lines 1-9: [simulation], the vECU "c" with an execution time for "add"; the check from 10.
  const std::string text = counter("20ms", execution_time, "[[check]]\nname = \"x\"\n" + std::string(GetParam().keys));
  ASSERT_EQ(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(text.find("[[check]]")), '\n'), 9)
      << text;
  EXPECT_EQ(error_of(text), fmt::format("test.toml:{}:{}: error: [[check]] 'x': {}", 9 + GetParam().line,
                                        GetParam().column, GetParam().message))
      << text;
}

INSTANTIATE_TEST_SUITE_P(
    Keys, VecuCheckErrors,
    ::testing::Values(
        BadKeys{"UnknownVecu", "kind = \"vecu-overrun\"\nvecu = \"cc\"", 4, 8,
                "'vecu' is 'cc', which is not a [[vecu]] of the scenario; did you mean 'c'?"},
        BadKeys{"MissingVecu", "kind = \"vecu-overrun\"", 1, 1, "missing key 'vecu'"},
        BadKeys{"UnknownTask", "kind = \"vecu-overrun\"\nvecu = \"c\"\ntask = \"Task_1m\"", 5, 8,
                "'task' is 'Task_1m', which is not a task of vECU 'c'; did you mean 'Task_1ms'?"},
        BadKeys{"TaskNotAString", "kind = \"vecu-overrun\"\nvecu = \"c\"\ntask = 1", 5, 8,
                "'task' must be a string, not an integer"},
        BadKeys{"ExecutionsUnknownTask", "kind = \"vecu-executions\"\nvecu = \"c\"\ntask = \"Task_2ms\"\nmin = 1", 5, 8,
                "'task' is 'Task_2ms', which is not a task of vECU 'c'; did you mean 'Task_1ms'?"},
        BadKeys{"UnknownRunnable", "kind = \"vecu-executions\"\nvecu = \"c\"\nrunnable = \"ad\"\nmin = 1", 5, 12,
                "'runnable' is 'ad', which is not a runnable of vECU 'c'; did you mean 'add'?"},
        BadKeys{"TaskAndRunnable",
                "kind = \"vecu-executions\"\nvecu = \"c\"\ntask = \"Task_1ms\"\nrunnable = \"add\"\nmin = 1", 6, 12,
                "'runnable' and 'task' exclude each other: name one"},
        BadKeys{"NeitherTaskNorRunnable", "kind = \"vecu-executions\"\nvecu = \"c\"\nmin = 1", 4, 8,
                "'vecu' needs 'task' or 'runnable', what it counts"},
        BadKeys{"NoRange", "kind = \"vecu-executions\"\nvecu = \"c\"\ntask = \"Task_1ms\"", 4, 8,
                "'vecu' needs 'min', 'max' or both, the range of the count"},
        BadKeys{"NegativeMin", "kind = \"vecu-executions\"\nvecu = \"c\"\ntask = \"Task_1ms\"\nmin = -1", 6, 7,
                "'min' must not be negative"},
        BadKeys{"MaxBelowMin", "kind = \"vecu-executions\"\nvecu = \"c\"\ntask = \"Task_1ms\"\nmin = 5\nmax = 3", 7, 7,
                "'max' is 3, below 'min' (5)"},
        BadKeys{"MisspelledKey", "kind = \"vecu-executions\"\nvecu = \"c\"\ntask = \"Task_1ms\"\nmax = 3\nmaxx = 4", 7,
                1, "unknown key 'maxx'; did you mean 'max'?"}),
    [](const ::testing::TestParamInfo<BadKeys>& param) { return std::string(param.param.name); });

}  // namespace
}  // namespace vecusim::vecu
