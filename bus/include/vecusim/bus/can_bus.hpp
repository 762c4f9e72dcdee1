// A CAN or CAN FD bus as discrete events on a Kernel: per device a NetworkInterface
// (transmit queue + MAC controller), all MACs of the bus on one medium.
//
// What happens, timing "exact":
//  - A device queues a frame (any phase). If the medium is idle, an arbitration is
//    scheduled at the same instant in Phase::arbitration, so everything queued at that
//    instant by any device (Phase::ecu and earlier) competes, whatever the call order.
//  - Arbitration: every MAC with a frame offers its best one; the lowest arbitration key
//    wins (arbitration.hpp); the losers keep their frames for the next arbitration. The
//    winner's frame takes frame_bits() bit times (bit_timing.hpp, with the bus's stuffing
//    mode), intermission included.
//  - At the end of the frame, in Phase::bus: the frame goes into the trace hash and to the
//    observers, every other device whose filters accept it receives it, the sender gets its
//    confirmation, and the medium is idle again: if frames wait, the next arbitration runs
//    at this instant (in Phase::arbitration, so that devices reacting in Phase::ecu to what
//    they just received compete too; at once, without an event, when nothing else is
//    pending at this instant and no driver-layer device has to be asked).
//  - An idle bus schedules nothing and costs nothing.
// Timing "ideal": no bus time. Everything queued at an instant is delivered in the
// arbitration phase of that instant, one frame after another in arbitration order; frames
// queued by receivers during that burst join it.
//
// Costs per frame: arbitration O(log n) in the devices (a winner tree, updated only when a
// device's best frame changes), delivery linear in the devices that accept the identifier
// (resolved once per identifier into a flat list of callbacks), statistics in a flat array
// reached by a direct table for standard identifiers, no allocation in steady state, no
// string lookup, no virtual call (callbacks are function pointers).
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "vecusim/bus/bit_timing.hpp"
#include "vecusim/bus/detail/arbitration_tree.hpp"
#include "vecusim/bus/detail/id_index.hpp"
#include "vecusim/bus/device.hpp"
#include "vecusim/bus/transmit_queue.hpp"
#include "vecusim/kernel.hpp"

namespace vecusim::bus {
namespace detail {
struct ClassicalCounters;
}

enum class BusTiming : std::uint8_t { exact, ideal };

struct BusConfig {
  std::string name = "can";
  bool fd = false;  ///< a CAN FD bus: FD frames allowed (a classical bus refuses them)
  BitRates rates;
  StuffingMode stuffing = StuffingMode::exact;
  BusTiming timing = BusTiming::exact;
  /// Ideal timing: the most frames one instant may carry before the bus reports a livelock.
  std::uint64_t ideal_burst_limit = 1'000'000;
};

/// Results per identifier. Response time runs from queueing to the end of the frame
/// (end of intermission), queueing delay from queueing to the SOF of the won arbitration.
struct IdStatistics {
  CanId id;
  std::uint64_t frames = 0;
  std::uint64_t dropped = 0;      ///< refused or evicted by a full transmit queue
  std::uint64_t overwritten = 0;  ///< replaced by a newer frame (overwrite mode)
  Duration min_response = Duration::max();
  Duration max_response{0};
  std::int64_t response_sum_ns = 0;
  Duration max_queueing{0};

  Duration mean_response() const noexcept {
    return frames == 0 ? Duration{0} : Duration{response_sum_ns / static_cast<std::int64_t>(frames)};
  }
};

class CanBus;
class TrafficGenerator;

/// One device's access to the bus: its transmit queue and MAC. Owned by the bus; the
/// reference stays valid as long as the bus.
class NetworkInterface {
 public:
  NetworkInterface(const NetworkInterface&) = delete;
  NetworkInterface& operator=(const NetworkInterface&) = delete;

  const std::string& name() const noexcept { return name_; }
  NodeIndex index() const noexcept { return index_; }
  Layer layer() const noexcept { return options_.layer; }
  CanBus& bus() noexcept { return *bus_; }

  /// Protocol layer: queues a complete frame. Throws vecusim::Error (bad_value) for an
  /// invalid frame, an FD frame on a classical bus, or a device of another layer.
  /// `user` is the sender's tag of the frame: it comes back in the Transmission, to every
  /// receiver and in the confirmation; `removed_user` receives the tag of a frame the queue
  /// let go of unsent (this one when dropped, an older one dropped or replaced), else 0.
  TransmitQueue::Push add(const CanFrame& frame, std::uint64_t user = 0, std::uint64_t* removed_user = nullptr);

