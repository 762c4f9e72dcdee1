// A bus node that sends a list of messages periodically: rest-bus simulation and benchmarks.
//
// Message k's instance j is queued at offset_k + j * period_k + a release jitter drawn
// uniformly from [0, jitter_k] (integer nanoseconds) from the generator's random stream,
// in Phase::ecu. The payload is a fixed pattern or the instance counter j as a 64-bit
// little-endian number in the first bytes (zeros after the eighth). The node is a
// protocol-layer device of its bus (transmit queue ordered by priority unless configured).
//
// Releases due at the same instant are handled by one kernel event, in message order, so
// a large periodic set costs one event per distinct release time, not one per message.
// Without jitter the releases repeat: from the largest offset on, every least common
// multiple of the periods (the hyperperiod). Such a node works out the releases of one
// hyperperiod at start, in the order a heap of next releases gives them, and replays that
// table from then on (a heap until then); a release then costs no heap operation. Nodes
// whose hyperperiod is over an hour or holds more than 65 536 releases keep the heap.
//
// Several such nodes can share one event per release instant instead of one each: see
// TrafficSchedule below.
//
// Rounds mode (round_frames > 0; the W1 benchmark's traffic): no periods. At t = 0 the node
// queues instance 0 of each of its messages; then it counts the frames it sees end on the
// bus (its own confirmations and every reception) and, each time the count reaches
// round_frames, resets it and queues the next instance of each message, from the callback
// (so at the end of the frame that completes the round).
#pragma once

#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "vecusim/bus/can_bus.hpp"
#include "vecusim/kernel.hpp"
#include "vecusim/random.hpp"

namespace vecusim::bus {

struct PeriodicMessage {
  std::string name;  ///< for reports; may be empty
  CanId id{};
  bool fd = false;
  bool brs = false;
  std::uint8_t dlc = 8;
  Duration period{0};
  Duration offset{0};
  Duration jitter{0};  ///< release jitter, at most the period
  /// Deadline for the schedulability check, relative to the nominal release; default: the period.
  std::optional<Duration> deadline;
  enum class Payload : std::uint8_t { pattern, counter };
  Payload payload = Payload::pattern;
  std::array<std::uint8_t, 64> pattern{};  ///< the data bytes for Payload::pattern

  Duration effective_deadline() const noexcept { return deadline.value_or(period); }
  /// The frame of instance `j`.
  CanFrame frame(std::uint64_t instance) const noexcept;
};

struct TrafficNodeConfig {
  std::string name;
  std::vector<PeriodicMessage> messages;
  QueueConfig queue;
  std::uint32_t round_frames = 0;  ///< 0: periodic; otherwise rounds mode (see above)
};

/// Why the node cannot run, or nothing: period > 0, 0 <= jitter <= period, offset >= 0 (not
/// checked in rounds mode, which has no periods), a valid frame for the bus (DLC,
/// identifier, FD on an FD bus), unique identifiers.
std::optional<std::string> validate(const TrafficNodeConfig& node, bool bus_allows_fd);

namespace detail {

/// The bits of an instance counter that a payload of `length` bytes holds.
constexpr std::uint64_t counter_mask(std::size_t length) noexcept {
  return length >= 8 ? ~std::uint64_t{0} : (std::uint64_t{1} << (8 * length)) - 1;
}
/// A counter payload: `counter` (already cut to the length) as 64-bit little endian in the
/// first eight bytes, in one store; the bytes past the frame's length stay zero.
inline void write_counter(CanFrame& frame, std::uint64_t counter) noexcept {
  if constexpr (std::endian::native == std::endian::big) counter = __builtin_bswap64(counter);
  std::memcpy(frame.data.data(), &counter, sizeof counter);
}

/// Releases that repeat, as one cycle of them: a slot per instant, in time order, each a
/// range of entries (which message of which node), replayed from `begin` every `length`.
struct ReleaseCycle {
  struct Slot {
    std::int64_t offset;  ///< ns from the cycle's start
    std::uint32_t first, count;
  };
  struct Entry {
    std::uint32_t node;  ///< 0 for a node's own cycle
    std::uint32_t message;
  };
  std::vector<Slot> slots;
  std::vector<Entry> entries;
  std::int64_t begin = 0;   ///< ns, where the releases start to repeat
  std::int64_t length = 0;  ///< ns
  bool empty() const noexcept { return slots.empty(); }
};

}  // namespace detail

class TrafficGenerator {
 public:
  /// Throws vecusim::Error (bad_value) with validate()'s reason.
  TrafficGenerator(TrafficNodeConfig config, bool bus_allows_fd);
  TrafficGenerator(const TrafficGenerator&) = delete;
  TrafficGenerator& operator=(const TrafficGenerator&) = delete;

