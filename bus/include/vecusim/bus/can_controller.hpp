// The CAN controller of one node (its MAC): which frame it offers at the next arbitration,
// how many arbitrations each frame took part in, what it has sent.
//
// Its candidate is the front of the node's transmit queue (functional and protocol layer),
// or, driver layer, the frame in its single transmit buffer: when that buffer is empty at an
// arbitration, the controller asks the device's FrameSource for one frame, keeps it until
// it wins and asks again after each confirmation, until the source has none. Whenever the
// candidate changes, the controller tells the medium (Medium::offer / withdraw), which keeps
// every node's candidate in its arbitration tree.
//
// Who calls what: the node's NetworkInterface after it queued a frame (queue_changed,
// queued_at_front) or when the device has frames for the driver layer (request_fetch); the
// medium when the node wins (transmit), when it asks the driver layer's source (ask_source,
// load_buffer) and when the frame ended (confirmed).
//
// Error handling (bus/README.md, "Error handling"): the controller keeps the node's fault
// confinement (fault_confinement.hpp), which the medium drives. A frame destroyed by an error
// comes back (retransmit()) and is offered again, ahead of the queue when its priority says
// so; a single-shot controller drops it instead. While the node is bus-off, suspends
// transmission or is off the bus (a fault), it offers nothing (hold()); the frames wait.
#pragma once

#include <cstdint>

#include "vecusim/bus/device.hpp"
#include "vecusim/bus/medium.hpp"
#include "vecusim/bus/transmit_queue.hpp"

namespace vecusim::bus {

class CanController {
 public:
  /// The controller of node `index` on `medium`, sending from `queue` (functional and
  /// protocol layer) or from `source` (driver layer).
  CanController(Medium& medium, NodeIndex index, Layer layer, TransmitQueue& queue, FrameSource source,
                MessageSelector selector, bool single_shot = false,
                BusOffRecovery recovery = BusOffRecovery::automatic) noexcept;
  CanController(const CanController&) = delete;
  CanController& operator=(const CanController&) = delete;

  NodeIndex index() const noexcept { return index_; }
  /// The frame it offers at the next arbitration, or null.
  const QueuedFrame* candidate() const noexcept { return candidate_; }
  std::uint64_t frames_sent() const noexcept { return sent_; }

  // ---- from the node's NetworkInterface ----
  /// The transmit queue changed in any way (its front may be another frame).
  void queue_changed();
  /// A frame went to the front of the transmit queue.
  void queued_at_front();
  /// Driver layer: the device has frames; the source is asked at the next arbitration.
  void request_fetch();

  // ---- from the medium ----
  /// The candidate won the arbitration, the `arbitrations`-th of the bus: fills in the
  /// frame, its queueing time, attempts, tag and bits; the frame leaves the queue or the
  /// buffer, and the next one (if any) becomes the candidate.
  void transmit(Transmission& out, std::uint64_t arbitrations) noexcept;
  /// Driver layer, at an arbitration: takes the controller off the medium's fetch list and
  /// asks the source for a frame if the transmit buffer is empty and the source may have
  /// one; `queued` is preset to now, `user` to 0. False: nothing to load.
  bool ask_source(CanFrame& frame, TimePoint& queued, std::uint64_t& user);
  /// The frame from ask_source(), checked by the medium, into the transmit buffer.
  void load_buffer(const CanFrame& frame, TimePoint queued, std::uint64_t user, FrameBits bits) noexcept;
  /// The frame it sent ended: counted, and a driver-layer source is asked for the next.
  void confirmed();

  // ---- error handling, from the medium ----
  FaultConfinement& confinement() noexcept { return confinement_; }
  const FaultConfinement& confinement() const noexcept { return confinement_; }
  bool single_shot() const noexcept { return single_shot_; }
  /// The frame it sent was destroyed: offered again (`t` as it went on the wire, attempts
  /// included), or dropped by a single-shot controller (then false).
  bool retransmit(const Transmission& t) noexcept;
  /// Single shot: the candidate lost an arbitration and is dropped.
  void drop_candidate() noexcept;
  /// Why the controller offers nothing for now; reasons add up.
  enum Hold : std::uint8_t { bus_off = 1, suspended = 2, off_bus = 4 };
  void hold(Hold reason) noexcept;
  void release(Hold reason);
  bool held(Hold reason) const noexcept { return (hold_ & reason) != 0; }
  /// Frames dropped unsent by single shot.
  std::uint64_t frames_abandoned() const noexcept { return abandoned_; }

 private:
  QueuedFrame* best_frame() noexcept {
    if (special_ != 0) [[unlikely]]
      return special_frame();
    if (driver_) return buffer_full_ ? &buffer_ : nullptr;
    return queue_->empty() ? nullptr : &queue_->front();
  }
  QueuedFrame* special_frame() noexcept;  // held, or a frame to retransmit
  void update_special() noexcept { special_ = static_cast<std::uint8_t>(hold_ | (retry_full_ ? 0x80 : 0)); }
  // `after_win`: this node just won (its entry is the arbitration tree's top).
  void offer(QueuedFrame* frame, bool after_win = false) noexcept;
  void refresh_candidate() noexcept;
  void replace_candidate(QueuedFrame* front) noexcept;

  Medium* medium_;
  TransmitQueue* queue_;
  NodeIndex index_;
  bool driver_;
  // Transmit state
  QueuedFrame* candidate_ = nullptr;  // the frame offered at the next arbitration
  QueuedFrame buffer_;                // driver layer: the single transmit buffer
  bool buffer_full_ = false;
  bool wants_fetch_ = false;  // driver layer: ask the source at the next arbitration
  bool in_fetch_list_ = false;
  FrameSource source_;
  MessageSelector selector_;
  std::uint64_t sent_ = 0;
  // Error handling
  std::uint8_t special_ = 0;  // hold_ | retry_full_: the one test of best_frame()
  std::uint8_t hold_ = 0;
  bool retry_full_ = false;  // functional and protocol layer: retry_ holds a destroyed frame
  bool single_shot_ = false;
  QueuedFrame retry_;
  std::uint64_t abandoned_ = 0;
  FaultConfinement confinement_;
};

}  // namespace vecusim::bus