  /// Functional layer: queues `payload` as a frame with identifier `id`, in the format of
  /// DeviceOptions (fd, brs). An FD payload whose length has no DLC is padded with zeros to
  /// the next length that has one; a classical payload must be at most 8 bytes.
  TransmitQueue::Push transmit_pdu(std::span<const std::uint8_t> payload, CanId id);

  /// Driver layer: the device has frames; its MAC asks its FrameSource at the next
  /// arbitration (and again after each confirmation) until the source returns false.
  void request_transmission();

  const TransmitQueue& queue() const noexcept { return queue_; }
  std::uint64_t frames_sent() const noexcept { return sent_; }
  std::uint64_t frames_received() const noexcept;

 private:
  friend class CanBus;
  // Checks its frames against the bus once, when it attaches, and queues them with
  // enqueue_valid(): their contents change per instance, their validity does not.
  friend class TrafficGenerator;
  NetworkInterface(CanBus& bus, std::string name, NodeIndex index, DeviceOptions options);
  bool accepts(CanId id) const noexcept;
  TransmitQueue::Push enqueue(const CanFrame& frame, std::uint64_t user = 0, std::uint64_t* removed_user = nullptr);
  /// add() without its checks, for a protocol-layer device's frame known to be valid here;
  /// `key` is its arbitration_key().
  TransmitQueue::Push enqueue_valid(const CanFrame& frame, ArbitrationKey key);
  /// What a push straight into the queue at `position` means for the MAC.
  TransmitQueue::Push queued_directly(std::uint32_t position);

  CanBus* bus_;
  std::string name_;
  NodeIndex index_;
  DeviceOptions options_;
  TransmitQueue queue_;
  std::uint64_t name_hash_ = 0;
  // MAC state
  QueuedFrame* candidate_ = nullptr;  // the frame offered at the next arbitration
  QueuedFrame mailbox_;               // driver layer: the single transmit buffer
  bool mailbox_full_ = false;
  bool wants_fetch_ = false;  // driver layer: ask the source at the next arbitration
  bool in_fetch_list_ = false;
  std::uint64_t sent_ = 0;
};

class CanBus {
 public:
  /// Throws vecusim::Error (bad_value) for a bit rate of 0 or a data bit rate on a
  /// classical bus.
  explicit CanBus(BusConfig config);
  ~CanBus();
  CanBus(const CanBus&) = delete;
  CanBus& operator=(const CanBus&) = delete;

  const BusConfig& config() const noexcept { return config_; }
  const std::string& name() const noexcept { return config_.name; }

  /// The kernel the bus schedules on (events attributed to an owner named like the bus).
  /// Once, before the first frame is queued.
  void bind(Kernel& kernel);
  bool bound() const noexcept { return kernel_ != nullptr; }

  /// Attaches a device. Names are unique on a bus (vecusim::Error bad_value otherwise); a
  /// driver-layer device needs a FrameSource. Devices may attach at any time; attaching
  /// while frames flow resets the identifier -> receiver cache. A device that attaches in a
  /// receiver's callback receives from the next frame on; the frame being delivered still
  /// reaches every other receiver.
  NetworkInterface& attach(std::string device, DeviceOptions options);
  NetworkInterface* find_device(std::string_view device) noexcept;
  std::size_t device_count() const noexcept { return devices_.size(); }
  NetworkInterface& device(NodeIndex index) noexcept { return *devices_[index.value]; }

  /// Called for every frame that ends, before receivers and sender (frame logs, traces).
  void add_observer(FrameHandler observer) { observers_.push_back(observer); }

  std::uint64_t frames() const noexcept { return frames_; }
  /// Sum of the durations of the frames that ended.
  Duration busy_time() const noexcept { return busy_time_; }
  std::uint64_t arbitrations() const noexcept { return arbitrations_; }
  /// Per identifier, sorted by (standard before extended, identifier).
  std::vector<IdStatistics> id_statistics() const;
  /// Frames dropped by full transmit queues, over all devices.
  std::uint64_t dropped() const noexcept { return dropped_; }

 private:
  friend class NetworkInterface;
  // Per identifier: statistics, and who receives it (a range of receivers_).
  struct IdInfo {
    IdStatistics stats;
    std::uint32_t receivers_begin = 0;
    std::uint32_t receivers_count = 0;
    // Where the calls of the last device that sent this identifier sit in the range
    // (receivers never get their own frames), so that delivery skips them without a test
    // per receiver; looked for again when another device sends the identifier.
    std::uint32_t sender = UINT32_MAX;
    std::uint32_t sender_begin = 0;
    std::uint32_t sender_end = 0;
    bool receivers_known = false;
  };
  // One call of a delivery list: a device's callback, copied out of the device so that
  // delivering touches one contiguous array and not every device object. A device with
  // both on_receive and on_pdu has two calls, of which the first counts the receptions.
  struct Receiver {
    void (*function)(void* context, const Transmission& transmission);
    void* context;
    std::uint64_t delivered;  // receptions through this call since the lists were built
    std::uint32_t node;
    bool counts;
  };

