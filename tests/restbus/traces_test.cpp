// Trace files written by a run, read back by independent readers: every frame of can.log,
// can.asc and can.blf as python-can 4.1 reads it must be the frame can_frames.csv of the
// same run lists (time, identifier, format flags, DLC, data, channel), and can-utils'
// log2asc / asc2log must convert them into files python-can reads the same way. The
// expected values are can_frames.csv's columns, parsed here from their text. A missing
// python3-can or can-utils makes these tests fail.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "process.hpp"
#include "support.hpp"

namespace vecusim::restbus {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;

const std::string script = std::string(VECUSIM_SOURCE_DIR) + "/tests/restbus/pycan_frames.py";

// 2025-06-30T12:34:56.25Z in seconds since the Unix epoch: 20269 days * 86400 + 45296.25.
constexpr std::int64_t start_whole_s = 1751286896;
constexpr std::int64_t start_us_part = 250'000;
// The documented default, 2026-01-01T00:00:00Z.
constexpr std::int64_t default_start_s = 1767225600;

// A line of can_frames.csv.
struct CsvFrame {
  std::string bus;
  std::uint32_t id = 0;
  bool extended = false, fd = false, brs = false;
  unsigned dlc = 0;
  std::string data;  // lower-case hex digits
  std::int64_t t_end_ns = 0;
  bool error = false;  // an error frame's line (kind = error)
};

std::int64_t seconds_text_to_ns(const std::string& s) {
  const auto dot = s.find('.');
  std::int64_t ns = std::stoll(s.substr(0, dot)) * 1'000'000'000;
  if (dot != std::string::npos) {
    std::string frac = s.substr(dot + 1);
    frac.resize(9, '0');
    ns += std::stoll(frac);
  }
  return ns;
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out(1);
  for (char c : line) {
    if (c == ',')
      out.emplace_back();
    else
      out.back() += c;
  }
  return out;
}

std::vector<CsvFrame> read_csv(const std::filesystem::path& file) {
  std::istringstream in(test::slurp(file));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(
      "bus,sender,id,extended,fd,brs,dlc,data,t_queued,t_arb_start,t_end,bits,stuff_bits,attempts,kind,error,node,bit,"
      "tec,rec",
      line);
  std::vector<CsvFrame> out;
  while (std::getline(in, line)) {
    const auto f = split(line);
    CsvFrame c;
    c.bus = f.at(0);
    c.id = static_cast<std::uint32_t>(std::stoul(f.at(2), nullptr, 16));
    c.extended = f.at(3) == "1";
    c.fd = f.at(4) == "1";
    c.brs = f.at(5) == "1";
    c.dlc = static_cast<unsigned>(std::stoul(f.at(6)));
    for (char ch : f.at(7)) c.data += static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    c.t_end_ns = seconds_text_to_ns(f.at(10));
    c.error = f.at(14) == "error";
    out.push_back(c);
  }
  return out;
}

json python_read(const std::filesystem::path& file, const std::string& mode = "") {
  const auto r = test::run_command(fmt::format("TZ=UTC {} {} '{}' {}", test::python, script, file.string(), mode));
  EXPECT_EQ(0, r.exit_code) << "python-can could not read " << file << " (is python3-can installed?)";
  if (r.exit_code != 0) return json::array();
  return json::parse(r.out);
}

std::int64_t round_us(std::int64_t ns) { return (ns + 500) / 1000; }

enum class ChannelForm { number, candump_name };

// candump and ASC keep microseconds (the writer rounds t_end to the nearest one), BLF keeps
// nanoseconds, which a double of about 1.7e9 s holds to about 0.24 us: BLF times are compared
// to 0.3 us, the others exactly in microseconds.
enum class Resolution { microseconds, nanoseconds };

// Every frame python-can read against the CSV line of the same position. `t0_us` is the time
// python-can should give to t_end = 0, in microseconds after `whole_s` seconds; `channels`
// maps bus names to their channel.
void expect_same(const std::vector<CsvFrame>& csv, const json& py, std::int64_t whole_s, std::int64_t t0_us,
                 ChannelForm form, const std::map<std::string, int>& channels, const std::string& what,
                 Resolution resolution = Resolution::microseconds) {
  ASSERT_EQ(csv.size(), py.size()) << what;
  for (std::size_t i = 0; i < csv.size(); ++i) {
    const CsvFrame& c = csv[i];
    const json& p = py[i];
    const std::string where = fmt::format("{} frame {} (id 0x{:X})", what, i, c.id);
    const double t = p.at("t").get<double>();
    if (resolution == Resolution::microseconds)
      EXPECT_EQ(t0_us + round_us(c.t_end_ns), std::llround((t - static_cast<double>(whole_s)) * 1e6)) << where;
    else
      EXPECT_NEAR(static_cast<double>(t0_us * 1000 + c.t_end_ns), (t - static_cast<double>(whole_s)) * 1e9, 300.0)
          << where;
    EXPECT_EQ(c.id, p.at("id").get<std::uint32_t>()) << where;
    EXPECT_EQ(c.extended, p.at("extended").get<bool>()) << where;
    EXPECT_EQ(c.fd, p.at("fd").get<bool>()) << where;
    EXPECT_EQ(c.brs, p.at("brs").get<bool>()) << where;
    // A classical frame with a DLC and no data is a remote frame (the run's only one has DLC 8).
    EXPECT_EQ(!c.fd && c.dlc > 0 && c.data.empty(), p.at("remote").get<bool>()) << where;
    // python-can's dlc is the data length for CAN FD frames.
    EXPECT_EQ(c.fd ? c.data.size() / 2 : c.dlc, p.at("dlc").get<unsigned>()) << where;
    EXPECT_EQ(c.data, p.at("data").get<std::string>()) << where;
    EXPECT_FALSE(p.at("error").get<bool>()) << where;
    EXPECT_TRUE(p.at("rx").get<bool>()) << where;
    const int channel = channels.at(c.bus);
    if (form == ChannelForm::number)
      EXPECT_EQ(json(channel), p.at("channel")) << where;
    else
      EXPECT_EQ(json(fmt::format("can{}", channel)), p.at("channel")) << where;
  }
}

std::string two_buses(const std::string& start_line) {
  return fmt::format(R"([simulation]
stop_time = "200ms"

[[bus]]
name = "body"
bitrate = 500_000
dbc = "chassis.dbc"
nodes = ["ABS", "EPS"]
traces = ["candump", "asc", "blf"]
{0}
  [[bus.replay]]
  file = "{1}/sample.asc"
  ids = [0x7DF]             # a remote frame with DLC 8, at 20 ms

[[bus]]
name = "powertrain"
kind = "can-fd"
bitrate = 500_000
data_bitrate = 2_000_000
traces = ["blf", "asc", "candump"]
{0}
  [[bus.node]]
  name = "inverter"
    [[bus.node.message]]
    id = 0x0F0
    period = "5ms"
    fd = true
    brs = true
    dlc = 15
    counter = true
    [[bus.node.message]]
    id = 0x1ABCDE
    extended = true
    period = "7ms"
    fd = true
    data = "01 02 03 04 05 06 07 08 09 0A 0B 0C"
  [[bus.replay]]
  file = "{1}/sample.blf"
  ids = [0x456]             # CAN FD with BRS, at 40 ms
)",
                     start_line, test::shared_logs.string());
}

