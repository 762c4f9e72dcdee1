// [[stimulus]] with the kernel's kinds (set, step, ramp): what a component reads at each
// step, derived by hand from the entry, on a connected input, an output with two consumers
// and an input without a source, under Jacobi and Gauss-Seidel; `when` triggers; the report;
// the trace hash; and the located errors (lines and columns counted by hand, 1-based).
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "vecusim/error.hpp"
#include "vecusim/fault_section.hpp"
#include "vecusim/plants/basic_models.hpp"
#include "vecusim/scenario.hpp"
#include "vecusim/signal_faults.hpp"
#include "vecusim/signal_stimuli.hpp"
#include "vecusim/stimulus_section.hpp"

namespace vecusim {
namespace {

// Notes what its inputs hold at each of its steps: what a component sees.
class Probe final : public Component {
 public:
  struct Seen {
    TimePoint t;
    double u;
    std::int64_t n;
    bool b;
  };
  Probe(std::string name, const ConfigTable&) : Component(std::move(name)) {}
  std::string kind() const override { return "probe"; }
  void configure(ComponentContext& ctx) override {
    u_ = ctx.input<double>("u");
    n_ = ctx.input<std::int64_t>("n");
    b_ = ctx.input<bool>("b");
    ctx.set_stepped();
  }
  void step(TimePoint t, Duration) override { seen.push_back({t, u_.read(), n_.read(), b_.read()}); }

  std::vector<Seen> seen;

 private:
  Input<double> u_;
  Input<std::int64_t> n_;
  Input<bool> b_;
};

// Builds scenarios as the command line does: [[stimulus]] with the kernel's kinds, then
// [[fault]] with the signal faults.
class Builder {
 public:
  Builder() {
    plants::register_basic_models(builder_.models());
    builder_.models().add("probe", "notes its inputs u, n, b at each step",
                          [](const std::string& n, const ConfigTable& p) {
                            return std::unique_ptr<Component>(std::make_unique<Probe>(n, p));
                          });
    auto stimuli = std::make_unique<StimulusSection>();
    register_signal_stimulus_kinds(*stimuli);
    builder_.add_section(std::move(stimuli));
    auto faults = std::make_unique<FaultSection>();
    register_signal_fault_kinds(*faults);
    builder_.add_section(std::move(faults));
  }

  std::unique_ptr<System> build(const std::string& text) { return builder_.build(Scenario::parse(text, "s.toml")); }
  /// The build's error message, or "no error".
  std::string error(const std::string& text) {
    try {
      build(text);
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), errc::bad_scenario) << e.what();
      return e.what();
    }
    return "no error";
  }

 private:
  ScenarioBuilder builder_;
};

// The bits of some signals at every commit, after the connections copied.
class Samples final : public Observer {
 public:
  explicit Samples(std::vector<std::string> signals) : signals_(std::move(signals)) {}
  void sample(TimePoint, const SignalStore& store) override {
    for (std::size_t i = 0; i < signals_.size(); ++i) bits[signals_[i]].push_back(store.bits(*store.find(signals_[i])));
  }
  std::map<std::string, std::vector<std::uint64_t>> bits;

 private:
  std::vector<std::string> signals_;
};

struct Outcome {
  std::unique_ptr<System> system;
  Samples* samples = nullptr;

  const Probe& probe(const std::string& name = "p") const { return dynamic_cast<const Probe&>(*system->find(name)); }
  std::vector<double> u(const std::string& name = "p") const {
    std::vector<double> out;
    for (const Probe::Seen& s : probe(name).seen) out.push_back(s.u);
    return out;
  }
  std::vector<std::int64_t> n() const {
    std::vector<std::int64_t> out;
    for (const Probe::Seen& s : probe().seen) out.push_back(s.n);
    return out;
  }
  std::vector<bool> b() const {
    std::vector<bool> out;
    for (const Probe::Seen& s : probe().seen) out.push_back(s.b);
    return out;
  }
  std::vector<double> sampled(const std::string& signal) const {
    std::vector<double> out;
    for (std::uint64_t bits : samples->bits.at(signal)) out.push_back(from_bits<double>(bits));
    return out;
  }
  const StimulusRecord& record(const std::string& name) const {
    for (const StimulusRecord& r : dynamic_cast<const StimulusReport&>(*system->find("stimuli")).records())
      if (r.name() == name) return r;
    throw std::runtime_error("no stimulus " + name);
  }
  std::string hash() const { return system->kernel().trace().hex(); }
};

