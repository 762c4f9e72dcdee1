// One trace through every format: ASC -> BLF -> candump -> ASC keeps every frame, flag,
// channel, direction and (absolute) time. candump holds no frame durations or bit counts,
// so those are compared up to the candump step only.
#include <gtest/gtest.h>

#include "support.hpp"

namespace vecusim::trace {
namespace {

using namespace std::chrono_literals;
using std::chrono::sys_days;
using std::chrono::year;

struct Absolute {
  WallTime time;
  TraceRecord record;  // its time set to 0
  friend bool operator==(const Absolute&, const Absolute&) = default;
};

std::vector<Absolute> absolute(const std::vector<TraceRecord>& records, const TraceInfo& info, bool keep_timing) {
  std::vector<Absolute> out;
  for (TraceRecord r : records) {
    const WallTime t = info.start + r.time.time_since_epoch();
    r.time = TimePoint{};
    if (!keep_timing) {
      r.frame_duration = Duration(0);
      r.bit_count = 0;
    }
    out.push_back({t, r});
  }
  return out;
}

std::vector<TraceRecord> records_of_every_kind() {
  auto records = test::mixed_records();
  TraceRecord dlc12 = test::frame(4.5, 0x001, false, {1, 2, 3, 4, 5, 6, 7, 8});
  dlc12.frame.dlc = 12;  // classical: DLC 12, 8 bytes
  records.push_back(dlc12);
  records.push_back(test::frame(5.0, 0x7F0, false, {}, true));  // CAN FD without data
  records[0].frame_duration = Duration(230000);
  records[0].bit_count = 118;
  return records;
}

TEST(TraceRoundTrip, AscToBlfToCandumpToAscKeepsEveryFrame) {
  test::TempDir dir("trace_round_trip");
  const TraceInfo info{WallTime(sys_days(year(2026) / 3 / 29)) + 13h + 7min + 5s + 42ms + 250us};
  const auto original = records_of_every_kind();
  const auto expected = absolute(original, info, true);

  test::write_file(dir / "a.asc", original, info);
  TraceInfo asc_info;
  const auto from_asc = read_all(dir / "a.asc", &asc_info);
  ASSERT_EQ(expected, absolute(from_asc, asc_info, true));

  test::write_file(dir / "b.blf", from_asc, asc_info);
  TraceInfo blf_info;
  const auto from_blf = read_all(dir / "b.blf", &blf_info);
  ASSERT_EQ(expected, absolute(from_blf, blf_info, true));

  test::write_file(dir / "c.log", from_blf, blf_info);
  TraceInfo log_info;
  const auto from_log = read_all(dir / "c.log", &log_info);
  ASSERT_EQ(absolute(original, info, false), absolute(from_log, log_info, false));

  test::write_file(dir / "d.asc", from_log, log_info);
  TraceInfo end_info;
  const auto back = read_all(dir / "d.asc", &end_info);
  EXPECT_EQ(absolute(original, info, false), absolute(back, end_info, false));
  EXPECT_EQ(original.size(), back.size());
}

}  // namespace
}  // namespace vecusim::trace
