// The [[check]] kind `within`: a signal against a reference expression of the same run, or
// against a column of a recorded run folder (a signals.csv written here by hand on a 5 ms
// grid, so that most steps fall between its rows and are interpolated), with the located
// errors of its keys. Built with every module registered (app::register_modules, as
// `vecusim run` does), so the kinds of the other modules are there too.
//
// The plant: src is a ramp of slope 1000 per second (src.y = k at the commit at k ms), g a
// gain of 2 fed by it. With Gauss-Seidel coupling and src stepping first, g reads the value
// src wrote in the same step: g.y = 2 k at the commit at k ms. With Jacobi coupling g reads
// the value of the step before: g.y = 2 (k - 1) from 1 ms on (0 at 0 ms).
#include <gtest/gtest.h>

#include <filesystem>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "test_dirs.hpp"
#include "vecusim/app/modules.hpp"
#include "check_run.hpp"
#include "vecusim/check_section.hpp"
#include "vecusim/error.hpp"
#include "vecusim/scenario.hpp"
#include "vecusim/system.hpp"

namespace vecusim::report {
namespace {

using namespace std::chrono_literals;

TimePoint at(Duration d) { return time_zero + d; }

std::string plant(const std::string& coupling, const std::string& stop) {
  const std::string order = coupling == "gauss-seidel" ? "order = [\"src\", \"g\"]\n" : "";
  return fmt::format(R"([simulation]
stop_time = "{}"
coupling = "{}"
{}
[[plant]]
name = "src"
model = "source"
params = {{ shape = "ramp", initial = 0.0, slope = 1000.0 }}

[[plant]]
name = "g"
model = "gain"
params = {{ k = 2.0 }}

[[connect]]
from = "src.y"
to = "g.u"

)",
                     stop, coupling, order);
}

std::string check(const std::string& name, const std::string& keys) {
  return fmt::format("[[check]]\nname = \"{}\"\nkind = \"within\"\n{}\n", name, keys);
}

// A folder with the scenario (s.toml) and a recorded run (ref/signals.csv) beside it:
//   time_s  g.y  ref.y
//   0        0    0
//   0.005   10    5
//   0.01    30   10
//   0.015   30   15
//   0.02    40   20
// Against g.y = 2 k, its g.y interpolated at k ms: 2 k up to 5 ms; 10 + 4 (k - 5) from 5 to
// 10 ms (14, 18, 22, 26, 30 at 6 .. 10 ms: 2, 4, 6, 8, 10 above); 30 from 10 to 15 ms (8, 6, 4,
// 2, 0 above at 11 .. 15 ms); 30 + 2 (k - 15) = 2 k from 15 to 20 ms. Its ref.y is k on every
// step, by interpolation.
class Folder {
 public:
  explicit Folder(const std::string& name) : dir_(test::fresh_dir(name)) {
    std::filesystem::create_directories(dir_ / "ref");
    test::write(dir_ / "ref" / "signals.csv",
                "time_s,g.y,ref.y\n0,0,0\n0.005,10,5\n0.01,30,10\n0.015,30,15\n0.02,40,20\n");
  }
  std::filesystem::path scenario(const std::string& text) const {
    test::write(dir_ / "s.toml", text);
    return dir_ / "s.toml";
  }
  std::string reference_csv() const { return (dir_ / "ref" / "signals.csv").string(); }
  const std::filesystem::path& dir() const { return dir_; }