Outcome run(const std::string& text, std::vector<std::string> sampled = {}) {
  Builder builder;
  Outcome r;
  r.system = builder.build(text);
  auto samples = std::make_unique<Samples>(std::move(sampled));
  r.samples = samples.get();
  r.system->add_observer(std::move(samples));
  r.system->initialize();
  r.system->run_until(ScenarioBuilder::read_simulation(Scenario::parse(text, "s.toml")).stop_time);
  r.system->finish();
  return r;
}

// A constant 2.0 into the probe p, 1 ms macro step, `stop` long: the probe steps at 0, 1,
// ..., stop ms.
std::string scenario(const std::string& stimuli, const std::string& coupling = "jacobi", int stop_ms = 9) {
  return fmt::format(R"([simulation]
stop_time = "{}ms"
coupling = "{}"
[[plant]]
name = "src"
model = "source"
params = {{ value = 2.0 }}
[[plant]]
name = "p"
model = "probe"
[[connect]]
from = "src.y"
to = "p.u"
)",
                     stop_ms, coupling) +
         stimuli;
}

std::string stimulus(const std::string& name, const std::string& kind, const std::string& keys,
                     const std::string& signal = "p.u") {
  return fmt::format("[[stimulus]]\nname = \"{}\"\nkind = \"{}\"\nsignal = \"{}\"\n{}\n", name, kind, signal, keys);
}

// `before` up to step `from` (excluded), `inside` from there to step `until` (excluded), then
// `after`; one value per step from 0 to `last`.
std::vector<double> steps(int last, int from, int until, double before, double inside, double after) {
  std::vector<double> out;
  for (int k = 0; k <= last; ++k) out.push_back(k < from ? before : k < until ? inside : after);
  return out;
}

TEST(SignalStimuli, ASetOnAConnectedInputIsReadFromTheStepAtItsTime) {
  for (const char* coupling : {"jacobi", "gauss-seidel"}) {
    SCOPED_TRACE(coupling);
    const Outcome r = run(scenario(stimulus("s", "set", "value = 7.0\nat = \"10ms\""), coupling, 14), {"src.y", "p.u"});
    ASSERT_EQ(r.probe().seen.size(), 15u);
    EXPECT_EQ(r.probe().seen[10].t, time_zero + 10ms);
    // Every step at 10 ms or later reads the stimulus, in both couplings; the source is untouched.
    EXPECT_EQ(r.u(), steps(14, 10, 15, 2.0, 7.0, 7.0));
    EXPECT_EQ(r.sampled("p.u"), steps(14, 10, 15, 2.0, 7.0, 7.0));
    EXPECT_EQ(r.sampled("src.y"), std::vector<double>(15, 2.0));
    EXPECT_EQ(r.record("s").count(), 5u);
    EXPECT_EQ(r.record("s").first(), time_zero + 10ms);
    EXPECT_EQ(r.record("s").last(), time_zero + 14ms);
    EXPECT_EQ(r.record("s").target(), "p.u (input, from src.y)");
  }
}

TEST(SignalStimuli, AWindowEndsExactlyAtUntil) {
  for (const char* coupling : {"jacobi", "gauss-seidel"}) {
    SCOPED_TRACE(coupling);
    const Outcome r = run(scenario(stimulus("s", "set", "value = -1.5\nfrom = \"3ms\"\nuntil = \"6ms\""), coupling));
    EXPECT_EQ(r.u(), steps(9, 3, 6, 2.0, -1.5, 2.0));
    EXPECT_EQ(r.record("s").count(), 3u);
    EXPECT_EQ(r.record("s").first(), time_zero + 3ms);
    EXPECT_EQ(r.record("s").last(), time_zero + 5ms);
  }
}

TEST(SignalStimuli, WithoutTimesASetLastsTheWholeRun) {
  const Outcome r = run(scenario(stimulus("s", "set", "value = 7")));
  EXPECT_EQ(r.u(), std::vector<double>(10, 7.0));
  EXPECT_EQ(r.record("s").count(), 10u);
}

