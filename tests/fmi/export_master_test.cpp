// Exported FMUs under a master: the signals of an FMU are bit for bit those of `vecusim run`
// of the same scenario; the state machine refuses misuse with fmi2Error and a reason; two
// instances run side by side; steps that masters send are understood.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>

#include "fmi_test_support.hpp"
#include "test_master.hpp"

namespace vecusim::test {
namespace {

const std::filesystem::path source_dir = VECUSIM_SOURCE_DIR;

std::filesystem::path export_fmu(const std::filesystem::path& scenario, const std::filesystem::path& fmu,
                                 const std::string& extra = "") {
  const auto r = vecusim("fmu export " + scenario.string() + " -o " + fmu.string() + " " + extra);
  if (r.exit_code != 0) throw std::runtime_error("export failed: " + r.out);
  return fmu;
}

// One scenario under the master: the communication step, and each FMI output with the
// signals.csv column it must equal.
struct Case {
  std::string name;
  std::filesystem::path scenario;
  double step_s;
  std::vector<std::pair<std::string, std::string>> outputs;
  std::string run_args = "";  // e.g. a shorter --stop-time
};

std::ostream& operator<<(std::ostream& os, const Case& c) { return os << c.name; }

TestInstance::Options with_uri(std::string uri) {
  TestInstance::Options o;
  o.uri = std::move(uri);
  return o;
}
TestInstance::Options with_guid(std::string guid) {
  TestInstance::Options o;
  o.guid = std::move(guid);
  return o;
}
TestInstance::Options with_type(fmi2Type type) {
  TestInstance::Options o;
  o.type = type;
  return o;
}
TestInstance::Options logging_on() {
  TestInstance::Options o;
  o.logging = true;
  return o;
}

std::int64_t to_ns(double seconds) { return std::llround(seconds * 1e9); }

class BitIdenticalToRun : public testing::TestWithParam<Case> {};

TEST_P(BitIdenticalToRun, AtEveryCommunicationPoint) {
  const Case& c = GetParam();
  const auto dir = fresh_dir("bit_identical_" + c.name);
  const auto run = vecusim("run " + c.scenario.string() + " --out " + (dir / "run").string() + " -q " + c.run_args);
  ASSERT_EQ(run.exit_code, 0) << run.out;
  const auto fmu_file = export_fmu(c.scenario, dir / "model.fmu");
  TestFmu fmu(fmu_file, dir / "unpacked");
  TestInstance a(fmu, "a");
  ASSERT_TRUE(a.ok()) << a.log_text();
  ASSERT_EQ(a.initialize(fmu.stop_time()), fmi2OK) << a.log_text();

  const auto csv = dir / "run" / "signals.csv";
  const auto times = csv_column(csv, "time_s");
  std::vector<std::vector<std::string>> columns;
  for (const auto& output : c.outputs) columns.push_back(csv_column(csv, output.second));
  const std::int64_t stop_ns = to_ns(std::stod(times.back()));
  std::size_t row = 0, compared = 0;
  for (std::int64_t k = 0;; ++k) {
    // The master's time as masters compute it: start + n * step, never by adding steps up.
    const double t = static_cast<double>(k) * c.step_s;
    while (row < times.size() && to_ns(std::stod(times[row])) < to_ns(t)) ++row;
    if (row < times.size() && to_ns(std::stod(times[row])) == to_ns(t)) {
      for (std::size_t i = 0; i < c.outputs.size(); ++i) {
        const std::string& variable = c.outputs[i].first;
        const std::string& expected = columns[i][row];
        const std::string& type = fmu.variable(variable).type;
        if (type == "Real") {
          const double got = a.real(variable);
          EXPECT_EQ(std::bit_cast<std::uint64_t>(got),
                    std::bit_cast<std::uint64_t>(std::strtod(expected.c_str(), nullptr)))
              << variable << " at t=" << times[row] << ": FMU " << got << ", run " << expected;
        } else if (type == "Integer") {
          EXPECT_EQ(a.integer(variable), std::stoll(expected)) << variable << " at t=" << times[row];
        } else {
          EXPECT_EQ(a.boolean(variable), expected == "1") << variable << " at t=" << times[row];
        }
      }
      ++compared;
    }
    if (to_ns(t) >= stop_ns) break;
    const double next = static_cast<double>(k + 1) * c.step_s;
    ASSERT_EQ(a.step(t, next - t), fmi2OK) << a.log_text();
  }
  EXPECT_GE(compared, 5u);
  EXPECT_EQ(a.terminate(), fmi2OK);
}

const std::vector<std::pair<std::string, std::string>> gain_chain_outputs = {
    {"y", "second.y"}, {"second.u", "second.u"}, {"steps.n", "steps.n"}, {"high.above", "high.above"}};
const std::vector<std::pair<std::string, std::string>> chain_step_outputs = {
    {"stimulus.y", "stimulus.y"}, {"first.y", "first.y"}, {"second.y", "second.y"}, {"noise.y", "noise.y"}};
const std::vector<std::pair<std::string, std::string>> case_study_outputs = {
    {"ego.speed_mps", "ego.speed_mps"},
    {"ego.acceleration_mps2", "ego.acceleration_mps2"},
    {"recuperation.regen_torque_request_nm", "recuperation.regen_torque_request_nm"},
    {"brakes.brake_torque_request_fl_nm", "brakes.brake_torque_request_fl_nm"},
    {"ego.recuperated_energy_j", "ego.recuperated_energy_j"},
    {"traffic.ego_lane", "traffic.ego_lane"}};

// A further scenario is one more line here.
INSTANTIATE_TEST_SUITE_P(
    Scenarios, BitIdenticalToRun,
    testing::Values(Case{"gain_chain_1ms", source_dir / "configs/fmi/gain_chain.toml", 0.001, gain_chain_outputs},
                    Case{"gain_chain_5ms", source_dir / "configs/fmi/gain_chain.toml", 0.005, gain_chain_outputs},
                    Case{"chain_step_gauss_seidel", source_dir / "configs/fmi/chain_step.toml", 0.001,
                         chain_step_outputs},
                    Case{"chain_step_4ms", source_dir / "configs/fmi/chain_step.toml", 0.004, chain_step_outputs},
                    Case{"case_study_sil", source_dir / "configs/fmi/case_study_sil.toml", 0.01, case_study_outputs,
                         "--stop-time 3s"}),
    [](const testing::TestParamInfo<Case>& p) { return p.param.name; });

class ExportedFmu : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::filesystem::path(fresh_dir("exported_fmu"));
    export_fmu(source_dir / "configs/fmi/gain_chain.toml", *dir_ / "gain_chain.fmu");
  }
  static void TearDownTestSuite() { delete dir_; }
  static std::filesystem::path fmu_file() { return *dir_ / "gain_chain.fmu"; }
  std::filesystem::path unpack(const std::string& name) { return *dir_ / ("unpacked_" + name); }
  static std::filesystem::path* dir_;
};
std::filesystem::path* ExportedFmu::dir_ = nullptr;

