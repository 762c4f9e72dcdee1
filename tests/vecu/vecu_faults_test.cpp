// The vecu-* [[fault]] kinds: a freeze loses the activations of its window, a crash stops a
// vECU's outputs and frames for good and the summary says when, a reset makes the plug-in's
// instance (and its library's globals) new, an overrun factor stretches a task's jobs into
// overruns; every key with a place in its error. Expected values come from the task periods
// and execution times, counted by hand in the comments.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "vecu_test_support.hpp"
#include "vecusim/bus/can_bus_component.hpp"
#include "vecusim/fault_section.hpp"
#include "vecusim/vecu/task_scheduler.hpp"
#include "vecusim/vecu/vecu_faults.hpp"

namespace vecusim::vecu {
namespace {

using testing::at;
using testing::test_plugin;
using testing::value;

// The test support's builder with the [[fault]] section (last, as it must find the vECUs)
// and this module's kinds only.
std::unique_ptr<System> build(std::string_view text) {
  ScenarioBuilder builder;
  plants::register_basic_models(builder.models());
  bus::register_sections(builder);
  register_sections(builder);
  auto faults = std::make_unique<FaultSection>();
  register_vecu_fault_kinds(*faults);
  builder.add_section(std::move(faults));
  return builder.build(Scenario::parse(text, "test.toml"));
}

std::string build_error(std::string_view text) {
  try {
    build(text);
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), errc::bad_scenario) << e.what();
    return e.what();
  }
  return "no error";
}

// counter_vecu as "c": Task_1ms adds 1 to `count` at every activation; `extra` goes into
// the [[vecu]] entry.
std::string counter(const std::string& extra = "", const std::string& plugin = "counter_vecu") {
  return "[simulation]\nstop_time = \"100ms\"\n\n[[vecu]]\nname = \"c\"\nplugin = \"" + test_plugin(plugin) + "\"\n" +
         extra + "\n";
}

std::string fault(const std::string& name, const std::string& kind, const std::string& keys) {
  return "[[fault]]\nname = \"" + name + "\"\nkind = \"" + kind + "\"\nvecu = \"c\"\n" + keys + "\n";
}

const FaultRecord& record(const System& system, std::string_view name) {
  const auto* report = dynamic_cast<const FaultReport*>(system.find("faults"));
  if (report == nullptr) throw std::logic_error("no fault report");
  for (const FaultRecord& r : report->records())
    if (r.name() == name) return r;
  throw std::logic_error("no fault " + std::string(name));
}

const TaskScheduler::TaskStats& task_stats(System& system, const std::string& task) {
  const auto& s = testing::vecu(system, "c").scheduler();
  for (std::size_t i = 0; i < s.tasks().size(); ++i)
    if (s.tasks()[i].name == task) return s.stats()[i];
  throw std::logic_error("no task " + task);
}

std::int64_t count(const System& system) { return value<std::int64_t>(system, "c.count"); }

// ---- vecu-freeze ---------------------------------------------------------------------------

TEST(VecuFreeze, LosesExactlyTheActivationsInItsWindow) {
  // Every 1 ms from 0: the window [20 ms, 70 ms) holds the activations at 20, 21, ..., 69 ms,
  // 50 of them. Before it 20 activations (0 .. 19 ms) made count 20; it stays there until
  // the activation at 70 ms.
  auto system = build(counter() + fault("hang", "vecu-freeze", "from = \"20ms\"\nuntil = \"70ms\""));
  system->run_until(at(19ms));
  EXPECT_EQ(count(*system), 20);
  system->run_until(at(69ms));
  EXPECT_EQ(count(*system), 20);
  system->run_until(at(70ms));
  EXPECT_EQ(count(*system), 21);
  system->run_until(at(100ms));
  const FaultRecord& r = record(*system, "hang");
  EXPECT_EQ(r.count(), 50u);
  EXPECT_EQ(r.first(), at(20ms));
  EXPECT_EQ(r.last(), at(69ms));
  EXPECT_EQ(task_stats(*system, "Task_1ms").activations, 101u - 50u);  // 0 .. 100 ms, less the lost
  EXPECT_EQ(task_stats(*system, "Task_1ms").overruns, 0u);
}

