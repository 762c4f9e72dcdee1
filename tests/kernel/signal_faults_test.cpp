// Signal faults: what each kind makes of the value a connected input receives, derived by
// hand from its keys, inside its window and (untouched, bit for bit) outside; the noise's
// draws; Gauss-Seidel; and the located errors of the kinds' keys and of `signal`.
#include <cmath>

#include <fmt/format.h>

#include "fault_test_support.hpp"

namespace vecusim {
namespace {

using fault_test::Builder;
using fault_test::record;

// A source into a gain of 1 (g) and a second gain (h) for other faults, 10 ms in steps of 1 ms:
// eleven commits, at 0, 1, ..., 10 ms.
std::string chain(const std::string& faults, const std::string& source = "{ value = 2.0 }",
                  const std::string& coupling = "jacobi", int seed = 1) {
  return fmt::format(R"([simulation]
stop_time = "10ms"
coupling = "{}"
seed = {}
[[plant]]
name = "src"
model = "source"
params = {}
[[plant]]
name = "g"
model = "gain"
[[plant]]
name = "h"
model = "gain"
[[connect]]
from = "src.y"
to = ["g.u", "h.u"]
)",
                     coupling, seed, source) +
         faults;
}

std::string fault(const std::string& name, const std::string& kind, const std::string& keys,
                  const std::string& signal = "g.u") {
  return fmt::format("[[fault]]\nname = \"{}\"\nkind = \"{}\"\nsignal = \"{}\"\n{}\n", name, kind, signal, keys);
}

const std::string window = "from = \"3ms\"\nuntil = \"6ms\"";

// 2.0 at every commit except those at 3, 4 and 5 ms, which read `inside`.
std::vector<double> constant_with(double inside) { return {2, 2, 2, inside, inside, inside, 2, 2, 2, 2, 2}; }

TEST(SignalFaults, GainChangesTheValueOnlyInItsWindow) {
  const auto run = fault_test::run(chain(fault("f", "signal-gain", "gain = 1.5\n" + window)), {"g.u", "g.y", "h.u"});
  ASSERT_EQ(run.times.size(), 11u);
  EXPECT_EQ(run.real("g.u"), constant_with(3.0));
  // The gain's output follows one step later (Jacobi); the other input of the source is untouched.
  EXPECT_EQ(run.real("g.y"), (std::vector<double>{0, 2, 2, 2, 3, 3, 3, 2, 2, 2, 2}));
  EXPECT_EQ(run.real("h.u"), std::vector<double>(11, 2.0));
  const FaultRecord& r = record(*run.system, "f");
  EXPECT_EQ(r.count(), 3u);
  EXPECT_EQ(r.first(), time_zero + 3ms);
  EXPECT_EQ(r.last(), time_zero + 5ms);
}

TEST(SignalFaults, EachKindOnAConstant) {
  struct Case {
    const char* kind;
    std::string keys;
    double inside;
  };
  for (const Case& c :
       {Case{"signal-stuck", "value = 7.0", 7.0}, Case{"signal-offset", "offset = -0.5", 1.5},
        Case{"signal-gain", "gain = -3", -6.0}, Case{"signal-dropout", "", 0.0},
        Case{"signal-dropout", "value = -1.25", -1.25}, Case{"signal-noise", "stddev = 0.0\nmean = 0.25", 2.25}}) {
    SCOPED_TRACE(std::string(c.kind) + " " + c.keys);
    const auto run = fault_test::run(chain(fault("f", c.kind, c.keys + "\n" + window)), {"g.u"});
    EXPECT_EQ(run.real("g.u"), constant_with(c.inside));
    EXPECT_EQ(record(*run.system, "f").count(), 3u);
  }
}

TEST(SignalFaults, EachKindOnARampAndUntouchedOutsideBitForBit) {
  // src.y is 0, 0.5, 1, ... (500 per second); g.u is a function of it at the same commit.
  struct Case {
    const char* kind;
    std::string keys;
    double (*expected)(double);
  };
  const std::string ramp = "{ shape = \"ramp\", initial = 0.0, slope = 500.0 }";
  for (const Case& c : {Case{"signal-stuck", "value = 7.0", [](double) { return 7.0; }},
                        Case{"signal-offset", "offset = 0.1", [](double v) { return v + 0.1; }},
                        Case{"signal-gain", "gain = 1.5", [](double v) { return v * 1.5; }},
                        Case{"signal-dropout", "", [](double) { return 0.0; }}}) {
    SCOPED_TRACE(c.kind);
    const auto run = fault_test::run(chain(fault("f", c.kind, c.keys + "\n" + window), ramp), {"src.y", "g.u"});
    const auto& y = run.bits.at("src.y");
    const auto& u = run.bits.at("g.u");
    for (std::size_t k = 0; k < run.times.size(); ++k) {
      if (k >= 3 && k < 6)
        EXPECT_EQ(from_bits<double>(u[k]), c.expected(from_bits<double>(y[k]))) << k;
      else
        EXPECT_EQ(u[k], y[k]) << k;
    }
    EXPECT_NE(y[3], y[4]);
    // The source is neither 0 nor 7 in the window: every kind changed three steps.
    EXPECT_EQ(record(*run.system, "f").count(), 3u);
  }
}

TEST(SignalFaults, AWindowBeyondTheRunChangesNothing) {
  const auto plain = fault_test::run(chain(""), {});
  const auto late = fault_test::run(chain(fault("f", "signal-stuck", "value = 7.0\nfrom = \"10.5ms\"")), {});
  EXPECT_EQ(late.all, plain.all);  // every slot at every commit
  EXPECT_EQ(late.system->kernel().trace().hex(), plain.system->kernel().trace().hex());
  EXPECT_EQ(record(*late.system, "f").count(), 0u);
}

TEST(SignalFaults, WithoutFromAndUntilTheWholeRun) {
  const auto run = fault_test::run(chain(fault("f", "signal-stuck", "value = 7.0")), {"g.u"});
  EXPECT_EQ(run.real("g.u"), std::vector<double>(11, 7.0));
  EXPECT_EQ(record(*run.system, "f").count(), 11u);
  EXPECT_EQ(record(*run.system, "f").last(), time_zero + 10ms);
}

TEST(SignalFaults, AFaultThatChangesNothingDoesNotFire) {
  const auto run = fault_test::run(chain(fault("f", "signal-stuck", "value = 2.0\n" + window)), {"g.u"});
  EXPECT_EQ(run.real("g.u"), std::vector<double>(11, 2.0));
  EXPECT_EQ(record(*run.system, "f").count(), 0u);
}

TEST(SignalFaults, FaultsOnOneInputApplyInTheOrderOfTheirEntries) {
  const auto run =
      fault_test::run(chain(fault("plus one", "signal-offset", "offset = 1\nfrom = \"2ms\"\nuntil = \"8ms\"") +
                            fault("twice", "signal-gain", "gain = 2\nfrom = \"4ms\"\nuntil = \"6ms\"")),
                      {"g.u"});
  EXPECT_EQ(run.real("g.u"), (std::vector<double>{2, 2, 3, 3, 6, 6, 3, 3, 2, 2, 2}));
  EXPECT_EQ(record(*run.system, "plus one").count(), 6u);
  EXPECT_EQ(record(*run.system, "twice").count(), 2u);
}

// g.u at each commit of a noise fault on it, with or without a second noise fault elsewhere.
std::vector<double> noisy(int seed, bool other) {
  std::string faults = fault("n", "signal-noise", "stddev = 0.5\nmean = 0.1");
  if (other) faults = fault("before", "signal-noise", "stddev = 3", "h.u") + faults;
  return fault_test::run(chain(faults, "{ value = 2.0 }", "jacobi", seed), {"g.u"}).real("g.u");
}

TEST(SignalFaults, NoiseDrawsFromItsOwnStream) {
  // One draw per commit (every commit is in the window), from "fault/n" of the run's seed.
  RandomStreams streams(7);
  RandomStream& stream = streams.stream("fault/n");
  std::vector<double> expected;
  for (int k = 0; k < 11; ++k) expected.push_back(2.0 + stream.normal(0.1, 0.5));
  EXPECT_EQ(noisy(7, false), expected);
  EXPECT_EQ(noisy(7, false), noisy(7, false));
  EXPECT_NE(noisy(8, false), noisy(7, false));
  // Another fault, declared first and drawing too, does not shift this one's draws.
  EXPECT_EQ(noisy(7, true), noisy(7, false));
}

TEST(SignalFaults, IntegerSignalsAreRoundedToTheNearest) {
  // A counter: s.n reads k at the commit at k ms.
  const std::string text = R"([simulation]
stop_time = "7ms"
[[plant]]
name = "c"
model = "counter"
[[plant]]
name = "s"
model = "sink"
[[connect]]
from = "c.n"
to = "s.n"
)";
  const std::string w = "\nfrom = \"2ms\"\nuntil = \"5ms\"";
  EXPECT_EQ(fault_test::run(text + fault("f", "signal-offset", "offset = 2.6" + w, "s.n"), {"s.n"}).integer("s.n"),
            (std::vector<std::int64_t>{0, 1, 5, 6, 7, 5, 6, 7}));
  // 1, 1.5 and 2, halves away from zero.
  EXPECT_EQ(fault_test::run(text + fault("f", "signal-gain", "gain = 0.5" + w, "s.n"), {"s.n"}).integer("s.n"),
            (std::vector<std::int64_t>{0, 1, 1, 2, 2, 5, 6, 7}));
  EXPECT_EQ(fault_test::run(text + fault("f", "signal-stuck", "value = -1e30" + w, "s.n"), {"s.n"}).integer("s.n"),
            (std::vector<std::int64_t>{0, 1, INT64_MIN, INT64_MIN, INT64_MIN, 5, 6, 7}));
}