// By the model: first.y(t + 1ms) = k u(t); second.u(t) = first.y(t); y(t + 1ms) = -0.5 second.u(t);
// high.above(t + 1ms) = high.u(t) > level, high.u(t) = first.y(t) (Jacobi: a macro step per hop).
TEST_F(ExportedFmu, InputsAndParametersChangeWhatTheModelSays) {
  TestFmu fmu(fmu_file(), unpack("inputs"));
  TestInstance a(fmu, "a");
  ASSERT_TRUE(a.ok()) << a.log_text();
  ASSERT_EQ(a.setup(), fmi2OK);
  ASSERT_EQ(a.set("k_first", 4.0), fmi2OK) << a.log_text();
  ASSERT_EQ(a.enter(), fmi2OK) << a.log_text();
  ASSERT_EQ(a.set("level", 10.0), fmi2OK) << a.log_text();  // parameters may still change in initialization mode
  ASSERT_EQ(a.exit(), fmi2OK) << a.log_text();
  EXPECT_EQ(a.real("k_first"), 4.0);
  const double h = 0.001;
  const double u[] = {1.0, 2.0, 3.0, -1.0, 0.5, 0.0};
  double f = 0, y = 0;  // first.y and second.y at t
  bool above = false;   // high.above at t
  int above_seen = 0;
  for (int k = 0; k < 6; ++k) {
    const double t = k * h;
    EXPECT_EQ(a.real("y"), y) << "t=" << t;
    EXPECT_EQ(a.real("second.u"), f) << "t=" << t;
    EXPECT_EQ(a.boolean("high.above"), above) << "t=" << t;
    above_seen += above ? 1 : 0;
    EXPECT_EQ(a.integer("steps.n"), k);
    ASSERT_EQ(a.set("u", u[k]), fmi2OK);
    ASSERT_EQ(a.step(t, h), fmi2OK) << a.log_text();
    y = -0.5 * f;
    above = f > 10.0;
    f = 4.0 * u[k];
  }
  EXPECT_EQ(above_seen, 1);  // at 4 ms only: 4 * 3 > 10 one macro step after u = 3 went in
}