  const TrafficNodeConfig& config() const noexcept { return config_; }

  /// Attaches the node to `bus` as a protocol-layer device named like the node.
  void attach(CanBus& bus);
  /// Schedules the first releases on `kernel` (attributed to `owner`); jitter comes from
  /// `jitter` (required when a message has jitter).
  void start(Kernel& kernel, OwnerId owner, RandomStream* jitter);

  NetworkInterface* interface() noexcept { return nic_; }
  std::uint64_t released() const noexcept { return released_; }

 private:
  friend class TrafficSchedule;
  // start() in two steps: the checks and the table, then the first event.
  void prepare(Kernel& kernel, OwnerId owner, RandomStream* jitter);
  void schedule_first();
  // From `time` on the node's releases belong to a TrafficSchedule: it schedules none of its
  // own at or after it.
  void hand_over_at(std::int64_t time) noexcept { handover_ = time; }
  void release(std::uint32_t message) {
    Outgoing& o = outgoing_[message];
    if (o.counts) o.set_instance();
    ++o.instance;
    nic_->enqueue_valid(o.frame, o.key);
    ++released_;
  }
  bool repeats() const noexcept { return config_.round_frames == 0 && !cycle_.empty(); }

  struct Release {
    std::int64_t time;  // ns
    std::uint32_t message;
  };
  void on_release();
  void on_first_round();
  void on_frame_seen(const Transmission&);
  void queue_round();
  Release next_release(std::uint32_t message, std::uint64_t instance);
  void push(Release r);
  void replace_earliest(Release r);  // the heap's top by its successor
  void build_cycle();
  void on_cycle_release();
  void schedule_release(std::int64_t time);
  void schedule_cycle_release();  // the table's next slot


  TrafficNodeConfig config_;
  NetworkInterface* nic_ = nullptr;
  Kernel* kernel_ = nullptr;
  OwnerId owner_;
  RandomStream* jitter_ = nullptr;
  // A message as it goes into the queue: its frame and arbitration key, worked out once; per
  // instance only a counter payload changes (written into `frame` before it is queued).
  struct Outgoing {
    CanFrame frame;  // instance 0's: a counter's bytes past the frame's length stay zero
    ArbitrationKey key;
    std::uint64_t counter_mask = 0;  // the counter's bits that fit the frame
    bool counts = false;             // Payload::counter
    std::uint64_t instance = 0;      // the next instance number
    void set_instance() noexcept { detail::write_counter(frame, instance & counter_mask); }
  };
  std::vector<Outgoing> outgoing_;  // per message
  std::vector<Release> heap_;            // min-heap on (time, message)
  // The replayed hyperperiod (empty: heap only), from the largest offset on.
  detail::ReleaseCycle cycle_;
  std::int64_t cycle_start_ = 0;  // of the current cycle
  std::size_t slot_ = 0;          // the next slot to release
  std::uint64_t released_ = 0;
  std::uint32_t seen_ = 0;  // rounds mode: frames seen in this round
  std::int64_t handover_ = INT64_MAX;
};

/// Traffic nodes that release together: the nodes whose releases repeat (no jitter, a
/// hyperperiod of at most an hour) share one kernel event per instant at which any of them
/// releases, instead of one event per node and instant. From the largest of their offsets on
/// (each node runs alone until then), the schedule replays the releases of all of them over
/// the least common multiple of their periods, at each instant node by node in the order
/// given to start(), each node's messages in message order. Which node queues first at an
/// instant changes nothing on the bus (every node has its own transmit queue, arbitration
/// goes by identifier); it is the order of their trace records when queues overflow. Nodes
/// that do not repeat, or a merged table of more than 1 048 576 releases, run alone.
class TrafficSchedule {
 public:
  struct Node {
    TrafficGenerator* generator;
    OwnerId owner;        ///< for the events the node schedules alone
    RandomStream* jitter;  ///< as for TrafficGenerator::start()
  };
  /// Starts every node (each attached to its bus); the shared events belong to `owner`.
  /// Errors of a node's releases (a full queue with OverflowPolicy::error) name the node.
  void start(Kernel& kernel, OwnerId owner, std::span<const Node> nodes);

  /// The nodes that release through the shared events.
  std::size_t merged() const noexcept { return members_.size(); }

 private:
  void on_release();

  Kernel* kernel_ = nullptr;
  OwnerId owner_;
  std::vector<TrafficGenerator*> members_;
  detail::ReleaseCycle cycle_;  // Entry::node indexes members_
  std::int64_t start_ = 0;      // of the current cycle
  std::size_t slot_ = 0;
};

}  // namespace vecusim::bus