  Kernel& kernel() {  // inline: every queued frame asks it for the time
    if (kernel_ == nullptr) [[unlikely]]
      throw_unbound();
    return *kernel_;
  }
  [[noreturn]] void throw_unbound() const;
  IdInfo& info(CanId id) { return ids_[info_index(id)]; }
  std::uint32_t info_index(CanId id) {
    const std::uint32_t found = id_index_.find(id);
    return found != detail::IdIndex::none ? found : add_id(id);
  }
  std::uint32_t add_id(CanId id);
  void count_drop(CanId id);

  // MAC bookkeeping and arbitration (can_bus.cpp)
  void queue_changed(NetworkInterface& device);
  // queue_changed() for a protocol-layer device whose new frame went to the queue's front.
  void queued_at_front(NetworkInterface& device);
  void wants_fetch(NetworkInterface& device);
  static QueuedFrame* best_frame(NetworkInterface& device) noexcept;
  // `winner`: the device is the one that just won (its entry is the arbitration's top).
  void offer(NetworkInterface& device, QueuedFrame* frame, bool winner = false) noexcept;
  void refresh_candidate(NetworkInterface& device) noexcept;
  void replace_candidate(NetworkInterface& device, QueuedFrame* front) noexcept;
  void schedule_arbitration();
  void on_arbitration();
  void fetch_from_drivers();
  bool take_winner(Transmission& out);
  bool begin_frame();  // the winner goes on the wire; false if nobody is waiting
  void start_frame();
  void schedule_frame_end();
  void on_frame_end();
  bool end_frame();   // true if the next frame went on the wire at once
  void run_frames();  // ends the frame on the wire and the ones after it, in place or by event
  FrameBits bits_of(const CanFrame& frame) const noexcept;  // with the bus's stuffing mode
  Duration duration_of(const FrameBits& bits) const noexcept;

  // The end of a frame: statistics, trace, observers, receivers, sender (frame_end.cpp)
  void complete(const Transmission& t);
  void resolve_receivers(IdInfo& info, CanId id);
  static void find_sender(const std::vector<Receiver>& receivers, IdInfo& info, std::uint32_t sender) noexcept;
  class Delivery;
  static void call(Receiver& receiver, const Transmission& transmission);
  void forget_receivers() noexcept;  // the lists are built again as identifiers are sent
  void fold_receptions() noexcept;
  std::uint64_t receptions(NodeIndex device) const noexcept;
  static void deliver_pdu(void* device, const Transmission& transmission);
  static void count_only(void* device, const Transmission& transmission);

  BusConfig config_;
  // Exact stuffing: the fastest counters of classical frames, called without the dispatch
  // of frame_bits(); null in the other modes.
  const detail::ClassicalCounters* exact_classical_ = nullptr;
  // Bit times in whole nanoseconds when the rate divides 10^9 (then a frame's duration is a
  // product, not a division); 0 otherwise.
  std::int64_t nominal_bit_ns_ = 0;
  std::int64_t data_bit_ns_ = 0;
  Kernel* kernel_ = nullptr;
  OwnerId owner_;
  std::uint64_t name_hash_ = 0;
  std::vector<std::unique_ptr<NetworkInterface>> devices_;
  detail::ArbitrationTree candidates_;  // every device whose MAC offers a frame
  std::vector<std::uint32_t> fetch_list_;
  bool busy_ = false;
  bool arbitration_scheduled_ = false;
  Transmission in_flight_;
  std::uint64_t arbitrations_ = 0;
  detail::IdIndex id_index_;
  std::vector<IdInfo> ids_;
  std::vector<Receiver> receivers_;
  bool delivering_ = false;        // receivers' callbacks are running: receivers_ stays as it is
  bool receivers_stale_ = false;  // a device attached during the delivery
  std::vector<std::uint64_t> received_;  // per device, receptions before the lists were last built
  std::vector<FrameHandler> observers_;
  std::uint64_t frames_ = 0;
  std::uint64_t dropped_ = 0;
  Duration busy_time_{0};
};

}  // namespace vecusim::bus