TEST_F(ExportedFmu, StateMachineRefusesMisuseWithAReason) {
  TestFmu fmu(fmu_file(), unpack("misuse"));
  TestInstance a(fmu, "a");
  ASSERT_TRUE(a.ok());
  // A step before initialization: refused, and the instance is in the error state.
  EXPECT_EQ(a.step(0.0, 0.001), fmi2Error);
  EXPECT_NE(a.log_text().find("fmi2DoStep is not allowed in state instantiated (allowed in: stepComplete)"),
            std::string::npos)
      << a.log_text();
  EXPECT_EQ(a.setup(), fmi2Error);  // in the error state only Get, Reset and FreeInstance remain
  EXPECT_NE(a.log_text().find("fmi2SetupExperiment is not allowed in state error"), std::string::npos);
  EXPECT_EQ(a.reset(), fmi2OK);

  EXPECT_EQ(a.enter(), fmi2Error);  // fmi2SetupExperiment first
  EXPECT_NE(a.log_text().find("fmi2SetupExperiment must be called before"), std::string::npos) << a.log_text();
  ASSERT_EQ(a.reset(), fmi2OK);
  ASSERT_EQ(a.initialize(0.01), fmi2OK) << a.log_text();
  EXPECT_EQ(a.exit(), fmi2Error);  // not in initialization mode any more
  ASSERT_EQ(a.reset(), fmi2OK);
  ASSERT_EQ(a.initialize(0.01), fmi2OK);

  EXPECT_EQ(a.set("k_first", 3.0), fmi2Error);  // a fixed parameter after initialization
  EXPECT_NE(a.log_text().find("'k_first' is a fixed parameter"), std::string::npos) << a.log_text();
  ASSERT_EQ(a.reset(), fmi2OK);
  ASSERT_EQ(a.initialize(0.01), fmi2OK);
  EXPECT_EQ(a.set("y", 1.0), fmi2Error);  // outputs are computed
  ASSERT_EQ(a.reset(), fmi2OK);
  ASSERT_EQ(a.initialize(0.01), fmi2OK);

  double x = 0;
  const fmi2ValueReference bad = 999;
  EXPECT_EQ(fmu.fn<decltype(fmi2GetReal)>("fmi2GetReal")(a.component(), &bad, 1, &x), fmi2Error);
  EXPECT_NE(a.log_text().find("value reference 999 is not a variable of this FMU"), std::string::npos);
  ASSERT_EQ(a.reset(), fmi2OK);
  ASSERT_EQ(a.initialize(0.01), fmi2OK);
  int n = 0;
  const fmi2ValueReference real_vr = fmu.variable("y").vr;
  EXPECT_EQ(fmu.fn<decltype(fmi2GetInteger)>("fmi2GetInteger")(a.component(), &real_vr, 1, &n), fmi2Error);
  EXPECT_NE(a.log_text().find("is 'y', a Real variable, not Integer"), std::string::npos) << a.log_text();
  EXPECT_EQ(a.real("y"), 0.0);  // Get stays allowed in the error state, for debugging
  ASSERT_EQ(a.reset(), fmi2OK);
  ASSERT_EQ(a.initialize(0.01), fmi2OK);

  // Steps: from the current point only, multiples of the macro step only, not past the stop time.
  EXPECT_EQ(a.step(0.002, 0.001), fmi2Error);
  EXPECT_NE(a.log_text().find("currentCommunicationPoint is 0.002s, but the FMU is at 0s"), std::string::npos)
      << a.log_text();
  ASSERT_EQ(a.reset(), fmi2OK);
  ASSERT_EQ(a.initialize(0.01), fmi2OK);
  EXPECT_EQ(a.step(0.0, 0.0015), fmi2Error);
  EXPECT_NE(a.log_text().find("communicationStepSize 0.0015s is not a multiple of the macro step 1ms"),
            std::string::npos)
      << a.log_text();
  ASSERT_EQ(a.reset(), fmi2OK);
  ASSERT_EQ(a.initialize(0.01), fmi2OK);
  EXPECT_EQ(a.step(0.0, 0.0), fmi2Error);
  ASSERT_EQ(a.reset(), fmi2OK);
  ASSERT_EQ(a.initialize(0.01), fmi2OK);
  EXPECT_EQ(a.step(0.0, 0.011), fmi2Error);
  EXPECT_NE(a.log_text().find("goes past the stop time 0.01s"), std::string::npos) << a.log_text();
  ASSERT_EQ(a.reset(), fmi2OK);

  // Terminated: no more steps.
  ASSERT_EQ(a.initialize(), fmi2OK);
  ASSERT_EQ(a.step(0.0, 0.001), fmi2OK);
  ASSERT_EQ(a.terminate(), fmi2OK);
  EXPECT_EQ(a.step(0.001, 0.001), fmi2Error);
  EXPECT_EQ(a.terminate(), fmi2Error);

  // What is not supported says so.
  ASSERT_EQ(a.reset(), fmi2OK);
  fmi2FMUstate state = nullptr;
  EXPECT_EQ(fmu.fn<decltype(fmi2GetFMUstate)>("fmi2GetFMUstate")(a.component(), &state), fmi2Error);
  EXPECT_NE(a.log_text().find("fmi2GetFMUstate is not supported: canGetAndSetFMUstate is false"), std::string::npos);
  ASSERT_EQ(a.reset(), fmi2OK);
  EXPECT_EQ(fmu.fn<decltype(fmi2CancelStep)>("fmi2CancelStep")(a.component()), fmi2Error);
  for (const LogRecord& r : a.log()) EXPECT_EQ(r.status, fmi2Error) << r.message;  // loggingOn = false: errors only

  // Platform and version, with or without an instance; freeing nothing is fine.
  EXPECT_STREQ(fmu.fn<decltype(fmi2GetTypesPlatform)>("fmi2GetTypesPlatform")(), "default");
  EXPECT_STREQ(fmu.fn<decltype(fmi2GetVersion)>("fmi2GetVersion")(), "2.0");
  fmu.fn<decltype(fmi2FreeInstance)>("fmi2FreeInstance")(nullptr);
  EXPECT_EQ(fmu.fn<decltype(fmi2DoStep)>("fmi2DoStep")(nullptr, 0.0, 0.001, fmi2True), fmi2Error);
}