class RunTraces : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::TempDir("traces");
    dir_->copy(test::data_dir / "chassis.dbc");
    dir_->write("s.toml", two_buses("trace_start = 2025-06-30T12:34:56.25Z"));
    for (const char* out : {"a", "b"}) {
      const auto r = test::run_command(fmt::format("{} run '{}' --out '{}' --quiet", test::vecusim_exe(),
                                                   (*dir_ / "s.toml").string(), (*dir_ / out).string()));
      ASSERT_EQ(0, r.exit_code) << r.out;
    }
  }
  static void TearDownTestSuite() { delete dir_; }
  static std::filesystem::path out(const std::string& file) { return *dir_ / "a" / file; }
  static inline test::TempDir* dir_ = nullptr;
  const std::map<std::string, int> channels_{{"body", 0}, {"powertrain", 1}};
};

TEST(Tools, AreInstalled) {
  ASSERT_TRUE(std::filesystem::exists(test::python)) << test::python;
  const auto r = test::run_command(test::python + " -c 'import can; print(can.__version__)'");
  ASSERT_EQ(0, r.exit_code) << "python3-can is missing";
  EXPECT_EQ(0, test::run_command("command -v log2asc >/dev/null").exit_code) << "can-utils (log2asc) is missing";
  EXPECT_EQ(0, test::run_command("command -v asc2log >/dev/null").exit_code) << "can-utils (asc2log) is missing";
}