TEST(VecuFreeze, CountsTheActivationsOfThePeriodInItsWindow) {
  // Every 10 ms from 0: [25 ms, 75 ms) holds 30, 40, 50, 60, 70 ms. count is 3 after the
  // activations at 0, 10, 20 ms and 4 from the one at 80 ms.
  auto system = build(counter("[vecu.tasks.Task_1ms]\nperiod = \"10ms\"\n") +
                      fault("hang", "vecu-freeze", "from = \"25ms\"\nuntil = \"75ms\""));
  system->run_until(at(79ms));
  EXPECT_EQ(count(*system), 3);
  system->run_until(at(80ms));
  EXPECT_EQ(count(*system), 4);
  EXPECT_EQ(record(*system, "hang").count(), 5u);
  EXPECT_EQ(record(*system, "hang").first(), at(30ms));
  EXPECT_EQ(record(*system, "hang").last(), at(70ms));
}

TEST(VecuFreeze, HoldsTheRunningJobUntilItsEnd) {
  // The job of 20 ms takes 300 us and would end at 20.3 ms; it has had 100 us when the freeze
  // begins at 20.1 ms and gets its other 200 us from 20.5 ms: it ends at 20.7 ms. No
  // activation falls into [20.1, 20.5) ms.
  auto system = build(counter("[vecu.runnables.add]\nexecution_time = \"300us\"\n") +
                      fault("hang", "vecu-freeze", "from = \"20.1ms\"\nuntil = \"20.5ms\""));
  system->run_until(at(20699us));
  EXPECT_EQ(count(*system), 20);
  system->run_until(at(20700us));
  EXPECT_EQ(count(*system), 21);
  system->run_until(at(30ms));
  EXPECT_EQ(record(*system, "hang").count(), 0u);
  EXPECT_EQ(task_stats(*system, "Task_1ms").max_response, 700us);
  EXPECT_EQ(task_stats(*system, "Task_1ms").overruns, 0u);
}

TEST(VecuFreeze, WithoutAnEndLastsToTheEndOfTheRun) {
  // From 10.1 ms on every activation is lost: 11, 12, ..., 100 ms, 90 of them. The job of
  // 10 ms (10 .. 10.3 ms) is held at 10.1 ms and never ends: its output never appears.
  auto system = build(counter("[vecu.runnables.add]\nexecution_time = \"300us\"\n") +
                      fault("hang", "vecu-freeze", "from = \"10.1ms\""));
  system->run_until(at(100ms));
  EXPECT_EQ(count(*system), 10);  // the job of 10 ms never ended
  EXPECT_EQ(record(*system, "hang").count(), 90u);
  EXPECT_EQ(task_stats(*system, "Task_1ms").completions, 10u);
}

// ---- vecu-crash ----------------------------------------------------------------------------

TEST(VecuCrash, StopsTheOutputsAndTheRunGoesOnToSayWhen) {
  // The activations of 0 .. 29 ms ran (count 30); from 30 ms none.
  auto system = build(counter() + fault("c dies", "vecu-crash", "from = \"30ms\""));
  system->run_until(at(29ms));
  EXPECT_EQ(count(*system), 30);
  system->run_until(at(100ms));
  EXPECT_EQ(count(*system), 30);
  system->finish();
  EXPECT_FALSE(system->finish_failure());
  EXPECT_EQ(task_stats(*system, "Task_1ms").activations, 30u);

  const FaultRecord& r = record(*system, "c dies");
  EXPECT_EQ(r.count(), 1u);
  EXPECT_EQ(r.first(), at(30ms));
  nlohmann::json summary;
  system->report(summary);
  EXPECT_EQ(summary["vecus"]["c"]["crashed_at_s"], 0.03);
  EXPECT_EQ(summary["faults"]["c dies"]["fired"], 1);
  EXPECT_EQ(summary["faults"]["c dies"]["first_s"], 0.03);
  EXPECT_NE(system->summary_text().find("crashed at t=30ms (fault 'c dies'): its tasks stopped\n"), std::string::npos)
      << system->summary_text();
}

