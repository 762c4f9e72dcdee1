// A vECU hears of its CAN controller's error states as CanIf would, reads the counters and
// asks for bus-off recovery (recovery = "on-request"): test plug-in can_state_vecu, whose
// frame 0x300 is corrupted on every attempt between 5 and 20 ms. The counters in its log lines
// are worked out by hand: 16 errors at TEC + 8 make it error-passive at 128, 16 more make it
// bus-off at 256, and recovery clears both counters.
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

std::filesystem::path scenario(const std::filesystem::path& dir, bool recover) {
  const auto file = dir / "s.toml";
  std::ofstream(file) << R"([simulation]
stop_time = "40ms"

[simulation.outputs]
signals = ["ecu.can_state", "ecu.changes"]
report = false

[[bus]]
name = "can"
bitrate = 500_000
  [[bus.node]]
  name = "peer"
    [[bus.node.message]]
    id = 0x700
    period = "100ms"

[[vecu]]
name = "ecu"
plugin = ")" << test_plugin("can_state_vecu")
                      << R"("
category = 2
params = { recover = )"
                      << (recover ? "true" : "false") << R"( }

[[vecu.can]]
bus = "can"
recovery = "on-request"

[[vecu.pdu]]
name = "Value"
id = 0x300
direction = "tx"
length = 4
tx_mode = "periodic"
period = "1ms"
signals = [{ port = "value", start_bit = 0, length = 32, factor = 1.0 }]

[[fault]]
name = "corrupt"
kind = "can-bit-error"
bus = "can"
id = 0x300
from = "5ms"
until = "20ms"
)";
  return file;
}

nlohmann::json run(const std::filesystem::path& dir, bool recover) {
  const auto r = vecusim("run " + scenario(dir, recover).string() + " --out " + (dir / "out").string() + " --quiet");
  EXPECT_EQ(r.exit_code, 0) << r.out;  // faults are the experiment: the run succeeds
  return nlohmann::json::parse(read_file(dir / "out/summary.json"));
}

TEST(CanState, AVecuThatDoesNotAskStaysBusOff) {
  const auto dir = fresh_dir("can-state-stays");
  const auto summary = run(dir, false);
  const auto& log = summary["vecus"]["ecu"]["log"];
  ASSERT_EQ(log.size(), 2u) << log.dump();
  EXPECT_EQ(log[0]["text"], "controller 0 state 1 tec 128 rec 0");
  EXPECT_EQ(log[1]["text"], "controller 0 state 2 tec 256 rec 0");
  const auto& node = summary["buses"]["can"]["errors"]["nodes"]["ecu"];
  EXPECT_EQ(node["state"], "bus-off");
  EXPECT_EQ(node["bus_off"], 1);
  EXPECT_EQ(node["recovered"], 0);
  EXPECT_EQ(node["max_tec"], 256);
  EXPECT_EQ(summary["buses"]["can"]["errors"]["error_frames"], 32);
  EXPECT_EQ(summary["buses"]["can"]["errors"]["by_kind"]["bit"], 32);
  EXPECT_EQ(summary["faults"]["corrupt"]["fired"], 32);
}

TEST(CanState, AVecuThatAsksRecoversAndSendsAgain) {
  const auto dir = fresh_dir("can-state-recovers");
  const auto summary = run(dir, true);
  const auto& log = summary["vecus"]["ecu"]["log"];
  ASSERT_GE(log.size(), 3u) << log.dump();
  EXPECT_EQ(log[0]["text"], "controller 0 state 1 tec 128 rec 0");
  EXPECT_EQ(log[1]["text"], "controller 0 state 2 tec 256 rec 0");
  EXPECT_EQ(log[2]["text"], "controller 0 state 0 tec 0 rec 0");
  // 128 sequences of 11 recessive bits at 500 kbit/s from the request, on an idle bus.
  EXPECT_NEAR(log[2]["time_s"].get<double>() - log[1]["time_s"].get<double>(), 128 * 11 * 2e-6, 1e-9);
  const auto& node = summary["buses"]["can"]["errors"]["nodes"]["ecu"];
  EXPECT_EQ(node["state"], "error-active");
  EXPECT_GE(node["recovered"].get<int>(), 1);
  // After the window its frames go out again: more than the 5 sent before it.
  EXPECT_GT(summary["vecus"]["ecu"]["can"][0]["frames_sent"].get<int>(), 20);
}

}  // namespace