 private:
  std::filesystem::path dir_;
};

std::unique_ptr<System> build(const std::filesystem::path& file) {
  ScenarioBuilder builder;
  app::register_modules(builder);
  return builder.build(Scenario::load(file));
}

std::string error_of(const std::filesystem::path& file) {
  return check_test::error_of([&] { build(file); });
}

class Checked : public check_test::CheckedRun {
 public:
  explicit Checked(const std::filesystem::path& file)
      : CheckedRun(build(file), ScenarioBuilder::read_simulation(Scenario::load(file)).stop_time) {}
};

// The 1-based line of the first line of `text` that starts with `line`.
int line_of(const std::string& text, const std::string& line) {
  int n = 1;
  for (std::size_t pos = 0; pos < text.size(); ++n) {
    if (text.compare(pos, line.size(), line) == 0) return n;
    const std::size_t next = text.find('\n', pos);
    if (next == std::string::npos) break;
    pos = next + 1;
  }
  return -1;
}

bool starts_with(const std::string& text, const std::string& prefix) { return text.rfind(prefix, 0) == 0; }

// ---- a reference expression -----------------------------------------------------------------

TEST(Within, AGainAgainstItsExpressionPassesWithNoTolerance) {
  const Folder folder("within-expression");
  const Checked run(folder.scenario(
      plant("gauss-seidel", "20ms") + check("exact", "signal = \"g.y\"\nreference = \"2 * src.y\"\ntolerance = 0.0") +
      check("wrong factor", "signal = \"g.y\"\nreference = \"2.5 * src.y\"\ntolerance = 0.0") +
      check("tolerance", "signal = \"g.y\"\nreference = \"2.5 * src.y\"\ntolerance = 2.2") +
      check("relative wide", "signal = \"g.y\"\nreference = \"2.5 * src.y\"\nrelative = 0.21") +
      check("relative narrow", "signal = \"g.y\"\nreference = \"2.5 * src.y\"\nrelative = 0.19")));
  const CheckRecord& exact = run.record("exact");
  EXPECT_EQ(exact.verdict(), Verdict::pass);
  EXPECT_EQ(exact.message(), "max |difference| 0 at 0 s");
  EXPECT_EQ(exact.reads(), (std::vector<std::string>{"g.y", "src.y"}));
  // 2 k against 2.5 k: equal at 0 ms, 0.5 k apart from then on, one run of steps outside.
  const CheckRecord& wrong = run.record("wrong factor");
  EXPECT_EQ(wrong.verdict(), Verdict::fail);
  EXPECT_EQ(wrong.violation_times(), std::vector<TimePoint>{at(1ms)});
  EXPECT_EQ(wrong.message(),
            "at 0.001 s: |g.y - reference| = 0.5 > 0 (reference 2.5; g.y = 2); max |difference| 10 at 0.02 s");
  // 0.5 k > 2.2 from k = 5 on (2.0 at 4 ms).
  EXPECT_EQ(run.record("tolerance").violation_times(), std::vector<TimePoint>{at(5ms)});
  // The band 0.21 x 2.5 k = 0.525 k holds 0.5 k; 0.19 x 2.5 k = 0.475 k does not, from 1 ms.
  EXPECT_EQ(run.record("relative wide").verdict(), Verdict::pass);
  EXPECT_EQ(run.record("relative narrow").violation_times(), std::vector<TimePoint>{at(1ms)});
}

TEST(Within, JacobiCouplingDelaysTheGainByOneStep) {
  // g.y = 2 (k - 1) from 1 ms on: the expression of the same step is 2 apart from 1 ms on.
  const Folder folder("within-jacobi");
  const Checked run(folder.scenario(
      plant("jacobi", "20ms") + check("same step", "signal = \"g.y\"\nreference = \"2 * src.y\"\ntolerance = 1e-9") +
      check("step before", "signal = \"g.y\"\nreference = \"2 * src.y - 2\"\ntolerance = 1e-9\nfrom = \"1ms\"")));
  EXPECT_EQ(run.record("same step").violation_times(), std::vector<TimePoint>{at(1ms)});
  EXPECT_EQ(run.record("step before").verdict(), Verdict::pass);
}

// ---- a recorded run -------------------------------------------------------------------------

TEST(Within, ARecordedRunIsInterpolatedBetweenItsRows) {
  const Folder folder("within-recorded");
  const Checked run(folder.scenario(
      plant("gauss-seidel", "20ms") + check("tight", "signal = \"g.y\"\nreference_run = \"ref\"\ntolerance = 1e-9") +
      check("three", "signal = \"g.y\"\nreference_run = \"ref\"\ntolerance = 3.0") +
      check("five", "signal = \"g.y\"\nreference_run = \"ref\"\ntolerance = 5.0") +
      check("other column",
            "signal = \"src.y\"\nreference_run = \"ref\"\nreference_signal = \"ref.y\"\ntolerance = 1e-9")));
  // Outside from 6 ms (2 above) to 14 ms, back in from 15 ms on: one violation.
  const CheckRecord& tight = run.record("tight");
  EXPECT_EQ(tight.verdict(), Verdict::fail);
  EXPECT_EQ(tight.violation_times(), std::vector<TimePoint>{at(6ms)});
  EXPECT_TRUE(starts_with(tight.message(), "at 0.006 s: |g.y - reference| = ")) << tight.message();
  EXPECT_TRUE(tight.message().ends_with("; max |difference| 10 at 0.01 s")) << tight.message();
  EXPECT_EQ(tight.reads(), (std::vector<std::string>{"g.y", "reference g.y"}));
  // 4 > 3 first at 7 ms, 2 again at 14 ms; 6 > 5 first at 8 ms, 4 again at 13 ms.
  EXPECT_EQ(run.record("three").violation_times(), std::vector<TimePoint>{at(7ms)});
  // At 7 ms, 2/5 of the way from (5 ms, 10) to (10 ms, 30): 18.
  EXPECT_EQ(run.record("three").message(),
            "at 0.007 s: |g.y - reference| = 4 > 3 (reference 18; g.y = 14); max |difference| 10 at 0.01 s");
  EXPECT_EQ(run.record("five").violation_times(), std::vector<TimePoint>{at(8ms)});
  // ref.y is k on every step, between its rows too.
  EXPECT_EQ(run.record("other column").verdict(), Verdict::pass);
  EXPECT_EQ(run.record("other column").reads(), (std::vector<std::string>{"src.y", "reference ref.y"}));
}

TEST(Within, ARunLongerThanItsReferenceIsAnErrorAtTheFirstStepPastIt) {
  // The reference ends at 20 ms; the run goes on to 30 ms. A window that ends by 21 ms sees
  // only the steps up to 20 ms.
  const Folder folder("within-longer");
  const Checked run(folder.scenario(
      plant("gauss-seidel", "30ms") + check("longer", "signal = \"g.y\"\nreference_run = \"ref\"\ntolerance = 20.0") +
      check("bounded", "signal = \"g.y\"\nreference_run = \"ref\"\ntolerance = 20.0\nuntil = \"21ms\"")));
  const CheckRecord& longer = run.record("longer");
  EXPECT_EQ(longer.verdict(), Verdict::error);
  EXPECT_EQ(longer.message(), fmt::format("the reference run {} has no row at 0.021 s (it ends at 0.02 s); max "
                                          "|difference| 10 at 0.01 s",
                                          folder.reference_csv()));
  EXPECT_EQ(run.record("bounded").verdict(), Verdict::pass);
  EXPECT_EQ(run.summary()["verdict"], "error");
  EXPECT_EQ(run.summary()["checks"][0]["verdict"], "error");
}

// ---- with the other modules' kinds ------------------------------------------------------------

TEST(Within, RunsBesideTheKindsOfTheOtherModules) {
  // A bus of its own beside the plant: 0x000 without data (53 bits, 106 us at 500 kbit/s;
  // tests/bus/bus_checks_test.cpp) every 1 ms, acknowledged by ideal_ack: 10.6 % load.
  const Folder folder("within-modules");
  const Checked run(folder.scenario(plant("gauss-seidel", "20ms") + R"([[bus]]
name = "can"
ideal_ack = true
  [[bus.node]]
  name = "n"
    [[bus.node.message]]
    id = 0x000
    period = "1ms"
    dlc = 0

)" + check("within", "signal = \"g.y\"\nreference = \"2 * src.y\"\ntolerance = 0.0") +
                                    "[[check]]\nname = \"always\"\nkind = \"always\"\ncondition = \"g.y >= 0\"\n\n"
                                    "[[check]]\nname = \"load\"\nkind = \"bus-load\"\nbus = \"can\"\nmax = 0.1\n"));
  EXPECT_EQ(run.record("within").verdict(), Verdict::pass);
  EXPECT_EQ(run.record("always").verdict(), Verdict::pass);
  EXPECT_EQ(run.record("load").message(), "at 0 s: load 10.60 % from 0 s for 20ms, above 10.00 %; load 10.60 %");
  const nlohmann::json& s = run.summary();
  EXPECT_EQ(s["verdict"], "fail");
  ASSERT_EQ(s["checks"].size(), 3u);
  EXPECT_EQ(s["checks"][0]["kind"], "within");
  EXPECT_EQ(s["checks"][0]["reads"], nlohmann::json::array({"g.y", "src.y"}));
  EXPECT_EQ(s["checks"][2]["violations"], 1);
  EXPECT_DOUBLE_EQ(s["checks"][2]["first_violation_s"].get<double>(), 0.0);
}