TEST(VecuCrash, StopsTheFramesOfItsCanController) {
  // tx sends its count in frame 0x100 every 1 ms (Com's main function, after its task): the
  // frames of 0 .. 4 ms carry 1 .. 5. It crashes at 5 ms, before that instant's tasks: no
  // frame from then on, and rx keeps seeing 5.
  const std::string probe =
      "plugin = \"" + test_plugin("com_probe") + "\"\ncategory = 2\n[[vecu.can]]\nbus = \"can0\"\n";
  const std::string signals = "signals = [{ port = \"tx_count\", start_bit = 0, length = 16 }]\n";
  auto system = build(
      "[simulation]\nstop_time = \"20ms\"\n\n[[bus]]\nname = \"can0\"\nbitrate = 500000\n\n"
      "[[vecu]]\nname = \"tx\"\n" +
      probe + "[[vecu.pdu]]\nname = \"Values\"\nid = 0x100\ndirection = \"tx\"\nperiod = \"1ms\"\n" + signals +
      "\n[[vecu]]\nname = \"rx\"\n" + probe +
      "[[vecu.pdu]]\nname = \"Values\"\nid = 0x100\ndirection = \"rx\"\n"
      "signals = [{ port = \"rx_count\", start_bit = 0, length = 16 }]\n\n"
      "[[fault]]\nname = \"tx dies\"\nkind = \"vecu-crash\"\nvecu = \"tx\"\nfrom = \"5ms\"\n");
  system->run_until(at(20ms));
  auto& can = dynamic_cast<bus::CanBusComponent&>(*system->find("can0"));
  EXPECT_EQ(can.bus().id_statistics().at(0).frames, 5u);
  EXPECT_EQ(value<std::int64_t>(*system, "rx.seen_count"), 5);
  EXPECT_EQ(value<std::int64_t>(*system, "rx.seen_rx_indications"), 5);
  // Its last activation, at 4 ms, had seen the confirmations of the frames of 0 .. 3 ms.
  EXPECT_EQ(value<std::int64_t>(*system, "tx.seen_tx_confirmations"), 4);
}

// ---- vecu-reset ----------------------------------------------------------------------------

TEST(VecuReset, BringsTheStateBackToItsInitialValueAtTheResetTime) {
  // 50 activations before 50 ms (count 50); the new instance counts from 0, and its task
  // (offset 0) runs at 50 ms: count 1, then 10 at 59 ms.
  auto system = build(counter() + fault("reboot", "vecu-reset", "from = \"50ms\""));
  system->run_until(at(49ms));
  EXPECT_EQ(count(*system), 50);
  system->run_until(at(50ms));
  EXPECT_EQ(count(*system), 1);
  system->run_until(at(59ms));
  EXPECT_EQ(count(*system), 10);
  EXPECT_EQ(record(*system, "reboot").count(), 1u);
  EXPECT_EQ(record(*system, "reboot").first(), at(50ms));
  system->run_until(at(100ms));
  system->finish();
  EXPECT_FALSE(system->finish_failure());
  nlohmann::json summary;
  system->report(summary);
  EXPECT_EQ(summary["vecus"]["c"]["reset_times_s"], nlohmann::json::array({0.05}));
}

TEST(VecuReset, StartsTheTasksAgainFromTheirOffsets) {
  // Offset 300 us: activations at 0.3, 1.3, ..., 49.3 ms (count 50). At the reset the output
  // gets its declared initial value 0 and the task comes next at 50.3 ms.
  auto system =
      build(counter("[vecu.tasks.Task_1ms]\noffset = \"300us\"\n") + fault("reboot", "vecu-reset", "from = \"50ms\""));
  system->run_until(at(49900us));
  EXPECT_EQ(count(*system), 50);
  system->run_until(at(50ms));
  EXPECT_EQ(count(*system), 0);
  system->run_until(at(50299us));
  EXPECT_EQ(count(*system), 0);
  system->run_until(at(50300us));
  EXPECT_EQ(count(*system), 1);
}

TEST(VecuReset, StartsTheGlobalsOfCStyleCodeAfresh) {
  // global_counter counts in a global variable: the new instance runs in a new copy of the
  // library, whose global starts at 0 again.
  auto system = build(counter("", "global_counter") + fault("reboot", "vecu-reset", "from = \"50ms\""));
  system->run_until(at(49ms));
  EXPECT_EQ(count(*system), 50);
  system->run_until(at(50ms));
  EXPECT_EQ(count(*system), 1);
}

