// Vector ASC: python-can's reference file, a CANoe-style file, the exact text written,
// round trips and the errors for malformed lines.
#include <sstream>

#include <gtest/gtest.h>

#include "support.hpp"
#include "vecusim/error.hpp"
#include "vecusim/trace/asc.hpp"

namespace vecusim::trace {
namespace {

using namespace std::chrono_literals;
using std::chrono::sys_days;
using std::chrono::year;

const std::filesystem::path shared_logs = std::filesystem::path(VECUSIM_TEST_DATA_DIR) / "can-logs";
const std::filesystem::path data_dir = std::filesystem::path(VECUSIM_TEST_DATA_DIR) / "trace";

std::vector<TraceRecord> read_text(const std::string& text, TraceInfo* info = nullptr) {
  std::istringstream in(text);
  AscReader reader(in, "t.asc");
  std::vector<TraceRecord> out;
  TraceRecord r;
  while (reader.next(r)) out.push_back(r);
  if (info) *info = reader.info();
  return out;
}

std::string error_of(const std::string& text) {
  try {
    read_text(text);
  } catch (const Error& e) {
    EXPECT_EQ(make_error_code(errc::bad_input_file), e.code());
    return e.what();
  }
  ADD_FAILURE() << "no error for " << text;
  return {};
}

std::vector<std::uint8_t> bytes(const TraceRecord& r) { return {r.frame.payload().begin(), r.frame.payload().end()}; }

TEST(Asc, ReadsThePythonCanReferenceFile) {
  TraceInfo info;
  const auto r = read_all(shared_logs / "sample.asc", &info);
  ASSERT_EQ(6u, r.size());
  EXPECT_EQ(WallTime(sys_days(year(2026) / 1 / 1)), info.start);  // Begin Triggerblock, not the date line
  EXPECT_EQ(TimePoint(0ms), r[0].time);
  EXPECT_EQ(bus::CanId::standard(0x123), r[0].frame.id);
  EXPECT_EQ((std::vector<std::uint8_t>{0x11, 0x22, 0x33, 0x44, 0x55, 0x66, 0x77, 0x88}), bytes(r[0]));
  EXPECT_EQ(bus::CanId::extended_id(0x18DAF110), r[1].frame.id);
  EXPECT_EQ(Direction::tx, r[1].direction);
  EXPECT_EQ(TimePoint(10ms), r[1].time);
  EXPECT_TRUE(r[2].frame.remote);
  EXPECT_EQ(8, r[2].frame.dlc);
  EXPECT_EQ(0, r[3].frame.dlc);
  EXPECT_TRUE(r[4].frame.fd);
  EXPECT_TRUE(r[4].frame.brs);
  EXPECT_EQ(9, r[4].frame.dlc);
  EXPECT_EQ(0x0B, r[4].frame.data[11]);
  EXPECT_TRUE(r[5].error_frame);
  EXPECT_EQ(TimePoint(50ms), r[5].time);
  for (const auto& rec : r) EXPECT_EQ(0, rec.channel);  // written as channel 1
}

TEST(Asc, ReadsCanoeStyleFile) {
  TraceInfo info;
  const auto r = read_all(data_dir / "canoe_style.asc", &info);
  ASSERT_EQ(8u, r.size());
  EXPECT_EQ(WallTime(sys_days(year(2020) / 6 / 10)) + 10h + 43min + 19s + 305ms, info.start);

  EXPECT_EQ(TimePoint(500ms), r[0].time);
  EXPECT_EQ(bus::CanId::standard(0x123), r[0].frame.id);
  EXPECT_EQ(Direction::rx, r[0].direction);
  EXPECT_EQ(0x88, r[0].frame.data[7]);
  EXPECT_EQ(Duration(230000), r[0].frame_duration);
  EXPECT_EQ(118u, r[0].bit_count);

  EXPECT_EQ(1, r[1].channel);
  EXPECT_EQ(bus::CanId::extended_id(0x18FEF1FE), r[1].frame.id);
  EXPECT_EQ(Direction::tx, r[1].direction);
  EXPECT_EQ((std::vector<std::uint8_t>{1, 2}), bytes(r[1]));
  EXPECT_EQ(70u, r[1].bit_count);

  EXPECT_TRUE(r[2].frame.remote);
  EXPECT_EQ(8, r[2].frame.dlc);

  // CANFD line with a symbolic name, BRS and ESI.
  EXPECT_EQ(TimePoint(1000100us), r[3].time);
  EXPECT_TRUE(r[3].frame.fd);
  EXPECT_TRUE(r[3].frame.brs);
  EXPECT_TRUE(r[3].frame.esi);
  EXPECT_EQ(12u, r[3].frame.length());
  EXPECT_EQ(0x0B, r[3].frame.data[11]);
  EXPECT_EQ(Duration(200000), r[3].frame_duration);
  EXPECT_EQ(400u, r[3].bit_count);

  // Classical frames in CAN FD format (no FDF flag).
  EXPECT_FALSE(r[4].frame.fd);
  EXPECT_EQ(bus::CanId::extended_id(0x123), r[4].frame.id);
  EXPECT_EQ(1, r[4].channel);
  EXPECT_EQ(Direction::tx, r[4].direction);
  EXPECT_EQ(8, r[4].frame.dlc);
  EXPECT_FALSE(r[5].frame.fd);
  EXPECT_TRUE(r[5].frame.remote);
  EXPECT_EQ(8, r[5].frame.dlc);

  EXPECT_TRUE(r[6].error_frame);
  EXPECT_EQ(TimePoint(1100ms), r[6].time);
  EXPECT_TRUE(r[7].error_frame);  // CAN FD error frame; the TxRq line before it is not a frame
  EXPECT_EQ(TimePoint(1300ms), r[7].time);
}

TEST(Asc, DecimalBaseRelativeTimestampsAndGermanDates) {
  TraceInfo info;
  const auto r = read_text(
      "date Mi Jun 10 10:43:19.305 2020\n"
      "base dec  timestamps relative\n"
      "no internal events logged\n"
      "   0.500000 1  291             Rx   d 2 17 255\n"
      "   0.250000 1  419361278x      Tx   d 1 16\n",
      &info);
  ASSERT_EQ(2u, r.size());
  EXPECT_EQ(WallTime(sys_days(year(2020) / 6 / 10)) + 10h + 43min + 19s + 305ms, info.start);
  EXPECT_EQ(bus::CanId::standard(0x123), r[0].frame.id);
  EXPECT_EQ((std::vector<std::uint8_t>{17, 255}), bytes(r[0]));
  EXPECT_EQ(TimePoint(750ms), r[1].time);  // relative: 0.5 + 0.25
  EXPECT_EQ(bus::CanId::extended_id(0x18FEF1FE), r[1].frame.id);
}

TEST(Asc, WritesCanoeLines) {
  std::ostringstream out;
  AscWriter w(out, TraceInfo{WallTime(sys_days(year(2026) / 1 / 1)) + 1500ms + 250us});
  w.write(test::frame(0.0, 0x123, false, {0x11, 0x22}));
  TraceRecord timed = test::remote(0.01, 0x18DAF110, true, 8, Direction::tx, 1);
  timed.frame_duration = Duration(123000);
  timed.bit_count = 67;
  w.write(timed);
  w.write(test::frame(0.02, 0x456, false, {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11}, true, true));
  w.write(test::error_frame(0.05));
  w.close();
  EXPECT_EQ(
      "date Thu Jan 01 12:00:01.500 am 2026\n"
      "base hex  timestamps absolute\n"
      "internal events logged\n"
      "Begin Triggerblock Thu Jan 01 12:00:01.500 am 2026\n"
      "   0.000000 Start of measurement\n"
      "   0.000250 1  123             Rx   d 2 11 22  Length = 0 BitCount = 0 ID = 291\n"
      "   0.010250 2  18DAF110x       Tx   r 8  Length = 123000 BitCount = 67 ID = 417001744x\n"
      "   0.020250 CANFD   1 Rx        456                                   1 0 9 12 00 01 02 03 04 05 06 07 08 09 "
      "0A 0B        0    0     3000        0        0        0        0        0\n"
      "   0.050250 1  ErrorFrame\n"
      "End TriggerBlock\n",
      out.str());
}

TEST(Asc, RoundTripKeepsEveryField) {
  test::TempDir dir("asc_roundtrip");
  auto records = test::mixed_records();
  records[0].frame_duration = Duration(230000);
  records[0].bit_count = 118;
  records[6].frame_duration = Duration(98000);
  records[6].bit_count = 230;
  records.push_back(test::frame(5.0, 0x7F0, false, {}, true));  // CAN FD without data
  const TraceInfo info{WallTime(sys_days(year(2026) / 3 / 29)) + 13h + 7min + 5s + 42ms};
  test::write_file(dir / "t.asc", records, info);
  TraceInfo back;
  EXPECT_EQ(records, read_all(dir / "t.asc", &back));
  EXPECT_EQ(info.start, back.start);
}

TEST(Asc, MalformedFrameLinesSayWhichAndWhy) {
  const std::string head = "date Thu Jan 01 12:00:00.000 am 2026\nbase hex  timestamps absolute\n";
  EXPECT_EQ("t.asc:3: error: data byte 'ZZ' is not a hex number",
            error_of(head + "   1.000000 1  123             Rx   d 8 01 02 03 04 05 06 07 ZZ\n"));
  EXPECT_EQ("t.asc:3: error: DLC 8 needs 8 data bytes, found 2", error_of(head + "   1.0 1  123 Rx d 8 01 02\n"));
  EXPECT_EQ("t.asc:4: error: expected 'd' (data) or 'r' (remote) after the direction, found 'q'",
            error_of(head + "   1.0 1  123 Rx d 0\n   1.1 1  123 Rx q 8\n"));
  EXPECT_EQ("t.asc:3: error: CAN id '800' does not fit in 11 bits", error_of(head + "   1.0 1  800 Rx d 0\n"));
  EXPECT_EQ("t.asc:3: error: channel '0' is not a channel number (1, 2, ...)", error_of(head + "   1.0 0  123 Rx d 0\n"));
  EXPECT_EQ("t.asc:3: error: 10 data bytes is not a CAN FD length",
            error_of(head + "   1.0 CANFD 1 Rx 456 1 0 9 10 00 01 02 03 04 05 06 07 08 09 0 0 3000 0 0 0 0 0\n"));
  EXPECT_EQ("t.asc:3: error: DLC a does not match data length 12",
            error_of(head + "   1.0 CANFD 1 Rx 456 1 0 a 12 00 01 02 03 04 05 06 07 08 09 0A 0B 0 0 3000 0 0 0 0 0\n"));
  EXPECT_EQ("t.asc:2: error: expected 'base hex' or 'base dec', found 'base oct'", error_of("date x\nbase oct\n"));
}

TEST(Asc, DatesOfOtherToolsAreRead) {
  TraceInfo info;
  // log2asc writes the date without milliseconds and without am/pm.
  read_text("date Thu Jan  1 00:00:01 1970\nbase hex  timestamps absolute\n", &info);
  EXPECT_EQ(WallTime(1s), info.start);
  read_text("date Sat Mar 14 01:05:09 pm 2026\n", &info);
  EXPECT_EQ(WallTime(sys_days(year(2026) / 3 / 14)) + 13h + 5min + 9s, info.start);
  read_text("Begin Triggerblock Thu Jan 01 12:00:00.0 AM 2026\n", &info);  // python-can's form
  EXPECT_EQ(WallTime(sys_days(year(2026) / 1 / 1)), info.start);
}

}  // namespace
}  // namespace vecusim::trace
