// The bus's [[fault]] kinds from a scenario, through `vecusim run` and `vecusim check`: every
// kind fires and shows in the results, the same seed gives the same faults byte for byte and
// another seed other ones, and every bad key is a located error.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_process.hpp"

namespace vecusim::test {
namespace {

// Three traffic nodes on a 500 kbit/s bus: a sends 0x100, b 0x200, c 0x300, every 1 ms
// (b and c 0.2 and 0.4 ms later).
const char* const bus = R"([simulation]
stop_time = "40ms"
seed = {seed}

[[bus]]
name = "can"
bitrate = 500_000
  [[bus.node]]
  name = "a"
    [[bus.node.message]]
    id = 0x100
    period = "1ms"
  [[bus.node]]
  name = "b"
    [[bus.node.message]]
    id = 0x200
    period = "1ms"
    offset = "200us"
  [[bus.node]]
  name = "c"
    [[bus.node.message]]
    id = 0x300
    period = "1ms"
    offset = "400us"
)";

std::filesystem::path write(const std::filesystem::path& dir, const std::string& faults, int seed = 1) {
  const std::string text = fmt::format(fmt::runtime(bus), fmt::arg("seed", seed));
  const auto file = dir / "s.toml";
  std::ofstream(file) << text << "\n" << faults;
  return file;
}

nlohmann::json run(const std::filesystem::path& dir, const std::string& faults, const std::string& out = "out",
                   int seed = 1) {
  const auto r = vecusim("run " + write(dir, faults, seed).string() + " --out " + (dir / out).string() + " --quiet");
  EXPECT_EQ(r.exit_code, 0) << r.out;
  return nlohmann::json::parse(read_file(dir / out / "summary.json"));
}

// can_frames.csv lines whose column `column` is `value`.
int lines_with(const std::filesystem::path& csv, int column, const std::string& value) {
  std::istringstream in(read_file(csv));
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    std::string f;
    for (int i = 0; i <= column && std::getline(fields, f, ','); ++i) {
    }
    n += f == value;
  }
  return n;
}

TEST(BusFaults, EveryKindFiresAndShows) {
  const auto dir = fresh_dir("bus-faults-kinds");
  const auto s = run(dir, R"(
[[fault]]
name = "stuff at b"
kind = "can-stuff-error"
bus = "can"
id = 0x100
receiver = "b"
count = 1
from = "5ms"

[[fault]]
name = "crc at c"
kind = "can-crc-error"
bus = "can"
sender = "b"
receiver = "c"
count = 2
from = "10ms"

[[fault]]
name = "late at a"
kind = "can-delay"
bus = "can"
id = 0x300
receiver = "a"
delay = "300us"
from = "15ms"
until = "18ms"

[[fault]]
name = "b lost"
kind = "can-loss"
bus = "can"
sender = "b"
every = 2
from = "20ms"
until = "30ms"

[[fault]]
name = "c away"
kind = "can-node-off"
bus = "can"
node = "c"
from = "30ms"
until = "35ms"

[[fault]]
name = "babbler"
kind = "can-babbling"
bus = "can"
node = "babbler"
id = 0x050
period = "500us"
from = "35ms"
until = "37ms"
)");
  const auto& faults = s["faults"];
  EXPECT_EQ(faults["stuff at b"]["fired"], 1);
  EXPECT_EQ(faults["crc at c"]["fired"], 2);
  EXPECT_EQ(faults["late at a"]["fired"], 3);  // 0x300 at 15.4, 16.4 and 17.4 ms
  EXPECT_EQ(faults["b lost"]["fired"], 5);     // every second of b's 10 frames in [20, 30) ms
  EXPECT_EQ(faults["c away"]["fired"], 1);
  EXPECT_EQ(faults["babbler"]["fired"], 4);  // 35, 35.5, 36, 36.5 ms
  const auto& errors = s["buses"]["can"]["errors"];
  EXPECT_EQ(errors["by_kind"]["stuff"], 1);
  EXPECT_EQ(errors["by_kind"]["crc"], 2);
  EXPECT_EQ(errors["error_frames"], 3);
  EXPECT_EQ(errors["delayed_deliveries"], 3);
  EXPECT_EQ(errors["lost_deliveries"], 5);
  // c sends nothing while off the bus: 40 frames less the 5 of [30, 35) ms.
  const auto csv = dir / "out" / "can_frames.csv";
  EXPECT_EQ(lines_with(csv, 1, "babbler"), 4);
  // Each error frame has a line for every node: a, b, c and the babbler, on the bus from the start.
  EXPECT_EQ(lines_with(csv, 14, "error"), 3 * 4);
  // c starts no frame while off the bus; what it queued meanwhile waits, and the first frame
  // it sends after coming back is the one queued at 30.4 ms.
  std::istringstream in(read_file(csv));
  bool first_after = true;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("can,c,0x300,", 0) != 0) continue;
    std::istringstream fields(line);
    std::string f[11];
    for (auto& x : f) std::getline(fields, x, ',');
    const double queued = std::stod(f[8]), start = std::stod(f[9]);
    EXPECT_FALSE(start >= 0.030 && start < 0.035) << line;
    if (start >= 0.035 && first_after) {
      EXPECT_DOUBLE_EQ(queued, 0.0304) << line;
      first_after = false;
    }
  }
}

