// The [[fault]] section: its common keys, their located errors (lines and columns counted by
// hand, 1-based, as editors show them; the faults start at line 13, after `base`), what a
// kind's builder gets, and the fault report in summary.json and the console summary.
#include <nlohmann/json.hpp>

#include "fault_test_support.hpp"

namespace vecusim {
namespace {

using fault_test::Builder;

// Lines 1-12: a constant 2.0 into a gain of 1.
const std::string base = R"([simulation]
stop_time = "10ms"
[[plant]]
name = "src"
model = "source"
params = { value = 2.0 }
[[plant]]
name = "g"
model = "gain"
[[connect]]
from = "src.y"
to = "g.u"
)";

// What a kind's builder was given.
struct Seen {
  std::string name, kind, stream;
  FaultWindow window;
  FaultRecord* record;
};

// A builder with a kind "probe" (key `level`, optional) that notes what it gets.
struct ProbeBuilder : Builder {
  std::vector<Seen> seen;
  ProbeBuilder() {
    section().add_kind("probe", "notes what it gets", [this](const FaultEntry& e, BuildContext&) {
      e.table.get_or<double>("level", 0.0);
      e.record.set_target("probe target");
      seen.push_back({e.name, e.kind, e.stream, e.window, &e.record});
    });
  }
};

TEST(FaultSection, TheBuilderGetsTheCommonKeysRead) {
  ProbeBuilder b;
  auto system = b.build(base + R"([[fault]]
name = "early"
kind = "probe"
[[fault]]
name = "windowed"
kind = "probe"
from = "2ms"
until = "5ms"
level = 3
)");
  ASSERT_EQ(b.seen.size(), 2u);
  EXPECT_EQ(b.seen[0].name, "early");
  EXPECT_EQ(b.seen[0].kind, "probe");
  EXPECT_EQ(b.seen[0].stream, "fault/early");
  EXPECT_EQ(b.seen[0].window.from, time_zero);  // the defaults: the whole run
  EXPECT_EQ(b.seen[0].window.until, TimePoint::max());
  EXPECT_EQ(b.seen[1].stream, "fault/windowed");
  EXPECT_EQ(b.seen[1].window.from, time_zero + 2ms);
  EXPECT_EQ(b.seen[1].window.until, time_zero + 5ms);
  EXPECT_FALSE(b.seen[1].window.contains(time_zero + 1ms));
  EXPECT_TRUE(b.seen[1].window.contains(time_zero + 2ms));
  EXPECT_FALSE(b.seen[1].window.contains(time_zero + 5ms));

  // One report component for every fault, holding the records the builders got.
  const auto* report = dynamic_cast<const FaultReport*>(system->find("faults"));
  ASSERT_NE(report, nullptr);
  EXPECT_EQ(report->kind(), "faults");
  ASSERT_EQ(report->records().size(), 2u);
  EXPECT_EQ(&report->records()[0], b.seen[0].record);
  EXPECT_EQ(&report->records()[1], b.seen[1].record);
  EXPECT_EQ(report->records()[1].name(), "windowed");
  EXPECT_EQ(report->records()[1].kind(), "probe");
  EXPECT_EQ(report->records()[1].target(), "probe target");
}

TEST(FaultSection, AScenarioWithoutFaultsHasNoReport) {
  ProbeBuilder b;
  auto system = b.build(base);
  EXPECT_EQ(system->find("faults"), nullptr);
  nlohmann::json summary = nlohmann::json::object();
  system->report(summary);
  EXPECT_FALSE(summary.contains("faults"));
}

TEST(FaultSection, EachBuildStartsAfresh) {
  // A builder builds again (an FMU at each reset): the names and the report of the last
  // build are not this one's.
  ProbeBuilder b;
  const std::string text = base + "[[fault]]\nname = \"f\"\nkind = \"probe\"\n";
  auto first = b.build(text);
  auto second = b.build(text);
  const auto* report = dynamic_cast<const FaultReport*>(second->find("faults"));
  ASSERT_NE(report, nullptr);
  EXPECT_EQ(report->records().size(), 1u);
  EXPECT_NE(first->find("faults"), second->find("faults"));
}

TEST(FaultSection, MissingAndMisspeltCommonKeys) {
  ProbeBuilder b;
  EXPECT_EQ(b.error(base + "[[fault]]\nkind = \"probe\"\n"), "bad.toml:13:1: error: [[fault]] #1: missing key 'name'");
  EXPECT_EQ(b.error(base + "[[fault]]\nnmae = \"f\"\nkind = \"probe\"\n"),
            "bad.toml:14:1: error: [[fault]] #1: unknown key 'nmae'; did you mean 'name'?");
  EXPECT_EQ(b.error(base + "[[fault]]\nname = \"f\"\n"), "bad.toml:13:1: error: [[fault]] 'f': missing key 'kind'");
  EXPECT_EQ(b.error(base + "[[fault]]\nname = \"f\"\nknid = \"probe\"\n"),
            "bad.toml:15:1: error: [[fault]] 'f': unknown key 'knid'; did you mean 'kind'?");
  EXPECT_EQ(b.error(base + "[[fault]]\nname = 3\nkind = \"probe\"\n"),
            "bad.toml:14:8: error: [[fault]] #1: 'name' must be a string, not an integer");
  EXPECT_EQ(b.error(base + "[[fault]]\nname = \"\"\nkind = \"probe\"\n"),
            "bad.toml:14:8: error: [[fault]] '': 'name' must not be empty");
}

TEST(FaultSection, UnknownKeysNameTheClosest) {
  ProbeBuilder b;
  // A common key and the kind's own key, misspelt: both reported, in file order.
  EXPECT_EQ(b.error(base + "[[fault]]\nname = \"f\"\nkind = \"probe\"\nfrm = \"1ms\"\nlevle = 2\n"),
            "bad.toml:16:1: error: [[fault]] 'f': unknown key 'frm'; did you mean 'from'?\n"
            "bad.toml:17:1: error: [[fault]] 'f': unknown key 'levle'; did you mean 'level'?");
  EXPECT_EQ(b.error(base + "[[fault]]\nname = \"f\"\nkind = \"probe\"\nuntill = \"1ms\"\n"),
            "bad.toml:16:1: error: [[fault]] 'f': unknown key 'untill'; did you mean 'until'?");
  EXPECT_EQ(b.error(base + "[[fault]]\nname = \"f\"\nkind = \"probe\"\ncolour = \"red\"\n"),
            "bad.toml:16:1: error: [[fault]] 'f': unknown key 'colour'");
}

TEST(FaultSection, AnUnknownKindSuggestsTheClosestAndListsTheKinds) {
  ProbeBuilder b;
  const std::string kinds =
      " The kinds are:\n"
      "  probe            notes what it gets\n"
      "  signal-dropout   signal reads `value` (default 0), as from a lost line\n"
      "  signal-gain      signal reads its source's value times `gain`\n"
      "  signal-noise     signal reads its source's value plus a normal draw (`stddev`, `mean` = 0)\n"
      "  signal-offset    signal reads its source's value plus `offset`\n"
      "  signal-stuck     signal reads `value`";
  EXPECT_EQ(b.error(base + "[[fault]]\nname = \"f\"\nkind = \"signal-stuk\"\n"),
            "bad.toml:15:8: error: [[fault]] 'f': 'kind' is 'signal-stuk', which is not a fault kind; did you mean "
            "'signal-stuck'?" +
                kinds);
  EXPECT_EQ(b.error(base + "[[fault]]\nname = \"f\"\nkind = \"meteor\"\n"),
            "bad.toml:15:8: error: [[fault]] 'f': 'kind' is 'meteor', which is not a fault kind." + kinds);
}

TEST(FaultSection, ABuildWithoutKinds) {
  ScenarioBuilder builder;
  plants::register_basic_models(builder.models());
  builder.add_section(std::make_unique<FaultSection>());
  try {
    builder.build(Scenario::parse(base + "[[fault]]\nname = \"f\"\nkind = \"probe\"\n", "bad.toml"));
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "bad.toml:15:8: error: [[fault]] 'f': 'kind' is 'probe', but this build has no fault kinds");
  }
}