TEST(SignalStimuli, AStepHoldsItsValueFromAtToTheEnd) {
  const Outcome r = run(scenario(stimulus("s", "step", "value = 9\nat = \"4ms\"")));
  EXPECT_EQ(r.u(), steps(9, 4, 10, 2.0, 9.0, 9.0));
}

TEST(SignalStimuli, ARampIsLinearInItsWindowThenHoldsItsEnd) {
  const Outcome r = run(scenario(
      stimulus("r", "ramp", "start_value = 0.3\nend_value = -1.7\nfrom = \"2ms\"\nuntil = \"9ms\""), "jacobi", 12));
  const std::vector<double> u = r.u();
  ASSERT_EQ(u.size(), 13u);
  for (int k = 0; k <= 12; ++k) {
    SCOPED_TRACE(k);
    if (k < 2)
      EXPECT_EQ(u[k], 2.0);
    else if (k < 9)
      EXPECT_EQ(u[k], 0.3 + (-1.7 - 0.3) * ((k - 2) / 7.0));  // start + (end - start) * (t - from) / (until - from)
    else
      EXPECT_EQ(u[k], -1.7);
  }
  EXPECT_EQ(r.record("r").count(), 11u);  // 2 .. 12 ms: the ramp and its end value
}

TEST(SignalStimuli, ARampStartsFromTheValueTheSignalHoldsThen) {
  const Outcome r = run(scenario(stimulus("r", "ramp", "end_value = 4\nfrom = \"2ms\"\nuntil = \"4ms\"")));
  EXPECT_EQ(r.u(), (std::vector<double>{2, 2, 2, 3, 4, 4, 4, 4, 4, 4}));
}

TEST(SignalStimuli, AnInputWithoutSourceIsWrittenAtEachCommit) {
  for (const char* coupling : {"jacobi", "gauss-seidel"}) {
    SCOPED_TRACE(coupling);
    // p.n and p.b have no source: they read their initial value (0, false) outside the windows.
    const Outcome r = run(scenario(stimulus("n", "set", "value = 5\nfrom = \"3ms\"\nuntil = \"6ms\"", "p.n") +
                                       stimulus("b", "step", "value = true\nat = \"7ms\"", "p.b"),
                                   coupling),
                          {"p.n"});
    EXPECT_EQ(r.n(), (std::vector<std::int64_t>{0, 0, 0, 5, 5, 5, 0, 0, 0, 0}));
    EXPECT_EQ(r.b(), (std::vector<bool>{false, false, false, false, false, false, false, true, true, true}));
    // Written before the commit's samples: a recorder of the input sees what the probe reads.
    std::vector<std::int64_t> sampled;
    for (std::uint64_t bits : r.samples->bits.at("p.n")) sampled.push_back(from_bits<std::int64_t>(bits));
    EXPECT_EQ(sampled, r.n());
    EXPECT_EQ(r.record("n").count(), 3u);
    EXPECT_EQ(r.record("n").target(), "p.n (input without source)");
  }
}

TEST(SignalStimuli, ARampOnAnInputWithoutSourceStartsFromItsInitialValue) {
  const Outcome r = run(scenario(stimulus("r", "ramp", "end_value = 3\nfrom = \"1ms\"\nuntil = \"4ms\"", "p.n")));
  EXPECT_EQ(r.n(), (std::vector<std::int64_t>{0, 0, 1, 2, 3, 3, 3, 3, 3, 3}));
}

TEST(SignalStimuli, OnAnOutputEveryConsumerReadsItAndTheOutputKeepsItsValue) {
  for (const char* coupling : {"jacobi", "gauss-seidel"}) {
    SCOPED_TRACE(coupling);
    const Outcome r = run(scenario(R"([[plant]]
name = "q"
model = "probe"
[[connect]]
from = "src.y"
to = "q.u"
)",
                                   coupling) +
                              stimulus("s", "set", "value = 7\nat = \"3ms\"", "src.y"),
                          {"src.y"});
    EXPECT_EQ(r.u("p"), steps(9, 3, 10, 2.0, 7.0, 7.0));
    EXPECT_EQ(r.u("q"), steps(9, 3, 10, 2.0, 7.0, 7.0));
    EXPECT_EQ(r.sampled("src.y"), std::vector<double>(10, 2.0));
    EXPECT_EQ(r.record("s").count(), 7u);  // once per step, though it delivers to two inputs
    EXPECT_EQ(r.record("s").target(), "src.y (output, to p.u, q.u)");
  }
}

