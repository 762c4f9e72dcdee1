// The wire of one bus: it arbitrates among the nodes' controllers and carries the winner's
// frame, to the bit, then delivers it. One per bus; the nodes (network_interface.hpp) are
// connected to it in attach order, which is also the order of deliveries and of ties.
//
// Timing "exact":
//  - A controller whose candidate frame changes enters it in the arbitration (offer()) and
//    asks for one (request_arbitration()). If the medium is idle, an arbitration is
//    scheduled at the same instant in Phase::arbitration, so everything queued at that
//    instant by any device (Phase::ecu and earlier) competes, whatever the call order.
//  - Arbitration: every controller with a candidate takes part; the lowest arbitration key
//    wins (arbitration.hpp), ties in attach order; the losers keep their frames for the next
//    one. The winner's frame takes bits_of() bit times, intermission included.
//  - At the end of the frame, in Phase::bus: BusStatistics counts it, it goes into the trace
//    hash and to the observers, every other device whose filters accept it receives it, the
//    sender's controller gets its confirmation, and the medium is idle again: if frames wait,
//    the next arbitration runs at this instant (in Phase::arbitration, so that devices
//    reacting in Phase::ecu to what they just received compete too; at once, without an
//    event, when nothing else is pending at this instant and no driver-layer device has to
//    be asked).
//  - An idle medium schedules nothing and costs nothing.
// Timing "ideal": no bus time. Everything queued at an instant is delivered in the
// arbitration phase of that instant, one frame after another in arbitration order; frames
// queued by receivers during that burst join it.
//
// Errors (bus/README.md, "Error handling"): with a DisturbanceSource installed, a node that
// might not be acknowledged (fewer than two nodes, or nodes off the bus or bus-off), or
// single-shot controllers, every frame goes through check_frame() at its SOF: it may end in
// an error frame at its exact time (error_frame.hpp), after which the nodes' fault
// confinement is updated, the error observers and the trace hash see it, and the sender
// retransmits. Without any of these, nothing of it runs: one test per frame.
//
// Costs per frame: arbitration O(log n) in the nodes (a winner tree, updated only when a
// controller's candidate changes), delivery linear in the devices that accept the
// identifier (detail/receiver_lists.hpp), no allocation in steady state, no string lookup,
// no virtual call (callbacks are function pointers).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "vecusim/bus/arbitration.hpp"
#include "vecusim/bus/bit_timing.hpp"
#include "vecusim/bus/bus_config.hpp"
#include "vecusim/bus/bus_error.hpp"
#include "vecusim/bus/detail/arbitration_tree.hpp"
#include "vecusim/bus/detail/receiver_lists.hpp"
#include "vecusim/bus/device.hpp"
#include "vecusim/bus/disturbance.hpp"
#include "vecusim/kernel.hpp"

namespace vecusim::bus {
namespace detail {
struct ClassicalCounters;
struct MediumErrors;
}  // namespace detail

class BusStatistics;
class NetworkInterface;

class Medium {
 public:
  /// Throws vecusim::Error (bad_value) for a bit rate of 0 or a data bit rate on a
  /// classical bus. `statistics` counts every frame that ends.
  Medium(BusConfig config, BusStatistics& statistics);
  ~Medium();
  Medium(const Medium&) = delete;
  Medium& operator=(const Medium&) = delete;

  const BusConfig& config() const noexcept { return config_; }
  const std::string& name() const noexcept { return config_.name; }

  /// The kernel the medium schedules on (events attributed to an owner named like the bus).
  /// Once, before the first frame is queued.
  void bind(Kernel& kernel);
  bool bound() const noexcept { return kernel_ != nullptr; }
  /// Throws vecusim::Error (bad_value) when not bound. Inline: every queued frame asks it
  /// for the time.
  Kernel& kernel() {
    if (kernel_ == nullptr) [[unlikely]]
      throw_unbound();
    return *kernel_;
  }

  /// A node joins, with the next index (CanBus::attach). A node that joins while a frame
  /// is being delivered receives from the next frame on.
  void connect(NetworkInterface& node);

  /// Called for every frame that ends, before receivers and sender (frame logs, traces).
  void add_observer(FrameHandler observer) { observers_.push_back(observer); }
  /// Called for every error frame, at its end, before the nodes hear of state changes.
  void add_error_observer(ErrorHandler observer) { error_observers_.push_back(observer); }

  /// A drop by a full transmit queue, at `t`: the first max_recorded_drops are kept with
  /// their times (BusStatistics counts them all).
  struct Drop {
    TimePoint at;
    CanId id;
  };
  static constexpr std::size_t max_recorded_drops = 100;
  void record_drop(TimePoint t, CanId id) {
    if (drops_.size() < max_recorded_drops) drops_.push_back({t, id});
  }
  const std::vector<Drop>& drops() const noexcept { return drops_; }

