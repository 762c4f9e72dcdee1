// Transmit queue order, overwrite and overflow; the arbitration order of frame formats.
#include <gtest/gtest.h>

#include <vector>

#include "vecusim/bus/arbitration.hpp"
#include "vecusim/bus/transmit_queue.hpp"
#include "vecusim/error.hpp"

namespace vecusim::bus {
namespace {

CanFrame frame(std::uint32_t id, std::uint8_t first_byte = 0, bool extended = false) {
  const std::uint8_t data[1] = {first_byte};
  return CanFrame::make(CanId{id, extended}, data);
}
CanFrame remote(std::uint32_t id, bool extended = false) {
  CanFrame f;
  f.id = CanId{id, extended};
  f.remote = true;
  return f;
}

std::vector<std::uint32_t> ids(const TransmitQueue& q) {
  std::vector<std::uint32_t> out;
  for (const auto& f : q.snapshot()) out.push_back(f.frame.id.value);
  return out;
}

TEST(Arbitration, LowerIdentifierWins) {
  EXPECT_LT(arbitration_key(frame(0x100)), arbitration_key(frame(0x101)));
  EXPECT_LT(arbitration_key(frame(0x000)), arbitration_key(frame(0x7FF)));
}

TEST(Arbitration, StandardBeatsExtendedWithTheSameBaseIdentifier) {
  // Extended 0x100 << 18 has base identifier 0x100; SRR/IDE recessive lose against RTR/IDE.
  const std::uint32_t ext_same_base = 0x100u << 18;
  EXPECT_LT(arbitration_key(frame(0x100)), arbitration_key(frame(ext_same_base, 0, true)));
  // Even a standard remote frame (RTR recessive, like SRR) wins at IDE.
  EXPECT_LT(arbitration_key(remote(0x100)), arbitration_key(frame(ext_same_base, 0, true)));
  // But a lower base identifier decides first: extended with base 0x0FF beats standard 0x100.
  EXPECT_LT(arbitration_key(frame((0x0FFu << 18) | 0x3FFFF, 0, true)), arbitration_key(frame(0x100)));
  // Extended frames with the same base compare their low 18 bits.
  EXPECT_LT(arbitration_key(frame(ext_same_base | 1, 0, true)), arbitration_key(frame(ext_same_base | 2, 0, true)));
}

TEST(Arbitration, DataBeatsRemote) {
  EXPECT_LT(arbitration_key(frame(0x123)), arbitration_key(remote(0x123)));
  EXPECT_LT(arbitration_key(frame(0x123, 0, true)), arbitration_key(remote(0x123, true)));
  // A remote frame with a lower identifier still wins.
  EXPECT_LT(arbitration_key(remote(0x122)), arbitration_key(frame(0x123)));
}

TEST(TransmitQueue, PriorityOrderWithFifoPerIdentifier) {
  TransmitQueue q;
  q.push(frame(0x300, 1), TimePoint{});
  q.push(frame(0x100, 1), TimePoint{});
  q.push(frame(0x300, 2), TimePoint{});
  q.push(frame(0x200, 1), TimePoint{});
  q.push(frame(0x100, 2), TimePoint{});
  EXPECT_EQ(ids(q), (std::vector<std::uint32_t>{0x100, 0x100, 0x200, 0x300, 0x300}));
  const auto s = q.snapshot();
  EXPECT_EQ(s[0].frame.data[0], 1);
  EXPECT_EQ(s[1].frame.data[0], 2);
  EXPECT_EQ(s[3].frame.data[0], 1);
  EXPECT_EQ(s[4].frame.data[0], 2);
  q.pop_front();
  EXPECT_EQ(q.front().frame.id.value, 0x100u);
  EXPECT_EQ(q.front().frame.data[0], 2);
}

TEST(TransmitQueue, FifoModeKeepsQueueingOrder) {
  TransmitQueue q({QueueOrder::fifo, 8, OverflowPolicy::drop_newest});
  for (std::uint32_t id : {0x300u, 0x100u, 0x200u}) q.push(frame(id), TimePoint{});
  EXPECT_EQ(ids(q), (std::vector<std::uint32_t>{0x300, 0x100, 0x200}));
}

TEST(TransmitQueue, OverwriteKeepsOnlyTheNewestFrameOfAnIdentifier) {
  TransmitQueue q({QueueOrder::overwrite, 8, OverflowPolicy::drop_newest});
  EXPECT_EQ(q.push(frame(0x200, 1), TimePoint{1ms}), TransmitQueue::Push::queued);
  EXPECT_EQ(q.push(frame(0x100, 1), TimePoint{1ms}), TransmitQueue::Push::queued);
  EXPECT_EQ(q.push(frame(0x200, 2), TimePoint{2ms}), TransmitQueue::Push::replaced);
  EXPECT_EQ(ids(q), (std::vector<std::uint32_t>{0x100, 0x200}));
  EXPECT_EQ(q.snapshot()[1].frame.data[0], 2);
  EXPECT_EQ(q.snapshot()[1].queued, TimePoint{2ms});
  EXPECT_EQ(q.overwritten(), 1u);
  EXPECT_EQ(q.dropped(), 0u);
  // Standard and extended 0x200 are different identifiers.
  EXPECT_EQ(q.push(frame(0x200, 3, true), TimePoint{3ms}), TransmitQueue::Push::queued);
  EXPECT_EQ(q.size(), 3u);
}

TEST(TransmitQueue, OverflowDropNewest) {
  TransmitQueue q({QueueOrder::priority, 2, OverflowPolicy::drop_newest});
  q.push(frame(0x300), TimePoint{});
  q.push(frame(0x200), TimePoint{});
  CanId dropped;
  EXPECT_EQ(q.push(frame(0x100), TimePoint{}, &dropped), TransmitQueue::Push::dropped_newest);
  EXPECT_EQ(dropped.value, 0x100u);
  EXPECT_EQ(ids(q), (std::vector<std::uint32_t>{0x200, 0x300}));
  EXPECT_EQ(q.dropped(), 1u);
}

TEST(TransmitQueue, OverflowDropOldest) {
  TransmitQueue q({QueueOrder::priority, 2, OverflowPolicy::drop_oldest});
  q.push(frame(0x100), TimePoint{1ms});  // the oldest, though the most urgent
  q.push(frame(0x300), TimePoint{2ms});
  CanId dropped;
  EXPECT_EQ(q.push(frame(0x200), TimePoint{3ms}, &dropped), TransmitQueue::Push::dropped_oldest);
  EXPECT_EQ(dropped.value, 0x100u);
  EXPECT_EQ(ids(q), (std::vector<std::uint32_t>{0x200, 0x300}));
  EXPECT_EQ(q.dropped(), 1u);
}

TEST(TransmitQueue, SaysWhoseFrameItLetGoOfUnsent) {
  std::uint64_t removed = 99;
  CanId dropped;
  TransmitQueue newest({QueueOrder::priority, 1, OverflowPolicy::drop_newest});
  EXPECT_EQ(newest.push(frame(0x300), TimePoint{}, 1, &dropped, &removed), TransmitQueue::Push::queued);
  EXPECT_EQ(removed, 0u);
  EXPECT_EQ(newest.push(frame(0x100), TimePoint{}, 2, &dropped, &removed), TransmitQueue::Push::dropped_newest);
  EXPECT_EQ(removed, 2u);
  EXPECT_EQ(newest.front().user, 1u);

  TransmitQueue oldest({QueueOrder::priority, 2, OverflowPolicy::drop_oldest});
  oldest.push(frame(0x100), TimePoint{1ms}, 1, &dropped, &removed);
  oldest.push(frame(0x300), TimePoint{2ms}, 2, &dropped, &removed);
  EXPECT_EQ(oldest.push(frame(0x200), TimePoint{3ms}, 3, &dropped, &removed), TransmitQueue::Push::dropped_oldest);
  EXPECT_EQ(removed, 1u);
  EXPECT_EQ(oldest.front().user, 3u);  // 0x200 is now the most urgent

  TransmitQueue overwrite({QueueOrder::overwrite, 4, OverflowPolicy::drop_newest});
  overwrite.push(frame(0x100, 1), TimePoint{1ms}, 5, &dropped, &removed);
  EXPECT_EQ(overwrite.push(frame(0x100, 2), TimePoint{2ms}, 6, &dropped, &removed), TransmitQueue::Push::replaced);
  EXPECT_EQ(removed, 5u);
  EXPECT_EQ(overwrite.front().user, 6u);
}

TEST(TransmitQueue, OverflowErrorLeavesTheQueueUnchanged) {
  TransmitQueue q({QueueOrder::priority, 1, OverflowPolicy::error});
  q.push(frame(0x300), TimePoint{});
  try {
    q.push(frame(0x100), TimePoint{});
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "transmit queue full (1 frames) when queueing 100#00");
  }
  EXPECT_EQ(ids(q), (std::vector<std::uint32_t>{0x300}));
  EXPECT_THROW(TransmitQueue({QueueOrder::priority, 0, OverflowPolicy::error}), Error);
}

TEST(TransmitQueue, SlotsAreReused) {
  TransmitQueue q({QueueOrder::priority, 3, OverflowPolicy::error});
  for (int round = 0; round < 100; ++round) {
    q.push(frame(static_cast<std::uint32_t>(0x100 + round % 7)), TimePoint{});
    q.push(frame(static_cast<std::uint32_t>(0x100 + round % 5)), TimePoint{});
    q.pop_front();
    q.pop_front();
  }
  EXPECT_TRUE(q.empty());
}

}  // namespace
}  // namespace vecusim::bus