TEST_F(RunTraces, EveryFormatIsWrittenWithEveryFrameOfBothBuses) {
  const auto csv = read_csv(out("can_frames.csv"));
  // Both buses, every kind of frame: classical standard and extended, remote, CAN FD with and without BRS.
  std::set<std::string> buses;
  bool remote = false, fd_brs = false, fd_plain = false, extended = false;
  for (const CsvFrame& c : csv) {
    buses.insert(c.bus);
    remote |= !c.fd && c.dlc > 0 && c.data.empty();
    fd_brs |= c.fd && c.brs;
    fd_plain |= c.fd && !c.brs;
    extended |= c.extended;
  }
  EXPECT_EQ((std::set<std::string>{"body", "powertrain"}), buses);
  EXPECT_TRUE(remote && fd_brs && fd_plain && extended);
  for (const char* f : {"can.log", "can.asc", "can.blf"}) EXPECT_TRUE(std::filesystem::is_regular_file(out(f))) << f;
  // Nothing is left under a temporary name.
  for (const auto& e : std::filesystem::directory_iterator(*dir_ / "a"))
    EXPECT_FALSE(e.path().filename().string().ends_with(".partial")) << e.path();
}

TEST_F(RunTraces, PythonCanReadsTheCandumpLog) {
  expect_same(read_csv(out("can_frames.csv")), python_read(out("can.log")), start_whole_s, start_us_part,
              ChannelForm::candump_name, channels_, "can.log");
}

TEST_F(RunTraces, PythonCanReadsTheAsc) {
  expect_same(read_csv(out("can_frames.csv")), python_read(out("can.asc")), start_whole_s, start_us_part,
              ChannelForm::number, channels_, "can.asc");
}

TEST_F(RunTraces, PythonCanReadsTheBlf) {
  expect_same(read_csv(out("can_frames.csv")), python_read(out("can.blf")), start_whole_s, start_us_part,
              ChannelForm::number, channels_, "can.blf", Resolution::nanoseconds);
}

// log2asc numbers the interfaces of its command line from 1 and writes times from the first frame.
TEST_F(RunTraces, Log2ascConvertsTheCandumpLog) {
  const auto csv = read_csv(out("can_frames.csv"));
  const auto asc = *dir_ / "from_log.asc";
  const auto r =
      test::run_command(fmt::format("log2asc -I '{}' -O '{}' can0 can1", out("can.log").string(), asc.string()));
  ASSERT_EQ(0, r.exit_code) << "log2asc failed";
  expect_same(csv, python_read(asc, "asc-relative"), 0, -round_us(csv.at(0).t_end_ns), ChannelForm::number, channels_,
              "log2asc");
}

// asc2log may not parse the date line (it needs an English locale) and then counts from the
// current time: times are compared from the first frame.
TEST_F(RunTraces, Asc2logConvertsTheAsc) {
  const auto csv = read_csv(out("can_frames.csv"));
  const auto log = *dir_ / "from_asc.log";
  const auto r =
      test::run_command(fmt::format("asc2log -I '{}' -O '{}' 2>/dev/null", out("can.asc").string(), log.string()));
  ASSERT_EQ(0, r.exit_code) << "asc2log failed";
  const json py = python_read(log);
  ASSERT_FALSE(py.empty());
  const double first = py[0].at("t").get<double>();
  const auto whole = static_cast<std::int64_t>(std::floor(first));
  const std::int64_t first_us = std::llround((first - static_cast<double>(whole)) * 1e6);
  expect_same(csv, py, whole, first_us - round_us(csv.at(0).t_end_ns), ChannelForm::candump_name, channels_, "asc2log");
}

TEST_F(RunTraces, SameScenarioSameBytes) {
  for (const char* f : {"can.log", "can.asc", "can.blf", "can_frames.csv"})
    EXPECT_EQ(test::slurp(*dir_ / "a" / f), test::slurp(*dir_ / "b" / f)) << f;
}