TEST(SignalStimuli, IntegerSignalsAreRoundedToTheNearest) {
  const std::string counter = R"([simulation]
stop_time = "7ms"
[[plant]]
name = "c"
model = "counter"
[[plant]]
name = "p"
model = "probe"
[[connect]]
from = "c.n"
to = "p.n"
)";
  // The counter alone: p.n reads k at the step at k ms.
  EXPECT_EQ(run(counter).n(), (std::vector<std::int64_t>{0, 1, 2, 3, 4, 5, 6, 7}));
  // Halves away from zero.
  EXPECT_EQ(run(counter + stimulus("s", "set", "value = 2.5\nfrom = \"2ms\"\nuntil = \"4ms\"", "p.n") +
                stimulus("t", "set", "value = -2.5\nfrom = \"4ms\"\nuntil = \"5ms\"", "p.n"))
                .n(),
            (std::vector<std::int64_t>{0, 1, 3, 3, -3, 5, 6, 7}));
  // 0, 2.5, 5, 7.5, then 10.
  EXPECT_EQ(
      run(counter + stimulus("r", "ramp", "start_value = 0\nend_value = 10\nfrom = \"2ms\"\nuntil = \"6ms\"", "p.n"))
          .n(),
      (std::vector<std::int64_t>{0, 1, 0, 3, 5, 8, 10, 10}));
  EXPECT_EQ(run(counter + stimulus("s", "set", "value = 1e30\nat = \"6ms\"", "p.n")).n(),
            (std::vector<std::int64_t>{0, 1, 2, 3, 4, 5, INT64_MAX, INT64_MAX}));
}

TEST(SignalStimuli, ABooleanSignalTakesTrueAndFalse) {
  const std::string text = scenario(R"([[plant]]
name = "th"
model = "threshold"
params = { level = 10.0 }
[[connect]]
from = "th.above"
to = "p.b"
)") + stimulus("b", "set", "value = true\nfrom = \"2ms\"\nuntil = \"4ms\"", "p.b");
  EXPECT_EQ(run(text).b(), (std::vector<bool>{false, false, true, true, false, false, false, false, false, false}));
}

TEST(SignalStimuli, StimuliOnOneSignalApplyInTheOrderOfTheirEntries) {
  // The later entry wins while it is active; a ramp that holds its end value hides the ones
  // before it for good.
  const Outcome r = run(scenario(stimulus("a", "set", "value = 7\nfrom = \"2ms\"\nuntil = \"8ms\"") +
                                 stimulus("b", "set", "value = 9\nfrom = \"4ms\"\nuntil = \"6ms\"")));
  EXPECT_EQ(r.u(), (std::vector<double>{2, 2, 7, 7, 9, 9, 7, 7, 2, 2}));
  const Outcome held = run(scenario(stimulus("a", "set", "value = 7\nfrom = \"1ms\"\nuntil = \"8ms\"") +
                                    stimulus("r", "ramp", "end_value = 5\nfrom = \"3ms\"\nuntil = \"5ms\"")));
  EXPECT_EQ(held.u(), (std::vector<double>{2, 7, 7, 7, 6, 5, 5, 5, 5, 5}));
}

TEST(SignalStimuli, AFaultOnTheConnectionChangesWhatTheStimulusDelivers) {
  const Outcome r = run(scenario(stimulus("s", "set", "value = 7\nat = \"2ms\"") + R"([[fault]]
name = "f"
kind = "signal-offset"
signal = "p.u"
offset = 1
from = "4ms"
until = "6ms"
)"));
  EXPECT_EQ(r.u(), (std::vector<double>{2, 2, 7, 7, 8, 8, 7, 7, 7, 7}));
}

// ---- when ------------------------------------------------------------------------------

// A counter c (c.n = k at the commit at k ms) beside the constant into p.
std::string counted(const std::string& stimuli, int stop_ms = 12) {
  return scenario(R"([[plant]]
name = "c"
model = "counter"
)",
                  "jacobi", stop_ms) +
         stimuli;
}