TEST(FaultSection, ADuplicateNameNamesTheFirst) {
  ProbeBuilder b;
  EXPECT_EQ(b.error(base + "[[fault]]\nname = \"f\"\nkind = \"probe\"\n[[fault]]\nname = \"g\"\nkind = \"probe\"\n"
                           "[[fault]]\nname = \"f\"\nkind = \"probe\"\n"),
            "bad.toml:20:8: error: [[fault]] 'f': 'name' is 'f', which names the fault at bad.toml:14:8 already");
  // A fault may share its name with a component: faults have names of their own.
  EXPECT_EQ(b.error(base + "[[fault]]\nname = \"g\"\nkind = \"probe\"\n"), "no error");
}

TEST(FaultSection, TheWindowIsChecked) {
  ProbeBuilder b;
  const std::string head = base + "[[fault]]\nname = \"f\"\nkind = \"probe\"\n";
  EXPECT_EQ(b.error(head + "from = \"2ms\"\nuntil = \"1ms\"\n"),
            "bad.toml:17:9: error: [[fault]] 'f': 'until' is 1ms, which is not after 'from' (2ms)");
  EXPECT_EQ(b.error(head + "from = \"2ms\"\nuntil = \"2ms\"\n"),
            "bad.toml:17:9: error: [[fault]] 'f': 'until' is 2ms, which is not after 'from' (2ms)");
  EXPECT_EQ(b.error(head + "until = \"0s\"\n"),
            "bad.toml:16:9: error: [[fault]] 'f': 'until' is 0s, which is not after 'from' (0s)");
  EXPECT_EQ(b.error(head + "from = \"-1ms\"\n"), "bad.toml:16:8: error: [[fault]] 'f': 'from' must not be negative");
  EXPECT_EQ(b.error(head + "from = 2\n"),
            "bad.toml:16:8: error: [[fault]] 'f': 'from' must be a duration such as \"10s\", not an integer");
  EXPECT_TRUE(b.error(head + "until = \"2 parsecs\"\n")
                  .starts_with("bad.toml:16:9: error: [[fault]] 'f': 'until' is not a valid duration"));
  EXPECT_EQ(b.error(head + "from = \"2ms\"\n"), "no error");
  EXPECT_EQ(b.error(head + "until = \"2ms\"\n"), "no error");
}

