// What a bus observed, for reports: frames and busy time, frames lost to full transmit
// queues, and per identifier the counts and response times of IdStatistics.
//
// The medium counts every frame that ends (count_frame(), before anyone is told of it);
// the network interfaces count what their transmit queues drop or overwrite. Identifiers
// get a dense slot in first-seen order (one load for a standard identifier): the medium
// looks a frame's identifier up once and uses the slot for its delivery list too.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include "vecusim/bus/detail/id_index.hpp"
#include "vecusim/bus/device.hpp"
#include "vecusim/bus/id_statistics.hpp"
#include "vecusim/time.hpp"

namespace vecusim::bus {

class BusStatistics {
 public:
  /// The slot of `id`, adding the identifier (allocating) the first time it is seen.
  std::uint32_t slot(CanId id) {
    const std::uint32_t found = index_.find(id);
    return found != detail::IdIndex::none ? found : add(id);
  }

  /// A frame ended: it counts for the bus and for its identifier, at `slot` = slot(id).
  void count_frame(std::uint32_t slot, const Transmission& t) noexcept {
    ++frames_;
    busy_time_ += t.end - t.arbitration_start;
    IdStatistics& s = ids_[slot];
    const Duration response = t.end - t.queued;
    ++s.frames;
    s.min_response = std::min(s.min_response, response);
    s.max_response = std::max(s.max_response, response);
    s.response_sum_ns += response.count();
    s.max_queueing = std::max(s.max_queueing, t.arbitration_start - t.queued);
  }
  /// A full transmit queue dropped a frame of `id` (the new one or the oldest waiting one).
  void count_drop(CanId id) {
    ++dropped_;
    ++ids_[slot(id)].dropped;
  }
  /// An overwrite-mode queue replaced a waiting frame of `id` by a newer one.
  void count_overwritten(CanId id) { ++ids_[slot(id)].overwritten; }

  std::uint64_t frames() const noexcept { return frames_; }
  /// Sum of the durations of the frames that ended (0 with ideal timing).
  Duration busy_time() const noexcept { return busy_time_; }
  /// The bus load over a run of `span` from time zero: the share of it the bus was busy
  /// (0 for an empty span).
  double load(Duration span) const noexcept {
    return span > Duration::zero() ? to_seconds(busy_time_) / to_seconds(span) : 0.0;
  }
  /// Frames dropped by full transmit queues, over all devices.
  std::uint64_t dropped() const noexcept { return dropped_; }
  /// Per identifier, sorted by (standard before extended, identifier).
  std::vector<IdStatistics> by_id() const;

 private:
  std::uint32_t add(CanId id);

  detail::IdIndex index_;
  std::vector<IdStatistics> ids_;  // by slot
  std::uint64_t frames_ = 0;
  std::uint64_t dropped_ = 0;
  Duration busy_time_{0};
};

}  // namespace vecusim::bus
