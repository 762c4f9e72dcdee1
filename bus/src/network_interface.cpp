// A device's side of the bus: queueing frames at the three layers. The checks that fail
// throw from functions of their own (cold), so that the path of a valid frame stays short.
#include <algorithm>

#include <fmt/format.h>

#include "vecusim/bus/bus_statistics.hpp"
#include "vecusim/bus/medium.hpp"
#include "vecusim/bus/network_interface.hpp"
#include "vecusim/error.hpp"

namespace vecusim::bus {
namespace {

[[noreturn, gnu::cold, gnu::noinline]] void throw_wrong_layer(const Medium& bus, const std::string& device, Layer layer,
                                                              const char* call) {
  const char* why = "";
  if (std::string_view(call) == "add()")
    why = layer == Layer::driver ? " (a driver-layer device offers frames through its FrameSource)"
                                 : " (a functional-layer device sends with transmit_pdu())";
  const char* meant = std::string_view(call) == "add()"            ? "protocol-layer"
                      : std::string_view(call) == "transmit_pdu()" ? "functional-layer"
                                                                   : "driver-layer";
  throw Error(errc::bad_value,
              fmt::format("bus '{}', device '{}': {} is for {} devices{}", bus.name(), device, call, meant, why));
}

[[noreturn, gnu::cold, gnu::noinline]] void throw_invalid(const Medium& bus, const std::string& device,
                                                          const CanFrame& f, const std::string& why) {
  throw Error(errc::bad_value,
              fmt::format("bus '{}', device '{}': invalid CAN frame {}: {}", bus.name(), device, to_string(f), why));
}

[[noreturn, gnu::cold, gnu::noinline]] void throw_pdu_length(const Medium& bus, const std::string& device, bool fd,
                                                             std::size_t length) {
  throw Error(errc::bad_value,
              fd ? fmt::format("bus '{}', device '{}': a CAN FD PDU carries at most 64 bytes, not {}", bus.name(),
                               device, length)
                 : fmt::format("bus '{}', device '{}': a classical CAN PDU carries at most 8 bytes, not {}", bus.name(),
                               device, length));
}

}  // namespace

NetworkInterface::NetworkInterface(CanBus& bus, Medium& medium, BusStatistics& statistics, std::string name,
                                   NodeIndex index, DeviceOptions options)
    : bus_(&bus),
      medium_(&medium),
      statistics_(&statistics),
      name_(std::move(name)),
      index_(index),
      options_(std::move(options)),
      queue_(options_.layer == Layer::driver ? QueueConfig{QueueOrder::priority, 1, OverflowPolicy::error}
                                             : options_.queue),
      controller_(medium, index, options_.layer, queue_, options_.source, options_.selector, options_.single_shot,
                  options_.recovery) {}

bool NetworkInterface::accepts(CanId id) const noexcept {
  if (options_.filters.empty()) return true;
  return std::any_of(options_.filters.begin(), options_.filters.end(),
                     [&](const AcceptanceFilter& f) { return f.matches(id); });
}

// Behind the front, the frame the controller offers is still the same one: only a new
// front changes the candidate (and the frame before it keeps the arbitrations it was in).
[[gnu::always_inline]] inline TransmitQueue::Push NetworkInterface::queued_directly(std::uint32_t position) {
  if (position == 0) controller_.queued_at_front();
  return TransmitQueue::Push::queued;
}

// Inlined into each entry point: it is the whole of their common path.
[[gnu::always_inline]] inline TransmitQueue::Push NetworkInterface::enqueue(const CanFrame& frame, std::uint64_t user,
                                                                            std::uint64_t* removed_user) {
  // The frame's length on the wire now, while frames are queued, rather than when it wins:
  // there it would hold up the end of the frame and everything that waits for it.
  const FrameBits bits = medium_->bits_of(frame);
  if (queue_.takes_directly()) [[likely]] {
    if (removed_user != nullptr) *removed_user = 0;
    return queued_directly(queue_.push_directly(frame, medium_->kernel().now(), user, bits));
  }
  CanId dropped;
  const auto result = queue_.push(frame, medium_->kernel().now(), user, &dropped, removed_user, bits);
  if (result != TransmitQueue::Push::queued) [[unlikely]] {
    if (result == TransmitQueue::Push::dropped_newest || result == TransmitQueue::Push::dropped_oldest)
      count_drop(dropped);
    if (result == TransmitQueue::Push::replaced) statistics_->count_overwritten(frame.id);
    if (result == TransmitQueue::Push::dropped_newest) return result;
  }
  controller_.queue_changed();
  return result;
}

// A drop is observable: it goes into the trace hash as well as into the statistics.
void NetworkInterface::count_drop(CanId id) {
  statistics_->count_drop(id);
  Kernel& kernel = medium_->kernel();
  medium_->record_drop(kernel.now(), id);
  kernel.trace().record(kernel.now(), medium_->name(), "frame dropped: transmit queue full");
}

TransmitQueue::Push NetworkInterface::add_unchecked(const CanFrame& frame, ArbitrationKey key) {
  if (queue_.takes_directly()) [[likely]]
    return queued_directly(queue_.push_directly(frame, key, medium_->kernel().now(), medium_->bits_of(frame)));
  return enqueue(frame);
}

TransmitQueue::Push NetworkInterface::add(const CanFrame& frame, std::uint64_t user, std::uint64_t* removed_user) {
  if (options_.layer != Layer::protocol) throw_wrong_layer(*medium_, name_, options_.layer, "add()");
  if (!is_valid(frame, medium_->config().fd))
    if (auto why = validate(frame, medium_->config().fd)) throw_invalid(*medium_, name_, frame, *why);
  return enqueue(frame, user, removed_user);
}

TransmitQueue::Push NetworkInterface::transmit_pdu(std::span<const std::uint8_t> payload, CanId id) {
  if (options_.layer != Layer::functional) throw_wrong_layer(*medium_, name_, options_.layer, "transmit_pdu()");
  CanFrame f;
  f.id = id;
  f.fd = options_.fd;
  f.brs = options_.fd && options_.brs;
  std::size_t length = payload.size();
  if (f.fd) {
    const auto padded = fd_padded_length(length);
    if (!padded) throw_pdu_length(*medium_, name_, true, length);
    length = *padded;
  } else if (length > 8) {
    throw_pdu_length(*medium_, name_, false, length);
  }
  f.dlc = *length_to_dlc(length, f.fd);
  std::copy(payload.begin(), payload.end(), f.data.begin());
  // The checks of add(), without its layer check.
  if (!is_valid(f, medium_->config().fd))
    if (auto why = validate(f, medium_->config().fd)) throw_invalid(*medium_, name_, f, *why);
  return enqueue(f);
}

std::uint64_t NetworkInterface::frames_received() const noexcept { return medium_->receptions(index_); }

void NetworkInterface::request_transmission() {
  if (options_.layer != Layer::driver) throw_wrong_layer(*medium_, name_, options_.layer, "request_transmission()");
  controller_.request_fetch();
}

void NetworkInterface::request_recovery() { medium_->request_recovery(index_); }

}  // namespace vecusim::bus
