// The shipped test cases: configs/tests (the case study's checks, all passing, in MiL and
// SiL) and configs/examples/failing_check.toml (the same SiL with the friction demand frame
// lost from 800 to 850 ms, failing on purpose). Expected from the set-up, not from a run:
// - every check of configs/tests passes (the case study is what its checks describe);
// - the MiL test case equals its golden run exactly: runs are deterministic;
// - with the frame lost, the brake ECU substitutes 0 N m 10 ms after the last frame, sampled
//   10 to 12 ms into the loss (brake_demand_lost_test.cpp derives it), while the driver
//   demands far more than 2000 N m: the "keeps its friction torque" check fails first at
//   0.810 to 0.812 s, for about 40 ms (until the first frame after the loss is sampled); the bus
//   drops nothing, so the drop check passes.
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_process.hpp"

namespace {

using vecusim::test::fresh_dir;
using vecusim::test::read_file;
using vecusim::test::vecusim;

const std::string configs = std::string(VECUSIM_SOURCE_DIR) + "/configs/";

nlohmann::json summary(const std::filesystem::path& dir) {
  return nlohmann::json::parse(read_file(dir / "summary.json"));
}

TEST(TestCases, EveryCheckOfTheShippedTestCasesPasses) {
  const auto out = fresh_dir("test-cases-pass");
  const auto r = vecusim("test " + configs + "tests -j 2 --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  for (const char* name : {"recuperation_mil_test", "recuperation_sil_test"}) {
    const auto s = summary(out / name);
    EXPECT_EQ(s["verdict"], "pass") << name;
    EXPECT_GE(s["checks"].size(), 5u) << name;
  }
  EXPECT_EQ(summary(out / "recuperation_sil_test")["checks"].size(), 13u);
  EXPECT_TRUE(std::filesystem::exists(out / "junit.xml"));
  EXPECT_TRUE(std::filesystem::exists(out / "report.html"));
}

TEST(TestCases, TheMilTestCaseIsItsGoldenRun) {
  const auto out = fresh_dir("test-cases-golden");
  const auto r = vecusim("test " + configs + "tests/recuperation_mil_test.toml --golden " + configs +
                         "tests/golden --out " + out.string());
  EXPECT_EQ(r.exit_code, 0) << r.out;
}

TEST(TestCases, TheFailingExampleFailsWhereTheLostFrameShows) {
  const auto out = fresh_dir("test-cases-fail");
  const auto r = vecusim("test " + configs + "examples/failing_check.toml --out " + out.string());
  ASSERT_EQ(r.exit_code, 1) << r.out;
  const auto s = summary(out / "brake_demand_lost_test");
  EXPECT_EQ(s["verdict"], "fail");
  ASSERT_EQ(s["checks"].size(), 3u);
  const auto& band = s["checks"][0];
  EXPECT_EQ(band["verdict"], "fail");
  EXPECT_GT(band["first_violation_s"].get<double>(), 0.8);  // nothing differs before the loss
  const auto& friction = s["checks"][1];
  EXPECT_EQ(friction["verdict"], "fail");
  EXPECT_EQ(friction["violations"], 1);
  EXPECT_GE(friction["first_violation_s"].get<double>(), 0.810 - 1e-9);
  EXPECT_LE(friction["first_violation_s"].get<double>(), 0.812 + 1e-9);
  // From the first zero (810 to 812 ms) to the first step after the last (851 to 853 ms).
  const std::string message = friction["message"];
  const auto at = message.find("in violation for ");
  ASSERT_NE(at, std::string::npos) << message;
  const double ms = std::stod(message.substr(at + 17));
  EXPECT_GE(ms, 39.0) << message;
  EXPECT_LE(ms, 43.0) << message;
  EXPECT_EQ(s["checks"][2]["verdict"], "pass");
}

}  // namespace