TEST(SignalStimuli, WhenStartsOneMacroStepAfterTheConditionBecomesTrue) {
  // True from the commit at 3 ms: the stimulus starts at 4 ms and lasts 2 ms.
  const Outcome r = run(counted(stimulus("s", "set", "value = 7\nwhen = \"c.n >= 3\"\nduration = \"2ms\"")));
  EXPECT_EQ(r.u(), steps(12, 4, 6, 2.0, 7.0, 2.0));
  EXPECT_EQ(r.record("s").count(), 2u);
  EXPECT_EQ(r.record("s").first(), time_zero + 4ms);
  // Without a duration it lasts to the end; a condition true at the first commit starts it at
  // the second.
  EXPECT_EQ(run(counted(stimulus("s", "set", "value = 7\nwhen = \"c.n >= 0\""))).u(), steps(12, 1, 13, 2.0, 7.0, 7.0));
}

TEST(SignalStimuli, WhenWithRepeatStartsAgainEachTimeTheConditionBecomesTrue) {
  const std::string condition = "when = \"(c.n >= 2 and c.n < 4) or c.n >= 7\"\nduration = \"1ms\"";
  // True at 2, 3 and from 7 on: triggers at 2 (starts at 3) and, with repeat, at 7 (starts at 8).
  EXPECT_EQ(run(counted(stimulus("s", "set", "value = 7\n" + condition))).u(), steps(12, 3, 4, 2.0, 7.0, 2.0));
  const Outcome r = run(counted(stimulus("s", "set", "value = 7\nrepeat = true\n" + condition)));
  EXPECT_EQ(r.u(), (std::vector<double>{2, 2, 2, 7, 2, 2, 2, 2, 7, 2, 2, 2, 2}));
  EXPECT_EQ(r.record("s").count(), 2u);
  EXPECT_EQ(r.record("s").last(), time_zero + 8ms);
}

TEST(SignalStimuli, ATriggeredRampRunsOverItsDurationFromTheTrigger) {
  const Outcome r = run(counted(stimulus("r", "ramp", "end_value = 4\nwhen = \"c.n == 3\"\nduration = \"2ms\"")));
  EXPECT_EQ(r.u(), (std::vector<double>{2, 2, 2, 2, 2, 3, 4, 4, 4, 4, 4, 4, 4}));
}

TEST(SignalStimuli, TriggersAreInTheTraceHash) {
  // The stimulus drives an input nobody reads: only its trigger is observable.
  const std::string unread = counted(stimulus("s", "set", "value = 7\nwhen = \"c.n >= 3\"", "p.n"));
  const std::string never = counted(stimulus("s", "set", "value = 7\nwhen = \"c.n >= 300\"", "p.n"));
  EXPECT_EQ(run(unread).hash(), run(unread).hash());
  EXPECT_NE(run(unread).hash(), run(never).hash());
}

// ---- determinism and results ------------------------------------------------------------

TEST(SignalStimuli, TheSameScenarioGivesTheSameHashAndAStimulusChangesIt) {
  // A gain after the probe's input makes the stimulus observable in an output.
  const std::string gain = R"([[plant]]
name = "g"
model = "gain"
[[connect]]
from = "src.y"
to = "g.u"
)";
  const std::string with =
      scenario(gain + stimulus("s", "ramp", "end_value = 5\nfrom = \"2ms\"\nuntil = \"6ms\"", "g.u"));
  const std::string without = scenario(gain);
  EXPECT_EQ(run(with).hash(), run(with).hash());
  EXPECT_NE(run(with).hash(), run(without).hash());
}