TEST(SignalFaults, GaussSeidelDeliversAtEveryWriteAndEveryCommit) {
  // A source that writes every step: the gain steps after it and reads the faulted value
  // in the same step; the fault fires once per step, though it delivers twice.
  const auto run = fault_test::run(
      chain(fault("f", "signal-gain", "gain = 1.5\n" + window), "{ value = 2.0 }", "gauss-seidel"), {"g.u", "g.y"});
  EXPECT_EQ(run.real("g.u"), constant_with(3.0));
  EXPECT_EQ(run.real("g.y"), (std::vector<double>{0, 2, 2, 2, 3, 3, 3, 2, 2, 2, 2}));
  EXPECT_EQ(record(*run.system, "f").count(), 3u);

  // A source that writes once: the fault still starts and ends on time.
  const std::string held = R"([simulation]
stop_time = "10ms"
coupling = "gauss-seidel"
[[plant]]
name = "src"
model = "hold"
params = { value = 2.0 }
[[plant]]
name = "g"
model = "gain"
[[connect]]
from = "src.y"
to = "g.u"
)";
  const auto once = fault_test::run(held + fault("f", "signal-stuck", "value = 7.0\n" + window), {"g.u"});
  EXPECT_EQ(once.real("g.u"), constant_with(7.0));
}