TEST(VecuReset, BringsACrashedVecuBack) {
  // Dead from 20 ms (count 20), created again at 40 ms.
  auto system = build(counter() + fault("dies", "vecu-crash", "from = \"20ms\"") +
                      fault("reboot", "vecu-reset", "from = \"40ms\""));
  system->run_until(at(39ms));
  EXPECT_EQ(count(*system), 20);
  system->run_until(at(40ms));
  EXPECT_EQ(count(*system), 1);
  system->run_until(at(100ms));
  EXPECT_EQ(count(*system), 61);  // 40 .. 100 ms
  EXPECT_NE(system->summary_text().find("crashed at t=20ms (fault 'dies'): its tasks stopped, until a reset\n"),
            std::string::npos)
      << system->summary_text();
}

// ---- vecu-overrun --------------------------------------------------------------------------

TEST(VecuOverrun, AFactorStretchesJobsIntoOverruns) {
  // 400 us every 1 ms; x3 in [10 ms, 20 ms): the job of 10 ms takes 1.2 ms, so the activation
  // at 11 ms finds it running (an overrun) and is lost; the job of 12 ms again, ... Stretched:
  // the jobs of 10, 12, 14, 16, 18 ms; overruns at 11, 13, 15, 17, 19 ms. The job of 20 ms
  // is outside the window (the job of 18 ms ended at 19.2 ms).
  auto system =
      build(counter("[vecu.runnables.add]\nexecution_time = \"400us\"\n") +
            fault("slow", "vecu-overrun", "task = \"Task_1ms\"\nfactor = 3\nfrom = \"10ms\"\nuntil = \"20ms\""));
  system->run_until(at(100ms));
  const auto& s = task_stats(*system, "Task_1ms");
  EXPECT_EQ(s.overruns, 5u);
  EXPECT_EQ(s.overrun_times, (std::vector<TimePoint>{at(11ms), at(13ms), at(15ms), at(17ms), at(19ms)}));
  EXPECT_EQ(s.max_response, 1200us);
  EXPECT_EQ(record(*system, "slow").count(), 5u);
  EXPECT_EQ(record(*system, "slow").first(), at(10ms));
  EXPECT_EQ(record(*system, "slow").last(), at(18ms));
}

TEST(VecuOverrun, AJobThatStillFitsItsPeriodDoesNotOverrun) {
  // x2: 800 us < 1 ms, every job of 10 .. 19 ms is stretched and none overruns.
  auto system =
      build(counter("[vecu.runnables.add]\nexecution_time = \"400us\"\n") +
            fault("slow", "vecu-overrun", "task = \"Task_1ms\"\nfactor = 2\nfrom = \"10ms\"\nuntil = \"20ms\""));
  system->run_until(at(100ms));
  EXPECT_EQ(task_stats(*system, "Task_1ms").overruns, 0u);
  EXPECT_EQ(task_stats(*system, "Task_1ms").max_response, 800us);
  EXPECT_EQ(record(*system, "slow").count(), 10u);
}

// ---- determinism and cost ------------------------------------------------------------------

std::string trace_of(const std::string& text) {
  auto system = build(text);
  system->run_until(at(100ms));
  return system->kernel().trace().hex();
}

TEST(VecuFaults, RepeatAndChangeNothingOutsideTheirWindows) {
  const std::string faulty = counter("[vecu.runnables.add]\nexecution_time = \"400us\"\n") +
                             fault("hang", "vecu-freeze", "from = \"20ms\"\nuntil = \"30ms\"") +
                             fault("slow", "vecu-overrun", "task = \"Task_1ms\"\nfactor = 3\nfrom = \"40ms\"") +
                             fault("reboot", "vecu-reset", "from = \"60ms\"") +
                             fault("dies", "vecu-crash", "from = \"80ms\"");
  EXPECT_EQ(trace_of(faulty), trace_of(faulty));
  // Faults that begin after the run leave it as it is without them.
  const std::string plain = counter("[vecu.runnables.add]\nexecution_time = \"400us\"\n");
  const std::string late = plain + fault("hang", "vecu-freeze", "from = \"1s\"\nuntil = \"2s\"") +
                           fault("slow", "vecu-overrun", "task = \"Task_1ms\"\nfactor = 3\nfrom = \"1s\"") +
                           fault("dies", "vecu-crash", "from = \"1s\"");
  EXPECT_EQ(trace_of(late), trace_of(plain));
  EXPECT_NE(trace_of(faulty), trace_of(plain));
}

// ---- errors --------------------------------------------------------------------------------