TEST(SignalStimuli, TheReportSaysWhatEachStimulusDid) {
  const Outcome r = run(scenario(stimulus("s", "set", "value = 7\nfrom = \"3ms\"\nuntil = \"6ms\"") +
                                 stimulus("late", "step", "value = 1\nat = \"1s\"")));
  nlohmann::json summary;
  r.system->report(summary);
  const nlohmann::json& s = summary.at("stimuli").at("s");
  EXPECT_EQ(s.at("kind"), "set");
  EXPECT_EQ(s.at("target"), "p.u (input, from src.y)");
  EXPECT_EQ(s.at("applied"), 3);
  EXPECT_DOUBLE_EQ(s.at("first_s").get<double>(), 0.003);
  EXPECT_DOUBLE_EQ(s.at("last_s").get<double>(), 0.005);
  const nlohmann::json& late = summary.at("stimuli").at("late");
  EXPECT_EQ(late.at("applied"), 0);
  EXPECT_TRUE(late.at("first_s").is_null());
  EXPECT_TRUE(late.at("last_s").is_null());

  const std::string text = r.system->summary_text();
  EXPECT_NE(text.find("stimuli: 2\n"), std::string::npos) << text;
  EXPECT_NE(
      text.find("  s                    set                      3          3ms          5ms  p.u (input, from src.y)"),
      std::string::npos)
      << text;
  EXPECT_NE(
      text.find("  late                 step                     0            -            -  p.u (input, from src.y)"),
      std::string::npos)
      << text;
}

// ---- errors -----------------------------------------------------------------------------

// Lines 1-13 are the scenario of scenario(); the first stimulus starts at line 14, its `name`
// is at line 15, `kind` at 16, `signal` at 17, and the keys given to entry() start at line 18.
std::string entry(const std::string& kind, const std::string& keys, const std::string& signal = "p.u") {
  return scenario(stimulus("s", kind, keys, signal));
}

TEST(SignalStimuli, TheCommonKeysHaveLocatedErrors) {
  Builder b;
  EXPECT_EQ(b.error(scenario("[[stimulus]]\nname = \"s\"\nkind = \"sett\"\nsignal = \"p.u\"\nvalue = 1\n")),
            "s.toml:16:8: error: [[stimulus]] 's': 'kind' is 'sett', which is not a stimulus kind; did you mean "
            "'set'? The kinds are:\n"
            "  ramp             signal goes linearly from `start_value` to `end_value` from `from` to `until` (with "
            "`when`: `duration`), then holds `end_value`\n"
            "  set              signal reads `value` in the window (`at`, `from`, `until`; with `when`: `duration`)\n"
            "  step             signal reads `value` from `at` (or the trigger) to the end of the run");
  EXPECT_EQ(b.error(scenario(stimulus("s", "set", "value = 1") + stimulus("s", "set", "value = 2"))),
            "s.toml:20:8: error: [[stimulus]] 's': 'name' is 's', which names the stimulus at s.toml:15:8 already");
  EXPECT_EQ(b.error(entry("set", "value = 1\nvalu = 2")),
            "s.toml:19:1: error: [[stimulus]] 's': unknown key 'valu'; did you mean 'value'?");
  EXPECT_EQ(b.error(entry("set", "value = 1\nat = \"-1ms\"")),
            "s.toml:19:6: error: [[stimulus]] 's': 'at' must not be negative");
  EXPECT_EQ(b.error(entry("set", "value = 1\nat = \"1ms\"\nuntil = \"2ms\"")),
            "s.toml:20:9: error: [[stimulus]] 's': 'until' and 'at' exclude each other: a stimulus starts at an "
            "instant ('at') or has a window ('from', 'until')");
  EXPECT_EQ(b.error(entry("set", "value = 1\nfrom = \"2ms\"\nuntil = \"2ms\"")),
            "s.toml:20:9: error: [[stimulus]] 's': 'until' is 2ms, which is not after 'from' (2ms)");
  EXPECT_EQ(b.error(entry("set", "value = 1\nwhen = \"p.u > 1\"\nfrom = \"2ms\"")),
            "s.toml:20:8: error: [[stimulus]] 's': 'from' is no key of a stimulus with 'when', which starts at its "
            "trigger (one macro step after its condition becomes true)");
  EXPECT_EQ(b.error(entry("set", "value = 1\nrepeat = true")),
            "s.toml:19:10: error: [[stimulus]] 's': 'repeat' needs 'when': only a stimulus with a condition repeats");
  // Into the condition's text, at the name that is no signal.
  EXPECT_EQ(b.error(entry("set", "value = 1\nwhen = \"src.yy > 1\"")),
            "s.toml:19:9: error: [[stimulus]] 's': 'when' no signal 'src.yy'; did you mean 'src.y'?");
}