TEST(FaultSection, EveryFaultErrorIsReported) {
  ProbeBuilder b;
  EXPECT_EQ(b.error(base + "[[fault]]\nname = \"a\"\nkind = \"prbe\"\n[[fault]]\nname = \"b\"\nkind = \"probe\"\n"
                           "until = \"-1s\"\n"),
            "bad.toml:15:8: error: [[fault]] 'a': 'kind' is 'prbe', which is not a fault kind; did you mean 'probe'? "
            "The kinds are:\n"
            "  probe            notes what it gets\n"
            "  signal-dropout   signal reads `value` (default 0), as from a lost line\n"
            "  signal-gain      signal reads its source's value times `gain`\n"
            "  signal-noise     signal reads its source's value plus a normal draw (`stddev`, `mean` = 0)\n"
            "  signal-offset    signal reads its source's value plus `offset`\n"
            "  signal-stuck     signal reads `value`\n"
            "bad.toml:19:9: error: [[fault]] 'b': 'until' is -1s, which is not after 'from' (0s)");
}

TEST(FaultSection, TheReportNeedsItsName) {
  ProbeBuilder b;
  EXPECT_EQ(b.error("[simulation]\nstop_time = \"1ms\"\n[[plant]]\nname = \"faults\"\nmodel = \"source\"\n"
                    "[[fault]]\nname = \"f\"\nkind = \"probe\"\n"),
            "bad.toml:6:1: error: [[fault]] 'f': a component is named 'faults', which is the name of the run's fault "
            "report");
}

TEST(FaultSection, SummaryJsonAndText) {
  const auto run = fault_test::run(base + R"([[fault]]
name = "gain on u"
kind = "signal-gain"
signal = "g.u"
gain = 1.5
from = "3ms"
until = "6ms"
[[fault]]
name = "never"
kind = "signal-stuck"
signal = "g.u"
value = 7.0
from = "20ms"
)",
                                   {});
  nlohmann::json summary = nlohmann::json::object();
  run.system->report(summary);
  // The commits at 3, 4 and 5 ms deliver 3.0 instead of 2.0.
  nlohmann::json expected;
  expected["gain on u"] = {
      {"kind", "signal-gain"}, {"target", "g.u (from src.y)"}, {"fired", 3}, {"first_s", 0.003}, {"last_s", 0.005}};
  expected["never"] = {{"kind", "signal-stuck"},
                       {"target", "g.u (from src.y)"},
                       {"fired", 0},
                       {"first_s", nullptr},
                       {"last_s", nullptr}};
  EXPECT_EQ(summary["faults"], expected) << summary["faults"].dump(2);
  EXPECT_EQ(run.system->summary_text(),
            "faults: 2\n"
            "  name                 kind                 fired        first         last  target\n"
            "  gain on u            signal-gain              3          3ms          5ms  g.u (from src.y)\n"
            "  never                signal-stuck             0            -            -  g.u (from src.y)\n");
}

}  // namespace
}  // namespace vecusim