TEST_F(RunTraces, SummaryNamesFilesChannelsAndStart) {
  const json s = json::parse(test::slurp(out("summary.json")));
  EXPECT_EQ("ok", s.at("status"));
  const auto csv = read_csv(out("can_frames.csv"));
  std::size_t body = 0;
  for (const CsvFrame& c : csv) body += c.bus == "body";
  const json& t = s.at("traces");
  EXPECT_EQ(0, t.at("body").at("channel").get<int>());
  EXPECT_EQ(1, t.at("powertrain").at("channel").get<int>());
  EXPECT_EQ("2025-06-30T12:34:56.25Z", t.at("body").at("start"));
  EXPECT_EQ(body, t.at("body").at("records").get<std::size_t>());
  EXPECT_EQ(csv.size() - body, t.at("powertrain").at("records").get<std::size_t>());
  EXPECT_EQ((std::vector<std::string>{"can.blf", "can.asc", "can.log"}),
            t.at("powertrain").at("files").get<std::vector<std::string>>());
}

// Error frames: one line per node that took part in can_frames.csv, one error frame record in
// each trace, which python-can reads back as an error frame at the end of the error frame.
TEST(Traces, ErrorFramesAreWrittenAsEachFormatWritesThemAndPythonCanReadsThem) {
  test::TempDir dir("trace_errors");
  dir.write("s.toml", R"([simulation]
stop_time = "60ms"

[[bus]]
name = "body"
bitrate = 500_000
traces = ["candump", "asc", "blf"]
  [[bus.node]]
  name = "a"
    [[bus.node.message]]
    id = 0x100
    period = "10ms"
  [[bus.node]]
  name = "b"
    [[bus.node.message]]
    id = 0x200
    period = "10ms"
    offset = "1ms"

[[fault]]
name = "flip"
kind = "can-bit-error"
bus = "body"
id = 0x100
count = 3
from = "15ms"
)");
  const auto r = test::run_command(fmt::format("{} run '{}' --out '{}' --quiet", test::vecusim_exe(),
                                               (dir / "s.toml").string(), (dir / "out").string()));
  ASSERT_EQ(0, r.exit_code) << r.out;
  // Each error frame has two lines (a and b took part); the trace has one record for it.
  std::vector<CsvFrame> records;
  int error_lines = 0;
  for (const CsvFrame& c : read_csv(dir / "out" / "can_frames.csv")) {
    if (c.error && ++error_lines % 2 == 0) continue;
    records.push_back(c);
  }
  EXPECT_EQ(error_lines, 6);
  // 0x100 at 20 ms is destroyed three times and then sent: 6 + 6 frames and 3 error frames.
  ASSERT_EQ(records.size(), 15u);
  for (const char* file : {"can.log", "can.asc", "can.blf"}) {
    const json py = python_read(dir / "out" / file, "asc-relative");
    ASSERT_EQ(py.size(), records.size()) << file;
    const double t0 = py[0].at("t").get<double>() - static_cast<double>(records[0].t_end_ns) * 1e-9;
    for (std::size_t i = 0; i < records.size(); ++i) {
      const std::string where = fmt::format("{} record {}", file, i);
      EXPECT_EQ(records[i].error, py[i].at("error").get<bool>()) << where;
      if (!records[i].error) {
        EXPECT_EQ(records[i].id, py[i].at("id").get<std::uint32_t>()) << where;
      }
      EXPECT_NEAR(static_cast<double>(records[i].t_end_ns) * 1e-9, py[i].at("t").get<double>() - t0, 1e-6) << where;
    }
  }
}

TEST(Traces, DefaultStartAndExplicitChannel) {
  test::TempDir dir("traces_default");
  dir.write("s.toml", R"([simulation]
stop_time = "30ms"
[[bus]]
name = "only"
ideal_ack = true
traces = ["candump"]
trace_channel = 7
  [[bus.node]]
  name = "n"
    [[bus.node.message]]
    id = 0x123
    period = "10ms"
    data = "AA BB"
)");
  const auto r = test::run_command(fmt::format("{} run '{}' --out '{}' --quiet", test::vecusim_exe(),
                                               (dir / "s.toml").string(), (dir / "out").string()));
  ASSERT_EQ(0, r.exit_code) << r.out;
  expect_same(read_csv(dir / "out/can_frames.csv"), python_read(dir / "out/can.log"), default_start_s, 0,
              ChannelForm::candump_name, {{"only", 7}}, "default start");
  EXPECT_FALSE(std::filesystem::exists(dir / "out/can.asc"));
  EXPECT_FALSE(std::filesystem::exists(dir / "out/can.blf"));
}