// ---- located errors -------------------------------------------------------------------------

// The error of the scenario with `keys` in a within check 'x', and where it points: the line
// that starts with `line` ("" = the [[check]] header) and `column`.
struct Located {
  std::string message, expected;
};
Located located(const Folder& folder, const std::string& keys, const std::string& line, int column,
                const std::string& message) {
  const std::string text = plant("gauss-seidel", "20ms") + "[[check]]\nname = \"x\"\nkind = \"within\"\n" + keys + "\n";
  const int n = line_of(text, line.empty() ? "[[check]]" : line);
  return {error_of(folder.scenario(text)),
          fmt::format("{}:{}:{}: error: [[check]] 'x': {}", (folder.dir() / "s.toml").string(), n, column, message)};
}

TEST(WithinErrors, AColumnTheReferenceRunLacksIsLocatedWithTheClosestName) {
  const Folder folder("within-errors-column");
  const Located named =
      located(folder, "signal = \"g.y\"\nreference_run = \"ref\"\nreference_signal = \"g.z\"\ntolerance = 1.0",
              "reference_signal = ", 20,
              fmt::format("'reference_signal' 'g.z' is no signal of the reference run {}; did you "
                          "mean 'g.y'?",
                          folder.reference_csv()));
  EXPECT_EQ(named.message, named.expected);
  // Without reference_signal the column is the signal's text.
  const Located by_signal =
      located(folder, "signal = \"src.y\"\nreference_run = \"ref\"\ntolerance = 1.0", "signal = ", 10,
              fmt::format("'signal' 'src.y' is no signal of the reference run {}", folder.reference_csv()));
  EXPECT_TRUE(starts_with(by_signal.message, by_signal.expected)) << by_signal.message;
}