TEST_F(ExportedFmu, DebugLoggingFollowsLoggingOnAndSetDebugLogging) {
  TestFmu fmu(fmu_file(), unpack("logging"));
  TestInstance a(fmu, "a", logging_on());
  ASSERT_TRUE(a.ok());
  ASSERT_EQ(a.initialize(), fmi2OK);
  ASSERT_FALSE(a.log().empty());
  EXPECT_EQ(a.log().front().category, "logEvents");
  EXPECT_EQ(a.log().front().message.rfind("instantiated: scenario 'gain_chain'", 0), 0u) << a.log_text();
  const auto set_logging = fmu.fn<decltype(fmi2SetDebugLogging)>("fmi2SetDebugLogging");
  const fmi2String unknown[] = {"logNothing"};
  EXPECT_EQ(set_logging(a.component(), fmi2True, 1, unknown), fmi2Error);
  EXPECT_NE(a.log_text().find("'logNothing' is not a log category of this FMU"), std::string::npos);
  ASSERT_EQ(a.reset(), fmi2OK);
  const fmi2String events[] = {"logEvents"};
  ASSERT_EQ(set_logging(a.component(), fmi2False, 1, events), fmi2OK);
  const std::size_t before = a.log().size();
  ASSERT_EQ(a.initialize(), fmi2OK);
  EXPECT_EQ(a.log().size(), before);  // events off now
}