TEST(Traces, ScenarioErrors) {
  test::TempDir dir("traces_errors");
  auto error = [&](const std::string& keys, const std::string& more = "") {
    dir.write("s.toml", "[simulation]\nstop_time = \"1s\"\n[[bus]]\nname = \"a\"\n" + keys + "\n" + more);
    const auto r = test::run_command(fmt::format("{} check '{}' 2>&1", test::vecusim_exe(), (dir / "s.toml").string()));
    EXPECT_EQ(2, r.exit_code) << r.out;
    return r.out;
  };
  EXPECT_THAT(error("traces = [\"asc\", \"blff\"]"),
              HasSubstr("s.toml:5:10: error: [[bus]] 'a': 'traces' names 'blff', which is not a trace format (candump, "
                        "asc, blf); did you mean 'blf'?"));
  EXPECT_THAT(error("traces = [\"asc\", \"asc\"]"), HasSubstr("'traces' names 'asc' twice"));
  EXPECT_THAT(error("trace_channel = 1"), HasSubstr("'trace_channel' needs traces = ... in the same [[bus]]"));
  EXPECT_THAT(
      error("traces = [\"asc\"]\ntrace_start = \"2026-01-01\""),
      HasSubstr("'trace_start' must be a TOML date-time such as 2026-01-01T00:00:00Z (written without quotes)"));
  EXPECT_THAT(error("traces = [\"asc\"]\ntrace_channel = 255"), HasSubstr("'trace_channel' must be between 0 and 254"));
  EXPECT_THAT(
      error("traces = [\"asc\"]", "[[bus]]\nname = \"b\"\ntraces = [\"asc\"]\ntrace_start = 2026-01-02T00:00:00Z"),
      HasSubstr("'trace_start' starts the traces at 2026-01-02T00:00:00Z, but bus 'a' starts them at "
                "2026-01-01T00:00:00Z"));
  EXPECT_THAT(error("traces = [\"asc\"]\ntrace_channel = 1", "[[bus]]\nname = \"b\"\ntraces = [\"blf\", \"asc\"]"),
              HasSubstr("[[bus]] 'b': 'traces' puts bus 'b' on channel 1 of can.asc, which bus 'a' uses"));
  // Different files may use the same channel.
  EXPECT_THAT(error("traces = [\"asc\"]\ntrace_channel = 1", "[[bus]]\nname = \"b\"\ntraces = [\"blf\"]\nfoo = 1"),
              HasSubstr("unknown key 'foo'"));
}

TEST(Traces, OffsetDateTimeIsConvertedToUtc) {
  test::TempDir dir("traces_offset");
  dir.write("s.toml", R"([simulation]
stop_time = "5ms"
[[bus]]
name = "only"
ideal_ack = true
traces = ["candump"]
trace_start = 2026-01-01T01:30:00+01:00
  [[bus.node]]
  name = "n"
    [[bus.node.message]]
    id = 0x1
    period = "10ms"
)");
  const auto r = test::run_command(fmt::format("{} run '{}' --out '{}' --quiet", test::vecusim_exe(),
                                               (dir / "s.toml").string(), (dir / "out").string()));
  ASSERT_EQ(0, r.exit_code) << r.out;
  // 01:30 at +01:00 is 00:30 UTC: 1800 s after the default start.
  expect_same(read_csv(dir / "out/can_frames.csv"), python_read(dir / "out/can.log"), default_start_s + 1800, 0,
              ChannelForm::candump_name, {{"only", 0}}, "offset date-time");
}

}  // namespace
}  // namespace vecusim::restbus