  // ---- error handling (error_handling.cpp) ----
  /// Asked at the SOF of every frame from now on (exact timing only).
  void set_disturbance(DisturbanceSource source);
  /// The node leaves the bus (it neither sends, receives nor acknowledges) or comes back.
  void set_off_bus(NodeIndex node, bool off);
  /// The medium is cut (a fault): every node is alone on it, so every frame gets an ACK
  /// error and reaches no receiver; or it is whole again.
  void set_disconnected(bool disconnected);
  /// The medium is stuck dominant (a fault) from now, or recessive again (see bus/README.md,
  /// "Error handling": every node detects an error and counts rule f every 8 bits).
  void set_stuck_dominant(bool stuck);
  /// See NetworkInterface::request_recovery().
  void request_recovery(NodeIndex node);
  /// Errors so far (all zero while no frame could fail).
  const BusErrorCounts& error_counts() const noexcept;

  /// A frame's bits on the wire with this bus's stuffing mode, and how long they take.
  FrameBits bits_of(const CanFrame& frame) const noexcept;
  Duration duration_of(const FrameBits& bits) const noexcept;

  /// Arbitrations held so far (every frame that went on the wire won one).
  std::uint64_t arbitrations() const noexcept { return arbitrations_; }
  /// Frames the node received (its acceptance filters took them), since it connected.
  std::uint64_t receptions(NodeIndex node) const noexcept { return receivers_.receptions(node); }

  // ---- what the nodes' controllers call (can_controller.hpp) ----
  /// The node's candidate for the next arbitration is now a frame with `key`.
  void offer(NodeIndex node, ArbitrationKey key) noexcept { candidates_.set(node.value, key.value); }
  /// The node has no candidate any more.
  void withdraw(NodeIndex node) noexcept { candidates_.remove(node.value); }
  /// offer() and withdraw() for the node that just won (a shorter walk of the tree).
  void offer_after_win(ArbitrationKey key) noexcept { candidates_.set_top(key.value); }
  void withdraw_after_win() noexcept { candidates_.remove_top(); }
  /// Something changed that an arbitration should see: one is held at this instant unless
  /// a frame is on the wire (then at its end) or one is due already.
  void request_arbitration() {
    if (!busy_ && !arbitration_scheduled_) schedule_arbitration();
  }
  /// Driver layer: ask the node's FrameSource at the next arbitration (the node sees to it
  /// that it is on the list once).
  void request_fetch(NodeIndex node) { fetch_list_.push_back(node.value); }

 private:
  [[noreturn]] void throw_unbound() const;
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
  // statistics, trace, observers, receivers (but those `excluded`, if given), sender (frame_end.cpp)
  void complete(const Transmission& t, const std::uint8_t* excluded = nullptr);
  // Error handling (error_handling.cpp)
  detail::MediumErrors& errors();
  void update_checks() noexcept;
  void check_frame();
  void finish_checked_frame();
  void finish_error_frame();
  void finish_good_frame();
  void publish(const BusError& error);  // counted, into the trace hash, to the error observers
  void change_state(std::uint32_t node, ErrorState before, ErrorState state);
  void suspend(std::uint32_t node);
  void on_suspend_end();
  void count_recovery_until(TimePoint sof);
  void schedule_recovery();
  void on_recovery_due();
  void on_delayed_delivery();
  void stick(bool frame_on_wire);  // the medium goes dominant now
  void process_stuck_until(TimePoint t);
  void schedule_stuck_tick();
  void on_stuck_tick();
  void on_stuck_over();

  BusConfig config_;
  BusStatistics* statistics_;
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
  std::vector<NetworkInterface*> nodes_;      // by index
  std::vector<std::uint64_t> sender_hashes_;  // by node: its name in the trace hash
  detail::ArbitrationTree candidates_;        // every node whose controller offers a frame
  std::vector<std::uint32_t> fetch_list_;
  bool busy_ = false;
  bool arbitration_scheduled_ = false;
  Transmission in_flight_;
  EventId frame_end_event_;  // the in-flight frame's end (a medium stuck dominant cancels it)
  std::uint64_t arbitrations_ = 0;
  detail::ReceiverLists receivers_;
  std::vector<FrameHandler> observers_;
  // Error handling: made when first needed; `checks_` says that frames go through
  // check_frame(), `checked_` that the frame on the wire did.
  std::unique_ptr<detail::MediumErrors> errors_;
  bool checks_ = false;
  bool checked_ = false;
  bool stuck_ = false;  // stuck dominant (stuck_dominant.cpp)
  DisturbanceSource disturbance_;
  std::vector<ErrorHandler> error_observers_;
  std::vector<Drop> drops_;  // last: out of the way of the members every frame touches
};

}  // namespace vecusim::bus