TEST_F(ExportedFmu, InstantiationChecksGuidTypeAndResourceLocation) {
  TestFmu fmu(fmu_file(), unpack("instantiate"));
  const std::filesystem::path resources = fmu.dir() / "resources";
  for (const std::string& uri :
       {"file://" + resources.string(), "file://" + resources.string() + "/", "file:" + resources.string(),
        "file:" + resources.string() + "/", "file://localhost" + resources.string()}) {
    TestInstance a(fmu, "a", with_uri(uri));
    EXPECT_TRUE(a.ok()) << uri << ": " << a.log_text();
  }
  TestInstance wrong(fmu, "a", with_guid("{00000000-0000-0000-0000-000000000000}"));
  EXPECT_FALSE(wrong.ok());
  EXPECT_NE(wrong.log_text().find("fmuGUID '{00000000-0000-0000-0000-000000000000}' is not the GUID of this FMU, '" +
                                  fmu.guid() + "'"),
            std::string::npos)
      << wrong.log_text();
  TestInstance model_exchange(fmu, "a", with_type(fmi2ModelExchange));
  EXPECT_FALSE(model_exchange.ok());
  EXPECT_NE(model_exchange.log_text().find("supports Co-Simulation only"), std::string::npos);
  TestInstance elsewhere(fmu, "a", with_uri("file:///nonexistent/resources"));
  EXPECT_FALSE(elsewhere.ok());
  EXPECT_NE(
      elsewhere.log_text().find(
          "vecusim-fmu.toml' does not exist; the resource location does not point at the resources of a vecusim FMU"),
      std::string::npos)
      << elsewhere.log_text();
  TestInstance unnamed(fmu, "");
  EXPECT_FALSE(unnamed.ok());
}

TEST_F(ExportedFmu, TwoInstancesAreIndependent) {
  TestFmu fmu(fmu_file(), unpack("two"));
  TestInstance a(fmu, "a");
  TestInstance b(fmu, "b");
  ASSERT_TRUE(a.ok() && b.ok());
  ASSERT_EQ(a.setup(), fmi2OK);
  ASSERT_EQ(b.setup(), fmi2OK);
  ASSERT_EQ(b.set("k_first", -1.0), fmi2OK);
  ASSERT_EQ(a.enter(), fmi2OK);
  ASSERT_EQ(b.enter(), fmi2OK);
  ASSERT_EQ(a.exit(), fmi2OK);
  ASSERT_EQ(b.exit(), fmi2OK);
  ASSERT_EQ(a.set("u", 1.0), fmi2OK);
  ASSERT_EQ(b.set("u", 3.0), fmi2OK);
  // Interleaved, and b takes steps of two macro steps.
  for (int k = 0; k < 10; ++k) {
    ASSERT_EQ(a.step(k * 0.001, 0.001), fmi2OK);
    if (k % 2 == 1) {
      ASSERT_EQ(b.step((k - 1) * 0.001, 0.002), fmi2OK) << b.log_text();
    }
  }
  // After three macro steps the chain is full: y = -0.5 * k * u.
  EXPECT_EQ(a.real("y"), -0.5 * 2.0 * 1.0);
  EXPECT_EQ(b.real("y"), -0.5 * -1.0 * 3.0);
  EXPECT_EQ(a.integer("steps.n"), 10);
  EXPECT_EQ(b.integer("steps.n"), 10);
  EXPECT_EQ(a.real("k_first"), 2.0);
}

