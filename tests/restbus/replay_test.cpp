// Trace replay into a bus: python-can's reference traces (tests/data/can-logs, frames listed in
// its README) replayed into a CAN FD bus at 500 kbit/s / 2 Mbit/s. A frame is queued at its
// recorded time and, the bus being idle, starts then and ends one frame duration later:
// for classical frames bits x 2 us with the bits counted in the test from the definition
// (reference_bits.hpp), for the CAN FD frame the bus's bit count at the two rates.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "reference_bits.hpp"
#include "support.hpp"
#include "vecusim/bus/bit_timing.hpp"

namespace vecusim::restbus {
namespace {

using ::testing::HasSubstr;
using ::testing::MatchesRegex;
using namespace std::chrono_literals;

constexpr std::int64_t bit_ns = 2000;  // 500 kbit/s

struct Expected {
  Duration at;
  std::uint32_t id;
  bool extended;
  bool remote;
  bool fd;
  unsigned dlc;
  std::string data;
  std::vector<std::uint8_t> bytes;
};

// The time a sample file holds for a frame written at base + `s` seconds (gen_samples.py):
// candump and ASC write decimal microseconds, exact here; python-can's BLF writer stores
// int((timestamp - start) * 1e9) of the float timestamps (can/io/blf.py), so 0.04 s after
// 1767225600.0 becomes 39999961 ns.
Duration recorded(double s, bool blf) {
  if (!blf) return Duration(std::llround(s * 1e9));
  const double base = 1767225600.0;
  return Duration(static_cast<std::int64_t>(((base + s) - base) * 1e9));
}

// tests/data/can-logs/README.md, "Frames written"; the error frame at 50 ms is not replayed. The
// candump log loses the remote frame's DLC (written "7DF#R"), the others keep DLC 8.
std::vector<Expected> sample_frames(const std::string& file) {
  const bool blf = file.ends_with(".blf");
  const unsigned remote_dlc = file.ends_with(".log") ? 0 : 8;
  std::vector<Expected> out{
      {0ms, 0x123, false, false, false, 8, "11 22 33 44 55 66 77 88", {0x11, 0x22, 0x33, 0x44, 0x55, 0x66, 0x77, 0x88}},
      {10ms, 0x18DAF110, true, false, false, 3, "02 10 03", {0x02, 0x10, 0x03}},
      {20ms, 0x7DF, false, true, false, remote_dlc, "", {}},
      {30ms, 0x000, false, false, false, 0, "", {}},
      {40ms, 0x456, false, false, true, 9, "00 01 02 03 04 05 06 07 08 09 0A 0B", {}},
  };
  for (Expected& e : out) e.at = recorded(to_seconds(e.at), blf);
  return out;
}

Duration duration_of(const Expected& e, const bus::CanFrame& sent) {
  if (!e.fd) return Duration(bit_ns * test::reference_classical_bits(e.id, e.extended, e.remote, e.dlc, e.bytes));
  return bus::frame_duration(bus::frame_bits(sent), bus::BitRates{500'000, 2'000'000});
}

std::string scenario(const std::filesystem::path& file, const std::string& replay_keys,
                     const std::string& stop = "100ms", const std::string& kind = "can-fd") {
  return fmt::format(R"([simulation]
stop_time = "{}"
[[bus]]
name = "chassis"
ideal_ack = true
kind = "{}"
bitrate = 500_000
{}
[[bus.replay]]
file = "{}"
{}
)",
                     stop, kind, kind == "can-fd" ? "data_bitrate = 2_000_000" : "", file.string(), replay_keys);
}

class ReplaySample : public ::testing::TestWithParam<std::string> {
 protected:
  ReplaySample() : dir_("replay_" + GetParam().substr(GetParam().size() - 3)) {}
  std::filesystem::path file() const { return test::shared_logs / GetParam(); }
  std::vector<Expected> frames() const { return sample_frames(GetParam()); }
  std::unique_ptr<test::Run> run(const std::string& keys, Duration stop = 100ms) {
    return test::run(dir_.write("s.toml", scenario(file(), keys, format(stop))), "chassis", TimePoint(stop));
  }
  test::TempDir dir_;
};

void expect_frames(const std::vector<Expected>& expected, const std::vector<bus::Transmission>& got, Duration shift) {
  ASSERT_EQ(expected.size(), got.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const Expected& e = expected[i];
    const bus::Transmission& t = got[i];
    EXPECT_EQ(e.id, t.frame.id.value) << i;
    EXPECT_EQ(e.extended, t.frame.id.extended) << i;
    EXPECT_EQ(e.remote, t.frame.remote) << i;
    EXPECT_EQ(e.fd, t.frame.fd) << i;
    EXPECT_EQ(e.fd, t.frame.brs) << i;  // the FD frame was written with BRS
    EXPECT_EQ(e.dlc, t.frame.dlc) << i;
    EXPECT_EQ(e.data, test::hex(t.frame)) << i;
    EXPECT_EQ(e.at + shift, t.queued.time_since_epoch()) << i;
    EXPECT_EQ(t.queued, t.arbitration_start) << i;  // the bus is idle
    EXPECT_EQ(t.queued + duration_of(e, t.frame), t.end) << i;
  }
}

TEST(ReferenceBits, HandCountedFrames) {
  // bus/README.md: std 0x000 with 8 x 00 is 127 bits, std 0x555 with 8 x 55 is 112 bits.
  EXPECT_EQ(127, test::reference_classical_bits(0x000, false, false, 8, std::vector<std::uint8_t>(8, 0x00)));
  EXPECT_EQ(112, test::reference_classical_bits(0x555, false, false, 8, std::vector<std::uint8_t>(8, 0x55)));
  EXPECT_EQ(150, test::reference_classical_bits(0x00000000, true, false, 8, std::vector<std::uint8_t>(8, 0x00)));
}

TEST_P(ReplaySample, FramesArriveAtTheirTimesPlusTheirDuration) {
  const auto r = run("");
  expect_frames(frames(), r->recorder.frames, 0ms);
  auto* bus = dynamic_cast<bus::CanBusComponent*>(r->system->find("chassis"));
  EXPECT_EQ("replay", bus->bus().device(r->recorder.frames.at(0).sender).name());
  const auto& j = r->summary.at("replays").at("chassis_replay");
  EXPECT_EQ(5, j.at("frames_queued").get<int>());
  EXPECT_EQ(1, j.at("error_frames_skipped").get<int>());
}

TEST_P(ReplaySample, OffsetShiftsEveryFrame) {
  const auto r = run("offset = \"2.5ms\"");
  expect_frames(frames(), r->recorder.frames, 2500us);
}

TEST_P(ReplaySample, NegativeOffsetSkipsTheBeginning) {
  const auto r = run("offset = \"-15ms\"");
  auto expected = frames();
  expected.erase(expected.begin(), expected.begin() + 2);  // 0 and 10 ms fall before the start
  expect_frames(expected, r->recorder.frames, -15ms);
  EXPECT_EQ(2, r->summary.at("replays").at("chassis_replay").at("skipped_before_start").get<int>());
}

TEST_P(ReplaySample, OnlyTheGivenIds) {
  const auto r = run("ids = [0x456, 0x18DAF110]");
  auto all = frames();
  expect_frames({all[1], all[4]}, r->recorder.frames, 0ms);
}

TEST_P(ReplaySample, LoopRepeatsAtTheTracesPace) {
  // Frames at 0 .. 40 ms, 5 of them: a pass is the length + the mean spacing, 40 + 10 = 50 ms
  // (from BLF's times: 39999961 + 39999961 / 4 ns).
  const auto all = frames();
  const Duration length = all.back().at - all.front().at;
  const Duration pass_length = length + length / 4;
  const auto r = run("loop = true", 125ms);
  std::vector<Expected> expected;
  for (int pass = 0; pass < 3; ++pass)
    for (const Expected& e : all)
      if (e.at + pass * pass_length <= 120ms) {
        expected.push_back(e);
        expected.back().at += pass * pass_length;
      }
  ASSERT_EQ(13u, expected.size());
  expect_frames(expected, r->recorder.frames, 0ms);
}

TEST_P(ReplaySample, LoopPeriodGiven) {
  const auto r = run("loop = true\nloop_period = \"100ms\"\nids = [0x123]", 250ms);
  ASSERT_EQ(3u, r->recorder.frames.size());
  EXPECT_EQ(200ms, r->recorder.frames[2].queued.time_since_epoch());
}

TEST_P(ReplaySample, ChannelsThatSelectNothingAreAnError) {
  const std::string e = test::error_of(dir_.write("s.toml", scenario(file(), "channels = [1]")));
  EXPECT_THAT(e,
              HasSubstr("s.toml:11:12: error: [[bus.replay]] #1 of bus 'chassis': 'channels' selects no CAN frame of"));
  EXPECT_THAT(e, HasSubstr("(5 frames in the file)"));
}

TEST_P(ReplaySample, CanFdFrameForAClassicalBusIsAnErrorNamingTheRecord) {
  const std::string e = test::error_of(dir_.write("s.toml", scenario(file(), "", "100ms", "can")));
  EXPECT_THAT(e, MatchesRegex(".*" + GetParam() + ": record 5 \\(t = [0-9.]+ms, id 0x456\\): (.|\n)*"));
  EXPECT_THAT(e, HasSubstr("bus 'chassis' is of kind \"can\""));
  EXPECT_THAT(
      e, MatchesRegex("(.|\n)*s\\.toml:10:8: note: the trace of \\[\\[bus.replay\\]\\] 'replay' of bus 'chassis'"));
  // Leaving the FD frame out makes it fine.
  EXPECT_EQ("no error", test::error_of(dir_.write("s.toml", scenario(file(), "ids = [0x123]", "100ms", "can"))));
}

INSTANTIATE_TEST_SUITE_P(Formats, ReplaySample, ::testing::Values("sample.log", "sample.asc", "sample.blf"),
                         [](const auto& p) { return p.param.substr(p.param.size() - 3); });

TEST(Replay, BadTraceFileGivesTheReadersErrorWithFileAndLine) {
  test::TempDir dir("replay_bad");
  dir.write("bad.log", "(1.000000) can0 123#11\n(1.010000) can0 12G#00\n");
  const std::string e = test::error_of(dir.write("s.toml", scenario(dir / "bad.log", "")));
  EXPECT_THAT(e, MatchesRegex(
                     ".*bad\\.log:2: error: .*\n.*s\\.toml:10:8: note: the trace of \\[\\[bus.replay\\]\\] 'replay' of "
                     "bus 'chassis'"))
      << e;
}

TEST(Replay, KeysAreChecked) {
  test::TempDir dir("replay_keys");
  const auto log = test::shared_logs / "sample.log";
  EXPECT_THAT(test::error_of(dir.write("s.toml", scenario(log, "ofset = \"1ms\""))),
              HasSubstr("[[bus.replay]] #1 of bus 'chassis': unknown key 'ofset'; did you mean 'offset'?"));
  EXPECT_THAT(test::error_of(dir.write("s.toml", scenario(log, "loop_period = \"1s\""))),
              HasSubstr("'loop_period' needs loop = true"));
  EXPECT_THAT(
      test::error_of(dir.write("s.toml", scenario(log, "loop = true\nloop_period = \"30ms\""))),
      HasSubstr("'loop_period' is 30ms, not longer than the selected frames (40ms from the first to the last)"));
  EXPECT_THAT(test::error_of(dir.write("s.toml", scenario(dir / "none.log", ""))), HasSubstr("which is not a file"));
  dir.write("t.txt", "");
  EXPECT_THAT(test::error_of(dir.write("s.toml", scenario(dir / "t.txt", ""))),
              HasSubstr("which is not a trace file (.log, .asc or .blf)"));
}

TEST(Replay, TwoReplaysOnOneBus) {
  test::TempDir dir("replay_two");
  const std::string text = scenario(test::shared_logs / "sample.log", "ids = [0x123]") +
                           fmt::format("[[bus.replay]]\nfile = \"{}\"\nids = [0x000]\noffset = \"1ms\"\n",
                                       (test::shared_logs / "sample.blf").string());
  const auto r = test::run(dir.write("s.toml", text), "chassis", TimePoint(100ms));
  ASSERT_EQ(2u, r->recorder.frames.size());
  auto* bus = dynamic_cast<bus::CanBusComponent*>(r->system->find("chassis"));
  EXPECT_EQ("replay", bus->bus().device(r->recorder.frames[0].sender).name());
  EXPECT_EQ("replay2", bus->bus().device(r->recorder.frames[1].sender).name());
  EXPECT_EQ(recorded(0.030, true) + 1ms, r->recorder.frames[1].queued.time_since_epoch());
}

}  // namespace
}  // namespace vecusim::restbus