TEST(BusFaults, ACutBusGivesEverySenderAckErrorsAndCarriesNothing) {
  const auto dir = fresh_dir("bus-faults-cut");
  const auto s = run(dir, R"(
[[fault]]
name = "cut"
kind = "can-disconnected"
bus = "can"
from = "10ms"
until = "12ms"
)");
  EXPECT_EQ(s["faults"]["cut"]["fired"], 1);
  const auto& errors = s["buses"]["can"]["errors"];
  EXPECT_GT(errors["error_frames"].get<int>(), 0);
  EXPECT_EQ(errors["by_kind"]["ack"], errors["error_frames"]);
  // No frame starts in the window; every error frame does, and only its sender takes part.
  std::istringstream in(read_file(dir / "out" / "can_frames.csv"));
  std::string line;
  std::getline(in, line);
  int after = 0;
  double error_time = 0;  // each error frame has one line: only its sender took part
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    std::string f[16];
    for (auto& x : f) std::getline(fields, x, ',');
    const double start = std::stod(f[9]);
    if (f[14] == "frame") {
      EXPECT_FALSE(start >= 0.010 && start < 0.012) << line;
      after += start >= 0.012;
    } else {
      EXPECT_TRUE(start >= 0.010 && start < 0.012) << line;
      EXPECT_EQ(f[15], "ack") << line;
      error_time += std::stod(f[10]) - start;
    }
  }
  EXPECT_GT(after, 0);
  EXPECT_NEAR(errors["busy_s"].get<double>(), error_time, 1e-12);
}

TEST(BusFaults, AStuckDominantBusMakesTheNodesErrorPassiveAndCarriesNothing) {
  const auto dir = fresh_dir("bus-faults-stuck");
  const auto s = run(dir, R"(
[[fault]]
name = "stuck"
kind = "can-stuck-dominant"
bus = "can"
from = "10ms"
until = "12ms"
)");
  EXPECT_EQ(s["faults"]["stuck"]["fired"], 1);
  // 2 ms = 1000 bits: far more than the 132 after which every node's REC is above 127.
  for (const char* node : {"a", "b", "c"})
    EXPECT_EQ(s["buses"]["can"]["errors"]["nodes"][node]["error_passive"], 1) << node;
  std::istringstream in(read_file(dir / "out" / "can_frames.csv"));
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    std::string f[11];
    for (auto& x : f) std::getline(fields, x, ',');
    const double start = std::stod(f[9]), end = std::stod(f[10]);
    EXPECT_FALSE(start >= 0.010 && start < 0.012) << line;
    EXPECT_FALSE(end > 0.010 && end < 0.012) << line;
  }
}

TEST(BusFaults, SameSeedSameBytesAnotherSeedOtherFaults) {
  const auto dir = fresh_dir("bus-faults-seed");
  const std::string faults = R"(
[[fault]]
name = "random flips"
kind = "can-bit-error"
bus = "can"
probability = 0.2
)";
  const auto a = run(dir, faults, "a", 1);
  const auto b = run(dir, faults, "b", 1);
  const auto c = run(dir, faults, "c", 2);
  EXPECT_EQ(read_file(dir / "a" / "can_frames.csv"), read_file(dir / "b" / "can_frames.csv"));
  EXPECT_EQ(a["trace_hash"], b["trace_hash"]);
  EXPECT_NE(read_file(dir / "a" / "can_frames.csv"), read_file(dir / "c" / "can_frames.csv"));
  EXPECT_NE(a["trace_hash"], c["trace_hash"]);
  EXPECT_GT(a["faults"]["random flips"]["fired"].get<int>(), 0);
}