TEST_F(ExportedFmu, ResetStartsOverWithTheStartValues) {
  TestFmu fmu(fmu_file(), unpack("reset"));
  TestInstance a(fmu, "a");
  ASSERT_EQ(a.setup(), fmi2OK);
  ASSERT_EQ(a.set("k_first", 5.0), fmi2OK);
  ASSERT_EQ(a.enter(), fmi2OK);
  ASSERT_EQ(a.exit(), fmi2OK);
  for (int k = 0; k < 3; ++k) ASSERT_EQ(a.step(k * 0.001, 0.001), fmi2OK);
  EXPECT_EQ(a.real("second.u"), 5.0 * 0.75);
  ASSERT_EQ(a.reset(), fmi2OK);
  ASSERT_EQ(a.initialize(), fmi2OK);
  EXPECT_EQ(a.real("k_first"), 2.0);
  EXPECT_EQ(a.real("second.u"), 0.0);
  EXPECT_EQ(a.integer("steps.n"), 0);
  for (int k = 0; k < 3; ++k) ASSERT_EQ(a.step(k * 0.001, 0.001), fmi2OK);
  EXPECT_EQ(a.real("second.u"), 2.0 * 0.75);
}

TEST_F(ExportedFmu, StepSizesOfRealMastersAreUnderstood) {
  TestFmu fmu(fmu_file(), unpack("jitter"));
  // A master that adds its step up in doubles drifts from the grid in the last bits.
  TestInstance adding(fmu, "adding");
  ASSERT_EQ(adding.initialize(), fmi2OK);
  double t = 0.0;
  for (int k = 0; k < 50; ++k) {
    ASSERT_EQ(adding.step(t, 0.001), fmi2OK) << "k=" << k << adding.log_text();
    t += 0.001;
  }
  EXPECT_NE(t, 0.05);  // it did drift
  EXPECT_EQ(adding.integer("steps.n"), 50);
  // One that computes start + n * step sends steps that differ in the last bits.
  TestInstance grid(fmu, "grid");
  ASSERT_EQ(grid.initialize(), fmi2OK);
  const double interval = 0.1 / 30.0 * 3.0 / 10.0;  // 0.001 with rounding error
  for (int k = 0; k < 50; ++k) {
    const double t0 = k * interval, t1 = (k + 1) * interval;
    ASSERT_EQ(grid.step(t0, t1 - t0), fmi2OK) << "k=" << k << grid.log_text();
  }
  EXPECT_EQ(grid.integer("steps.n"), 50);
  double last = 0;
  ASSERT_EQ(fmu.fn<decltype(fmi2GetRealStatus)>("fmi2GetRealStatus")(grid.component(), fmi2LastSuccessfulTime, &last),
            fmi2OK);
  EXPECT_DOUBLE_EQ(last, 0.05);
}

TEST_F(ExportedFmu, StartTimeShiftsTheScenario) {
  TestFmu fmu(fmu_file(), unpack("start"));
  TestInstance a(fmu, "a");
  ASSERT_EQ(a.setup(100.0), fmi2OK);
  ASSERT_EQ(a.enter(), fmi2OK);
  ASSERT_EQ(a.exit(), fmi2OK);
  EXPECT_EQ(a.step(0.0, 0.001), fmi2Error);  // the first point is the start time
  ASSERT_EQ(a.reset(), fmi2OK);
  ASSERT_EQ(a.setup(100.0), fmi2OK);
  ASSERT_EQ(a.enter(), fmi2OK);
  ASSERT_EQ(a.exit(), fmi2OK);
  ASSERT_EQ(a.step(100.0, 0.002), fmi2OK) << a.log_text();
  EXPECT_EQ(a.integer("steps.n"), 2);
}

}  // namespace
}  // namespace vecusim::test

