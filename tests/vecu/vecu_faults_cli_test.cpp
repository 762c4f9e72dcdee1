// vECU faults through `vecusim run`: a crash is part of the experiment, so the run ends with
// exit code 0, and the summary (table and summary.json) says which vECU crashed and when.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_process.hpp"

namespace {

using vecusim::test::fresh_dir;
using vecusim::test::read_file;
using vecusim::test::vecusim;

std::string test_plugin(const std::string& name) { return std::string(VECU_TEST_PLUGIN_DIR) + "/" + name + ".so"; }

TEST(VecuFaultsCli, ACrashedVecuEndsTheRunWithExitZeroAndIsInTheSummary) {
  const auto dir = fresh_dir("vecu-faults-cli");
  const auto file = dir / "s.toml";
  std::ofstream(file) << "[simulation]\nstop_time = \"20ms\"\n\n"
                         "[simulation.outputs]\nsignals = [\"ecu.count\"]\nreport = false\n\n"
                         "[[vecu]]\nname = \"ecu\"\nplugin = \""
                      << test_plugin("counter_vecu")
                      << "\"\n\n[[fault]]\nname = \"crash\"\nkind = \"vecu-crash\"\nvecu = \"ecu\"\nfrom = \"5ms\"\n";
  const auto r = vecusim("run " + file.string() + " --out " + (dir / "out").string());
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("crashed at"), std::string::npos) << r.out;
  const auto summary = nlohmann::json::parse(read_file(dir / "out/summary.json"));
  EXPECT_EQ(summary["status"], "ok");
  EXPECT_DOUBLE_EQ(summary["vecus"]["ecu"]["crashed_at_s"].get<double>(), 0.005);
  EXPECT_EQ(summary["faults"]["crash"]["fired"], 1);
  EXPECT_EQ(summary["faults"]["crash"]["target"], "vecu ecu");
}

}  // namespace