// Lines 1-21; the faults start at line 22, their `signal` is at line 25.
const std::string base = R"([simulation]
stop_time = "10ms"
[[plant]]
name = "src"
model = "source"
params = { value = 2.0 }
[[plant]]
name = "g"
model = "gain"
[[plant]]
name = "s"
model = "sink"
[[plant]]
name = "th"
model = "threshold"
[[connect]]
from = "src.y"
to = "g.u"
[[connect]]
from = "th.above"
to = "s.b"
)";

std::string entry(const std::string& kind, const std::string& rest) {
  return "[[fault]]\nname = \"f\"\nkind = \"" + kind + "\"\n" + rest;
}

TEST(SignalFaults, ASignalThatCannotBeFaultedIsALocatedError) {
  Builder b;
  EXPECT_EQ(b.error(base + entry("signal-stuck", "signal = \"g.uu\"\nvalue = 1\n")),
            "bad.toml:25:10: error: [[fault]] 'f': 'signal' cannot be faulted: no signal 'g.uu'; did you mean 'g.u'?");
  EXPECT_EQ(b.error(base + entry("signal-stuck", "signal = \"src.y\"\nvalue = 1\n")),
            "bad.toml:25:10: error: [[fault]] 'f': 'signal' is 'src.y', an output; a signal fault changes what an "
            "input receives: name an input it feeds ('g.u')");
  EXPECT_EQ(b.error(base + entry("signal-stuck", "signal = \"g.y\"\nvalue = 1\n")),
            "bad.toml:25:10: error: [[fault]] 'f': 'signal' is 'g.y', an output; a signal fault changes what an "
            "input receives: name a connected input");
  EXPECT_EQ(b.error(base + entry("signal-stuck", "signal = \"s.u\"\nvalue = 1\n")),
            "bad.toml:25:10: error: [[fault]] 'f': 'signal' is 's.u', an input that nothing is connected to: there "
            "is no value to change");
  EXPECT_EQ(b.error(base + entry("signal-stuck", "signal = \"s.b\"\nvalue = 1\n")),
            "bad.toml:25:10: error: [[fault]] 'f': 'signal' is 's.b', a boolean signal; signal faults change real and "
            "integer signals");
}