namespace vecusim::restbus {
namespace {

std::filesystem::path example(const std::string& name) {
  return std::filesystem::path(VECUSIM_SOURCE_DIR) / "configs/restbus" / name;
}

json run_example(const std::string& name, const std::filesystem::path& out) {
  const auto r = test::run_command(
      fmt::format("{} run '{}' --out '{}' --quiet", test::vecusim_exe(), example(name).string(), out.string()));
  EXPECT_EQ(0, r.exit_code) << r.out;
  return json::parse(test::slurp(out / "summary.json"));
}

TEST(Examples, RestbusChassisRuns) {
  test::TempDir dir("example_chassis");
  const json s = run_example("restbus_chassis.toml", dir / "out");
  EXPECT_EQ("ok", s.at("status"));
  std::map<std::string, int> frames;
  for (const CsvFrame& c : read_csv(dir / "out/can_frames.csv")) ++frames[fmt::format("0x{:X}", c.id)];
  // 2 s: WheelSpeeds every 10 ms (200), SteeringAngle every 10 ms from 5 ms (200), AbsStatus
  // every 20 ms (100), EpsTorque every 50 ms (40), BodyShared every 100 ms (20, sent by ABS);
  // AbsEvent once, when the warning level steps at 1.5 s; AbsDiag excluded.
  EXPECT_EQ(200, frames["0x100"]);
  EXPECT_EQ(200, frames["0x180"]);
  EXPECT_EQ(100, frames["0x200"]);
  EXPECT_EQ(40, frames["0x18FEF1FE"]);
  EXPECT_EQ(20, frames["0x500"]);
  EXPECT_EQ(1, frames["0x300"]);
  EXPECT_EQ(0, frames["0x301"]);
  for (const char* f : {"can.log", "can.asc", "can.blf"}) EXPECT_TRUE(std::filesystem::exists(dir / "out" / f)) << f;
}

TEST(Examples, ReplayRecordingRuns) {
  test::TempDir dir("example_replay");
  const json s = run_example("replay_recording.toml", dir / "out");
  EXPECT_EQ("ok", s.at("status"));
  int gateway = 0, tester = 0;
  std::istringstream in(test::slurp(dir / "out/can_frames.csv"));
  std::string line;
  while (std::getline(in, line)) {
    gateway += line.starts_with("chassis,gateway,0x400,");
    tester += line.starts_with("chassis,tester,0x7E0,");
  }
  // gateway: channel 0's six frames at 0 .. 50 ms, a pass every 60 ms from 2 ms: passes at
  // 2, 62, ..., 422 ms complete (8 x 6), the one at 482 ms has 482 and 492 ms before the end.
  EXPECT_EQ(50, gateway);
  // tester: 0x7E0 at 1 and 41 ms, one pass.
  EXPECT_EQ(2, tester);
  EXPECT_TRUE(std::filesystem::exists(dir / "out/can.asc"));
}

// `vecusim can rta` builds the scenario as a run does, so it sees the rest-bus nodes'
// messages with their DBC cycle times. C is the Davis et al. bound at 500 kbit/s (2 us a
// bit), intermission included: 8 data bytes 135 bits, 4 bytes 95, 1 byte 65, an extended
// frame of 8 bytes 160.
TEST(CanRta, SeesTheDbcCycleTimesOfRestbusNodes) {
  const auto r = test::run_command(fmt::format("{} can rta '{}/configs/restbus/restbus_chassis.toml' --json",
                                               test::vecusim_exe(), VECUSIM_SOURCE_DIR));
  ASSERT_EQ(0, r.exit_code) << r.out;
  const auto messages = nlohmann::json::parse(r.out).at("chassis").at("messages");
  const std::map<std::string, std::pair<double, double>> expected{// id -> period, C
                                                                  {"0x100", {0.010, 135 * 2e-6}},
                                                                  {"0x180", {0.010, 135 * 2e-6}},
                                                                  {"0x200", {0.020, 95 * 2e-6}},
                                                                  {"0x500", {0.100, 65 * 2e-6}},
                                                                  {"0x18FEF1FE", {0.050, 160 * 2e-6}}};
  ASSERT_EQ(expected.size(), messages.size()) << messages.dump(2);
  for (const auto& m : messages) {
    const auto it = expected.find(m.at("id").get<std::string>());
    ASSERT_NE(it, expected.end()) << m.dump();
    EXPECT_DOUBLE_EQ(it->second.first, m.at("period_s").get<double>()) << m.dump();
    EXPECT_NEAR(it->second.second, m.at("c_s").get<double>(), 1e-12) << m.dump();
    EXPECT_TRUE(m.at("schedulable").get<bool>()) << m.dump();
  }
}

}  // namespace
}  // namespace vecusim::restbus
