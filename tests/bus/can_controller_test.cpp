// The parts of a bus seen one by one: the controller's candidate, the medium's timing, the
// statistics. (The bus as a whole is can_bus_test.cpp.)
#include <gtest/gtest.h>

#include <vector>

#include "bus_test_util.hpp"
#include "vecusim/bus/can_bus.hpp"

namespace vecusim::bus {
namespace {

using namespace std::chrono_literals;
using testing::frame8;
using testing::Recorder;

TEST(CanController, OffersTheFrontOfItsQueueAndKeepsItsAttempts) {
  Kernel k;
  CanBus can{BusConfig{}};
  can.bind(k);
  Recorder ra, rb;
  NetworkInterface& a = can.attach("a", ra.options());
  NetworkInterface& b = can.attach("b", rb.options());
  EXPECT_EQ(a.controller().candidate(), nullptr);
  a.add(frame8(0x300));
  a.add(frame8(0x200));  // goes to the front: the new candidate
  ASSERT_NE(a.controller().candidate(), nullptr);
  EXPECT_EQ(a.controller().candidate()->frame.id.value, 0x200u);
  b.add(frame8(0x100));
  k.run_until(TimePoint{1s});
  // 0x100 wins the first arbitration, 0x200 the second, 0x300 (candidate in the third only) the third.
  ASSERT_EQ(ra.confirmed.size(), 2u);
  EXPECT_EQ(ra.confirmed[0].id, 0x200u);
  EXPECT_EQ(ra.confirmed[0].attempts, 2u);
  EXPECT_EQ(ra.confirmed[1].attempts, 1u);
  EXPECT_EQ(a.controller().candidate(), nullptr);
  EXPECT_EQ(a.controller().frames_sent(), 2u);
  EXPECT_EQ(b.controller().frames_sent(), 1u);
  EXPECT_EQ(can.medium().arbitrations(), 3u);
}

TEST(BusStatistics, CountsWhatTheMediumCarriedAndWhatTheQueuesLost) {
  Kernel k;
  BusConfig config;
  config.ideal_acknowledge = true;  // one node alone
  CanBus can{config};
  can.bind(k);
  Recorder r;
  DeviceOptions o = r.options();
  o.queue = {QueueOrder::overwrite, 1, OverflowPolicy::drop_newest};
  NetworkInterface& n = can.attach("n", o);
  n.add(frame8(0x123, 1));
  n.add(frame8(0x123, 2));  // replaces the first
  n.add(frame8(0x124));     // the queue is full
  k.run_until(TimePoint{1s});
  const BusStatistics& s = can.statistics();
  EXPECT_EQ(s.frames(), 1u);
  EXPECT_EQ(s.dropped(), 1u);
  const Medium& m = can.medium();
  EXPECT_EQ(s.busy_time(), m.duration_of(m.bits_of(frame8(0x123, 2))));
  const auto ids = s.by_id();
  ASSERT_EQ(ids.size(), 2u);
  EXPECT_EQ(ids[0].id.value, 0x123u);
  EXPECT_EQ(ids[0].frames, 1u);
  EXPECT_EQ(ids[0].overwritten, 1u);
  EXPECT_EQ(ids[1].dropped, 1u);
  EXPECT_EQ(ids[0].max_response, s.busy_time());  // queued at 0 on an idle bus
}

}  // namespace
}  // namespace vecusim::bus