namespace vecusim::test {
namespace {

// A scenario that ends its own run (a bus that stops after three frames): the step in which
// that happens returns fmi2Discard, and the status functions say where and why.
TEST(ExportedFmuDiscard, AComponentEndingTheRunIsADiscardedStep) {
  const auto dir = fresh_dir("discard");
  write_file(dir / "stops.toml", R"([simulation]
stop_time = "1s"
macro_step = "1ms"

[[bus]]
name = "body"
kind = "can"
bitrate = 500_000
ideal_ack = true
stop_after_frames = 3

  [[bus.node]]
  name = "door"
    [[bus.node.message]]
    name = "status"
    id = 0x120
    period = "10ms"

[[plant]]
name = "c"
model = "counter"

[fmi]
[[fmi.output]]
port = "c.n"
)");
  const auto fmu_file = export_fmu(dir / "stops.toml", dir / "stops.fmu");
  TestFmu fmu(fmu_file, dir / "unpacked");
  TestInstance a(fmu, "a");
  ASSERT_EQ(a.initialize(), fmi2OK) << a.log_text();
  int k = 0;
  fmi2Status status = fmi2OK;
  for (; k < 100 && status == fmi2OK; ++k) status = a.step(k * 0.001, 0.001);
  ASSERT_EQ(status, fmi2Discard) << a.log_text();
  // Frames are released at 0, 10 and 20 ms; the third ends within the step from 20 ms.
  EXPECT_EQ(k - 1, 20);
  fmi2Boolean terminated = fmi2False;
  EXPECT_EQ(fmu.fn<decltype(fmi2GetBooleanStatus)>("fmi2GetBooleanStatus")(a.component(), fmi2Terminated, &terminated),
            fmi2OK);
  EXPECT_EQ(terminated, fmi2True);
  double last = 0;
  EXPECT_EQ(fmu.fn<decltype(fmi2GetRealStatus)>("fmi2GetRealStatus")(a.component(), fmi2LastSuccessfulTime, &last),
            fmi2OK);
  EXPECT_GT(last, 0.020);
  EXPECT_LT(last, 0.021);
  EXPECT_NE(a.log_text().find("the scenario ended its run"), std::string::npos) << a.log_text();
  EXPECT_EQ(a.step(0.021, 0.001), fmi2Error);  // a failed step is not continued
  EXPECT_NE(a.log_text().find("fmi2DoStep is not allowed in state stepFailed"), std::string::npos);
  ASSERT_EQ(a.reset(), fmi2OK);
  ASSERT_EQ(a.initialize(), fmi2OK);
  ASSERT_EQ(a.step(0.0, 0.005), fmi2OK);
  ASSERT_EQ(a.terminate(), fmi2OK);
}

// An exported FMU that itself imports an FMU: the inner one travels in resources/files.
TEST(ExportedFmuNesting, AnFmuInsideAnExportedFmu) {
  const auto dir = fresh_dir("nesting");
  write_file(dir / "inner.toml", R"([simulation]
stop_time = "10ms"
[[plant]]
name = "g"
model = "gain"
params = { k = 5.0 }
[fmi]
[[fmi.input]]
port = "g.u"
name = "u"
[[fmi.output]]
port = "g.y"
name = "y"
)");
  write_file(dir / "outer.toml", R"([simulation]
stop_time = "10ms"
[[plant]]
name = "inner"
fmu = "inner.fmu"
[fmi]
[[fmi.input]]
port = "inner.u"
name = "u"
[[fmi.output]]
port = "inner.y"
name = "y"
)");
  export_fmu(dir / "inner.toml", dir / "inner.fmu");
  std::filesystem::create_directories(dir / "out");
  export_fmu(dir / "outer.toml", dir / "out" / "outer.fmu");
  std::filesystem::remove(dir / "inner.fmu");
  TestFmu fmu(dir / "out" / "outer.fmu", dir / "unpacked");
  TestInstance a(fmu, "a");
  ASSERT_TRUE(a.ok()) << a.log_text();
  ASSERT_EQ(a.initialize(), fmi2OK) << a.log_text();
  ASSERT_EQ(a.set("u", 2.0), fmi2OK);
  // u reaches the inner FMU's input at the outer step from t, its gain output at t + h.
  ASSERT_EQ(a.step(0.0, 0.001), fmi2OK) << a.log_text();
  EXPECT_EQ(a.real("y"), 10.0);
}

}  // namespace
}  // namespace vecusim::test
