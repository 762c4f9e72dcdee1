// One device's access to a bus: its transmit queue and its CAN controller, behind the calls
// of the three layers (device.hpp). Made by CanBus::attach(); the reference stays valid as
// long as the bus.
//
// Queueing a frame: the interface checks it (layer, validity on this bus), counts its bits
// on the wire (with the bus's stuffing mode, so that its length is known when it wins),
// pushes it into the queue and tells the controller when the queue's front changed. What a
// full queue drops or an overwrite-mode queue replaces is counted in BusStatistics and goes
// into the trace hash.
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "vecusim/bus/arbitration.hpp"
#include "vecusim/bus/can_controller.hpp"
#include "vecusim/bus/can_frame.hpp"
#include "vecusim/bus/device.hpp"
#include "vecusim/bus/transmit_queue.hpp"

namespace vecusim::bus {

class BusStatistics;
class CanBus;
class Medium;

class NetworkInterface {
 public:
  /// Node `index` of `bus`, on its medium, counted in its statistics (CanBus::attach()).
  NetworkInterface(CanBus& bus, Medium& medium, BusStatistics& statistics, std::string name, NodeIndex index,
                   DeviceOptions options);
  NetworkInterface(const NetworkInterface&) = delete;
  NetworkInterface& operator=(const NetworkInterface&) = delete;

  const std::string& name() const noexcept { return name_; }
  NodeIndex index() const noexcept { return index_; }
  Layer layer() const noexcept { return options_.layer; }
  const DeviceOptions& options() const noexcept { return options_; }
  CanBus& bus() noexcept { return *bus_; }

  /// Protocol layer: queues a complete frame. Throws vecusim::Error (bad_value) for an
  /// invalid frame, an FD frame on a classical bus, or a device of another layer.
  /// `user` is the sender's tag of the frame: it comes back in the Transmission, to every
  /// receiver and in the confirmation; `removed_user` receives the tag of a frame the queue
  /// let go of unsent (this one when dropped, an older one dropped or replaced), else 0.
  TransmitQueue::Push add(const CanFrame& frame, std::uint64_t user = 0, std::uint64_t* removed_user = nullptr);

  /// add() without its checks, for a device that sends the same frames again and again
  /// (TrafficGenerator): the caller has checked once that this is a protocol-layer device
  /// and that the frame is valid on this bus (validate(frame, bus().config().fd)); `key` is
  /// arbitration_key(frame). The payload may change between calls, nothing else.
  TransmitQueue::Push add_unchecked(const CanFrame& frame, ArbitrationKey key);

  /// Functional layer: queues `payload` as a frame with identifier `id`, in the format of
  /// DeviceOptions (fd, brs). An FD payload whose length has no DLC is padded with zeros to
  /// the next length that has one; a classical payload must be at most 8 bytes.
  TransmitQueue::Push transmit_pdu(std::span<const std::uint8_t> payload, CanId id);

  /// Driver layer: the device has frames; its controller asks its FrameSource at the next
  /// arbitration (and again after each confirmation) until the source returns false.
  void request_transmission();

  /// Whether the device's acceptance filters take frames with identifier `id`.
  bool accepts(CanId id) const noexcept;

  /// The controller's error state and counters (fault_confinement.hpp).
  ErrorState error_state() const noexcept { return controller_.confinement().state(); }
  int transmit_error_count() const noexcept { return controller_.confinement().transmit_error_count(); }
  int receive_error_count() const noexcept { return controller_.confinement().receive_error_count(); }
  /// Bus-off with BusOffRecovery::on_request: the controller may start its recovery (the
  /// 128 sequences of 11 recessive bits count from now). No effect otherwise.
  void request_recovery();

  const TransmitQueue& queue() const noexcept { return queue_; }
  /// The MAC. The medium drives it; a device has no reason to call it.
  CanController& controller() noexcept { return controller_; }
  const CanController& controller() const noexcept { return controller_; }
  std::uint64_t frames_sent() const noexcept { return controller_.frames_sent(); }
  std::uint64_t frames_received() const noexcept;

 private:
  TransmitQueue::Push enqueue(const CanFrame& frame, std::uint64_t user = 0, std::uint64_t* removed_user = nullptr);
  // What a push straight into the queue at `position` means for the controller.
  TransmitQueue::Push queued_directly(std::uint32_t position);
  void count_drop(CanId id);

  CanBus* bus_;
  Medium* medium_;
  BusStatistics* statistics_;
  std::string name_;
  NodeIndex index_;
  DeviceOptions options_;
  TransmitQueue queue_;
  CanController controller_;
};

}  // namespace vecusim::bus