TEST(SignalStimuli, ASignalThatCannotBeDrivenIsALocatedError) {
  Builder b;
  EXPECT_EQ(b.error(entry("set", "value = 1", "p.uu")),
            "s.toml:17:10: error: [[stimulus]] 's': 'signal' cannot be driven: no signal 'p.uu'; did you mean 'p.u'?");
  // An output that feeds nothing.
  EXPECT_EQ(b.error(scenario(R"([[plant]]
name = "lone"
model = "source"
)" + stimulus("s", "set", "value = 1", "lone.y"))),
            "s.toml:20:10: error: [[stimulus]] 's': 'signal' is 'lone.y', an output that feeds no input: a stimulus "
            "there reaches nothing");
}

TEST(SignalStimuli, TheKindsKeysHaveLocatedErrors) {
  Builder b;
  EXPECT_EQ(b.error(entry("set", "")), "s.toml:14:1: error: [[stimulus]] 's': missing key 'value'");
  EXPECT_EQ(b.error(entry("set", "value = true")),
            "s.toml:18:9: error: [[stimulus]] 's': 'value' is a boolean, but 'p.u' is a real signal: give a number");
  EXPECT_EQ(b.error(entry("set", "value = 1", "p.b")),
            "s.toml:18:9: error: [[stimulus]] 's': 'value' must be true or false for the boolean signal 'p.b'");
  EXPECT_EQ(b.error(entry("set", "value = nan", "p.n")),
            "s.toml:18:9: error: [[stimulus]] 's': 'value' must be a finite number for the integer signal 'p.n'");
  EXPECT_EQ(b.error(entry("set", "value = 1\nduration = \"1ms\"")),
            "s.toml:19:12: error: [[stimulus]] 's': 'duration' is the length of a stimulus with 'when'; a window "
            "ends at 'until'");
  EXPECT_EQ(b.error(entry("set", "value = 1\nwhen = \"p.u > 1\"\nduration = \"0ms\"")),
            "s.toml:20:12: error: [[stimulus]] 's': 'duration' must be above 0");
  EXPECT_EQ(b.error(entry("step", "value = 1")), "s.toml:14:1: error: [[stimulus]] 's': missing key 'at'");
  EXPECT_EQ(b.error(entry("step", "value = 1\nfrom = \"1ms\"")),
            "s.toml:19:8: error: [[stimulus]] 's': 'from' is no key of a step, which holds its value from 'at' to the "
            "end of the run (a window is kind = \"set\")");
  EXPECT_EQ(b.error(entry("ramp", "end_value = 1\nfrom = \"1ms\"")),
            "s.toml:14:1: error: [[stimulus]] 's': a ramp needs 'from' and 'until' (or 'when' and 'duration'): 'until' "
            "is missing");
  EXPECT_EQ(b.error(entry("ramp", "end_value = 1\nat = \"1ms\"")),
            "s.toml:19:6: error: [[stimulus]] 's': 'at' is no key of a ramp, which needs a window: 'from' and 'until'");
  EXPECT_EQ(b.error(entry("ramp", "end_value = inf\nfrom = \"1ms\"\nuntil = \"2ms\"")),
            "s.toml:18:13: error: [[stimulus]] 's': 'end_value' must be a finite number");
  EXPECT_EQ(b.error(entry("ramp", "end_value = 1\nwhen = \"p.u > 1\"")),
            "s.toml:14:1: error: [[stimulus]] 's': missing key 'duration'");
  EXPECT_EQ(b.error(entry("ramp", "end_value = 1\nfrom = \"1ms\"\nuntil = \"2ms\"", "p.b")),
            "s.toml:17:10: error: [[stimulus]] 's': 'signal' is 'p.b', a boolean signal; a ramp drives real and "
            "integer signals (a boolean one takes kind = \"set\" or \"step\")");
}

TEST(SignalStimuli, EveryStimulusErrorIsReportedAtOnce) {
  Builder b;
  const std::string text = entry("set", "value = 1", "p.uu") + stimulus("t", "set", "value = true");
  const std::string message = b.error(text);
  EXPECT_NE(message.find("s.toml:17:10: error: [[stimulus]] 's': 'signal' cannot be driven"), std::string::npos)
      << message;
  EXPECT_NE(message.find("s.toml:23:9: error: [[stimulus]] 't': 'value' is a boolean"), std::string::npos) << message;
}

}  // namespace
}  // namespace vecusim