std::string check_error(const std::filesystem::path& dir, const std::string& faults) {
  const auto r = vecusim("check " + write(dir, faults).string());
  EXPECT_NE(r.exit_code, 0);
  return r.out;
}

TEST(BusFaults, EveryBadKeyIsALocatedError) {
  const auto dir = fresh_dir("bus-faults-errors");
  const std::string head = "[[fault]]\nname = \"f\"\n";  // lines 26 and 27 of s.toml
  struct Case {
    std::string keys;
    std::string message;
  };
  const Case cases[] = {
      {"kind = \"can-loss\"\nbus = \"cna\"\n",
       "s.toml:29:7: error: [[fault]] 'f': 'bus' 'cna' is not a CAN bus of the scenario; did you mean 'can'?"},
      {"kind = \"can-loss\"\nbus = \"can\"\nsender = \"bb\"\n",
       "s.toml:30:10: error: [[fault]] 'f': 'sender' 'bb' is no node of bus 'can'; did you mean 'b'?"},
      {"kind = \"can-loss\"\nbus = \"can\"\nid = 0x400\n",
       "s.toml:30:6: error: [[fault]] 'f': 'id' 0x400: no node of bus 'can' sends this identifier, the fault could "
       "never fire"},
      {"kind = \"can-loss\"\nbus = \"can\"\nsender = \"a\"\nid = 0x200\n",
       "s.toml:31:6: error: [[fault]] 'f': 'id' 0x200: no node ('a') of bus 'can' sends this identifier"},
      {"kind = \"can-loss\"\nbus = \"can\"\nprobability = 1.5\n",
       "s.toml:30:15: error: [[fault]] 'f': 'probability' must be in (0, 1]"},
      {"kind = \"can-crc-error\"\nbus = \"can\"\n", "s.toml:26:1: error: [[fault]] 'f': missing key 'receiver'"},
      {"kind = \"can-crc-error\"\nbus = \"can\"\nsender = \"a\"\nreceiver = \"a\"\n",
       "s.toml:31:12: error: [[fault]] 'f': 'receiver' is the sender"},
      {"kind = \"can-delay\"\nbus = \"can\"\n", "s.toml:26:1: error: [[fault]] 'f': missing key 'delay'"},
      {"kind = \"can-loss\"\nbus = \"can\"\nevry = 2\n",
       "s.toml:30:1: error: [[fault]] 'f': unknown key 'evry'; did you mean 'every'?"},
      {"kind = \"can-node-off\"\nbus = \"can\"\nnode = \"d\"\n",
       "s.toml:30:8: error: [[fault]] 'f': 'node' 'd' is no node of bus 'can'"},
      {"kind = \"can-babbling\"\nbus = \"can\"\nnode = \"a\"\nid = 1\nperiod = \"1ms\"\n",
       "s.toml:30:8: error: [[fault]] 'f': 'node' 'a' is a node of bus 'can' already"},
      {"kind = \"can-bit-error\"\nbus = \"can\"\nbit = 900\n",
       "s.toml:30:7: error: [[fault]] 'f': 'bit' must be a bit position"},
  };
  for (const Case& c : cases) {
    const std::string out = check_error(dir, head + c.keys);
    EXPECT_NE(out.find(c.message), std::string::npos) << c.keys << "\n" << out;
  }
  // Bit-level errors need an exact bus.
  const auto r = vecusim("check " + write(dir, head + "kind = \"can-bit-error\"\nbus = \"can\"\n").string() +
                         " --set bus.can.timing=ideal");
  EXPECT_NE(r.out.find("'bus' bus 'can' has timing = \"ideal\": bit-level errors need timing = \"exact\""),
            std::string::npos)
      << r.out;
}

}  // namespace
}  // namespace vecusim::test