TEST(SignalFaults, TheKindsKeysHaveLocatedErrors) {
  Builder b;
  EXPECT_EQ(b.error(base + entry("signal-stuck", "value = 1\n")),
            "bad.toml:22:1: error: [[fault]] 'f': missing key 'signal'");
  EXPECT_EQ(b.error(base + entry("signal-stuck", "signl = \"g.u\"\nvalue = 1\n")),
            "bad.toml:25:1: error: [[fault]] 'f': unknown key 'signl'; did you mean 'signal'?");
  EXPECT_EQ(b.error(base + entry("signal-stuck", "signal = 3\nvalue = 1\n")),
            "bad.toml:25:10: error: [[fault]] 'f': 'signal' must be a string, not an integer");
  EXPECT_EQ(b.error(base + entry("signal-stuck", "signal = \"g.u\"\n")),
            "bad.toml:22:1: error: [[fault]] 'f': missing key 'value'");
  EXPECT_EQ(b.error(base + entry("signal-stuck", "signal = \"g.u\"\nvalue = \"high\"\n")),
            "bad.toml:26:9: error: [[fault]] 'f': 'value' must be a number, not a string");
  EXPECT_EQ(b.error(base + entry("signal-offset", "signal = \"g.u\"\noffest = 1\n")),
            "bad.toml:26:1: error: [[fault]] 'f': unknown key 'offest'; did you mean 'offset'?");
  EXPECT_EQ(b.error(base + entry("signal-offset", "signal = \"g.u\"\noffset = inf\n")),
            "bad.toml:26:10: error: [[fault]] 'f': 'offset' must be a finite number");
  EXPECT_EQ(b.error(base + entry("signal-gain", "signal = \"g.u\"\ngain = nan\n")),
            "bad.toml:26:8: error: [[fault]] 'f': 'gain' must be a finite number");
  EXPECT_EQ(b.error(base + entry("signal-gain", "signal = \"g.u\"\ngain = 2\nvalue = 1\n")),
            "bad.toml:27:1: error: [[fault]] 'f': unknown key 'value'");
  EXPECT_EQ(b.error(base + entry("signal-noise", "signal = \"g.u\"\nstddev = -1\n")),
            "bad.toml:26:10: error: [[fault]] 'f': 'stddev' must not be negative");
  EXPECT_EQ(b.error(base + entry("signal-noise", "signal = \"g.u\"\nstdev = 1\n")),
            "bad.toml:26:1: error: [[fault]] 'f': unknown key 'stdev'; did you mean 'stddev'?");
  EXPECT_EQ(b.error(base + entry("signal-noise", "signal = \"g.u\"\nstddev = 1\nmaen = 1\n")),
            "bad.toml:27:1: error: [[fault]] 'f': unknown key 'maen'; did you mean 'mean'?");
  EXPECT_EQ(b.error(base + entry("signal-dropout", "signal = \"g.u\"\nvalue = true\n")),
            "bad.toml:26:9: error: [[fault]] 'f': 'value' must be a number, not a boolean");
  // A real signal may be stuck at NaN (a sensor that reports garbage); an integer cannot.
  EXPECT_EQ(b.error(base + entry("signal-stuck", "signal = \"g.u\"\nvalue = nan\n")), "no error");
  EXPECT_EQ(b.error("[simulation]\nstop_time = \"1ms\"\n[[plant]]\nname = \"c\"\nmodel = \"counter\"\n[[plant]]\n"
                    "name = \"s\"\nmodel = \"sink\"\n[[connect]]\nfrom = \"c.n\"\nto = \"s.n\"\n" +
                    entry("signal-stuck", "signal = \"s.n\"\nvalue = nan\n")),
            "bad.toml:16:9: error: [[fault]] 'f': 'value' must be a finite number for the integer signal 's.n'");
}

TEST(SignalFaults, EverySignalErrorIsReported) {
  Builder b;
  EXPECT_EQ(b.error(base + entry("signal-stuck", "signal = \"g.uu\"\nvalue = 1\n") +
                    "[[fault]]\nname = \"e\"\nkind = \"signal-gain\"\nsignal = \"s.u\"\ngain = 2\n"),
            "bad.toml:25:10: error: [[fault]] 'f': 'signal' cannot be faulted: no signal 'g.uu'; did you mean 'g.u'?\n"
            "bad.toml:30:10: error: [[fault]] 'e': 'signal' is 's.u', an input that nothing is connected to: there "
            "is no value to change");
}

}  // namespace
}  // namespace vecusim