TEST(WithinErrors, KeysAreChecked) {
  const Folder folder("within-errors-keys");
  const std::vector<Located> cases{
      located(folder, "signal = \"g.y\"\nreference_run = \"nothing\"\ntolerance = 1.0", "reference_run = ", 17,
              fmt::format("'reference_run' cannot be read: error: {} holds neither signals.mf4 nor signals.csv",
                          (folder.dir() / "nothing").string())),
      located(folder, "signal = \"g.y\"\nreference = \"src.y\"\nreference_run = \"ref\"\ntolerance = 1.0",
              "reference = ", 13, "'reference' and 'reference_run' exclude each other: name one"),
      located(folder, "signal = \"g.y\"\ntolerance = 1.0", "signal = ", 10,
              "'signal' needs 'reference' (an expression) or 'reference_run' (a run folder) to compare with"),
      located(folder, "signal = \"g.y\"\nreference = \"src.y\"", "", 1,
              "needs 'tolerance', 'relative' or both: the band"),
      located(folder, "signal = \"g.y\"\nreference = \"src.y\"\ntolerance = -1.0", "tolerance = ", 13,
              "'tolerance' must be finite and not negative"),
      located(folder, "signal = \"g.y\"\nreference = \"src.y\"\nrelative = -0.5", "relative = ", 12,
              "'relative' must be finite and not negative"),
      located(folder, "reference = \"src.y\"\ntolerance = 1.0", "", 1, "missing key 'signal'"),
      // Expressions are compiled once the signals are connected, located inside the string.
      located(folder, "signal = \"g.yy\"\nreference = \"src.y\"\ntolerance = 1.0", "signal = ", 11,
              "'signal' no signal 'g.yy'; did you mean 'g.y'?"),
      located(folder, "signal = \"g.y\"\nreference = \"2 * src.z\"\ntolerance = 1.0", "reference = ", 18,
              "'reference' no signal 'src.z'; did you mean 'src.y'?"),
      located(folder, "signal = \"g.y\"\nreference = \"src.y\"\ntolerance = 1.0\ntolerence = 2.0", "tolerence = ", 1,
              "unknown key 'tolerence'; did you mean 'tolerance'?"),
  };
  for (const Located& c : cases) {
    EXPECT_EQ(c.message, c.expected);
  }
}

TEST(WithinErrors, TheKindIsAmongTheRegisteredOnes) {
  const Folder folder("within-errors-kind");
  const std::string message =
      error_of(folder.scenario(plant("gauss-seidel", "20ms") +
                               "[[check]]\nname = \"x\"\nkind = \"withn\"\nsignal = \"g.y\"\nreference = \"src.y\"\n"));
  EXPECT_NE(message.find("'kind' is 'withn', which is not a check kind; did you mean 'within'?"), std::string::npos)
      << message;
  for (const char* kind : {"always", "within", "can-response", "can-deadline", "can-drops", "can-error-state",
                           "bus-load", "vecu-overrun", "vecu-executions"}) {
    EXPECT_NE(message.find(kind), std::string::npos) << kind << " in " << message;
  }
}

}  // namespace
}  // namespace vecusim::report
