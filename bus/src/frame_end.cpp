// What happens when a frame ends: statistics, the trace hash, the observers, every device
// that accepts it (detail/receiver_lists.hpp), then the sender's confirmation.
#include <algorithm>
#include <array>
#include <bit>
#include <cstddef>
#include <cstring>

#include "vecusim/bus/bus_statistics.hpp"
#include "vecusim/bus/medium.hpp"
#include "vecusim/bus/network_interface.hpp"

namespace vecusim::bus {
namespace {

// What the trace hash takes per frame: bus, sender, identifier and flags, DLC, payload,
// and the three times; 46 + length bytes. Every field is written with a constant size
// (the payload as 8 bytes for a classical frame, 64 for an FD frame, of which only the
// first `length` count), so the record is a few stores and no variable-length copy.
constexpr std::size_t trace_record_capacity = 46 + 64;

std::size_t trace_record_size(const Transmission& t) noexcept { return 46 + t.frame.length(); }

// remote | fd << 1 | brs << 2 | esi << 3 from the four flags at once: they are adjacent
// bytes of 0 or 1, and the multiplication moves each to its bit of the top byte without
// carries (every partial product lands on a bit of its own).
static_assert(offsetof(CanFrame, fd) == offsetof(CanFrame, remote) + 1 &&
              offsetof(CanFrame, brs) == offsetof(CanFrame, remote) + 2 &&
              offsetof(CanFrame, esi) == offsetof(CanFrame, remote) + 3);
std::uint8_t flag_bits(const CanFrame& f) noexcept {
  std::uint32_t bytes;
  std::memcpy(&bytes, &f.remote, sizeof bytes);
  if constexpr (std::endian::native == std::endian::big) bytes = __builtin_bswap32(bytes);
  const std::uint64_t spread = std::uint64_t{bytes} * ((1u << 24) | (1u << 17) | (1u << 10) | (1u << 3));
  return static_cast<std::uint8_t>((spread >> 24) & 0x0F);
}

void write_trace_record(const Transmission& t, std::uint64_t bus_hash, std::uint64_t sender_hash,
                        std::byte* p) noexcept {
  const CanFrame& f = t.frame;
  const std::uint32_t id = f.id.value | (f.id.extended ? 0x8000'0000u : 0u);
  const std::uint8_t flags = flag_bits(f);
  const std::int64_t times[3] = {t.queued.time_since_epoch().count(), t.arbitration_start.time_since_epoch().count(),
                                 t.end.time_since_epoch().count()};
  std::memcpy(p, &bus_hash, 8);
  std::memcpy(p + 8, &sender_hash, 8);
  std::memcpy(p + 16, times, sizeof times);
  std::memcpy(p + 40, &id, 4);
  std::memcpy(p + 44, &flags, 1);
  std::memcpy(p + 45, &f.dlc, 1);
  // A classical frame has at most 8 bytes: one store instead of the copy of all 64.
  if (f.fd)
    std::memcpy(p + 46, f.data.data(), 64);
  else
    std::memcpy(p + 46, f.data.data(), 8);
}

}  // namespace

void Medium::complete(const Transmission& t, const std::uint8_t* excluded) {
  // The identifier's slot is looked up once, for its statistics and its receivers.
  const std::uint32_t id_slot = statistics_->slot(t.frame.id);
  statistics_->count_frame(id_slot, t);
  NetworkInterface& sender = *nodes_[t.sender.value];
  kernel_->trace().add_written<trace_record_capacity>(
      TraceHash::Tag::can_frame, trace_record_size(t),
      [&](std::byte* out) { write_trace_record(t, name_hash_, sender_hashes_[t.sender.value], out); });
  for (const FrameHandler& o : observers_) o(t);
  if (excluded == nullptr) [[likely]]
    receivers_.deliver(id_slot, t, nodes_);
  else
    receivers_.deliver_unless(id_slot, t, nodes_, [excluded](std::uint32_t node) { return excluded[node] != 0; });
  sender.controller().confirmed();
  if (const FrameHandler& confirm = sender.options().on_confirm) confirm(t);
}

}  // namespace vecusim::bus