struct BadKey {
  const char* name;  // of the test case
  const char* kind;
  const char* keys;  // from line 12 of the scenario on
  const char* error;
};

class VecuFaultErrors : public ::testing::TestWithParam<BadKey> {};

TEST_P(VecuFaultErrors, NameTheKeyAndItsPlace) {
  // Lines 1-8: [simulation] and the vECU "c" with an execution time for "add"; 9-11: the
  // fault's header, name and kind; its own keys from line 12 on.
  const std::string text = counter("[vecu.runnables.add]\nexecution_time = \"400us\"") +
                           "[[fault]]\nname = \"f\"\nkind = \"" + GetParam().kind + "\"\n" + GetParam().keys + "\n";
  EXPECT_EQ(build_error(text), GetParam().error) << text;
}

INSTANTIATE_TEST_SUITE_P(
    Keys, VecuFaultErrors,
    ::testing::Values(
        BadKey{"MissingVecu", "vecu-crash", "from = \"1ms\"",
               "test.toml:9:1: error: [[fault]] 'f': missing key 'vecu'"},
        BadKey{"UnknownVecu", "vecu-crash", "vecu = \"cc\"",
               "test.toml:12:8: error: [[fault]] 'f': 'vecu' is 'cc', which is not a [[vecu]] of the scenario; "
               "did you mean 'c'?"},
        BadKey{"VecuNotAString", "vecu-freeze", "vecu = 3",
               "test.toml:12:8: error: [[fault]] 'f': 'vecu' must be a string, not an integer"},
        BadKey{"CrashWithUntil", "vecu-crash", "vecu = \"c\"\nuntil = \"2ms\"",
               "test.toml:13:9: error: [[fault]] 'f': 'until' is given, but a crash happens at one instant, 'from'"},
        BadKey{"ResetWithUntil", "vecu-reset", "vecu = \"c\"\nuntil = \"2ms\"",
               "test.toml:13:9: error: [[fault]] 'f': 'until' is given, but a reset happens at one instant, 'from'"},
        BadKey{"KeyOfAnotherKind", "vecu-reset", "vecu = \"c\"\ntask = \"Task_1ms\"",
               "test.toml:13:1: error: [[fault]] 'f': unknown key 'task'"},
        BadKey{"MissingTask", "vecu-overrun", "vecu = \"c\"\nfactor = 2",
               "test.toml:9:1: error: [[fault]] 'f': missing key 'task'"},
        BadKey{"UnknownTask", "vecu-overrun", "vecu = \"c\"\ntask = \"Task_1m\"\nfactor = 2",
               "test.toml:13:8: error: [[fault]] 'f': 'task' is 'Task_1m', which is not a task of vECU 'c'; did you "
               "mean 'Task_1ms'?"},
        BadKey{"TaskWithoutExecutionTime", "vecu-overrun", "vecu = \"c\"\ntask = \"Com_MainFunction\"\nfactor = 2",
               "test.toml:13:8: error: [[fault]] 'f': 'task' is 'Com_MainFunction', which has no execution time, so "
               "no factor can stretch it (give its runnables one: [[vecu]] 'c' runnables.<name>.execution_time)"},
        BadKey{"MissingFactor", "vecu-overrun", "vecu = \"c\"\ntask = \"Task_1ms\"",
               "test.toml:9:1: error: [[fault]] 'f': missing key 'factor'"},
        BadKey{"ZeroFactor", "vecu-overrun", "vecu = \"c\"\ntask = \"Task_1ms\"\nfactor = 0",
               "test.toml:14:10: error: [[fault]] 'f': 'factor' is 0, but must be greater than 0"},
        BadKey{"NegativeFactor", "vecu-overrun", "vecu = \"c\"\ntask = \"Task_1ms\"\nfactor = -1.5",
               "test.toml:14:10: error: [[fault]] 'f': 'factor' is -1.5, but must be greater than 0"},
        BadKey{"FactorNotANumber", "vecu-overrun", "vecu = \"c\"\ntask = \"Task_1ms\"\nfactor = \"x\"",
               "test.toml:14:10: error: [[fault]] 'f': 'factor' must be a number, not a string"}),
    [](const ::testing::TestParamInfo<BadKey>& param) { return std::string(param.param.name); });

}  // namespace
}  // namespace vecusim::vecu
