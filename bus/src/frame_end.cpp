// What happens when a frame ends: statistics of its identifier, the trace hash, the
// observers, every device that accepts it, then the sender's confirmation.
//
// Delivery goes through one flat list of calls per identifier (worked out when the
// identifier is first sent, and again after a device attached). The sender's own calls are
// skipped as a range found once per change of sender, so that the loop over receivers has
// no test at all (a device attached meanwhile changes the lists only after the loop);
// receptions are counted in the calls themselves (one increment next to the pointer that
// is loaded anyway) and added up per device only when asked.
#include <algorithm>
#include <array>
#include <bit>
#include <cstddef>
#include <cstring>

#include "vecusim/bus/can_bus.hpp"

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

void write_trace_record(const Transmission& t, std::uint64_t bus_hash, std::uint64_t sender_hash, std::byte* p) noexcept {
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

// While a frame is being delivered; a callback that throws ends it too.
class CanBus::Delivery {
 public:
  explicit Delivery(CanBus& bus) noexcept : bus_(bus) { bus_.delivering_ = true; }
  ~Delivery() {
    bus_.delivering_ = false;
    if (bus_.receivers_stale_) bus_.forget_receivers();
  }
  Delivery(const Delivery&) = delete;
  Delivery& operator=(const Delivery&) = delete;

 private:
  CanBus& bus_;
};

void CanBus::call(Receiver& r, const Transmission& t) {
  ++r.delivered;
  r.function(r.context, t);
}

void CanBus::deliver_pdu(void* device, const Transmission& t) {
  const PduHandler& h = static_cast<NetworkInterface*>(device)->options_.on_pdu;
  h.function(h.context, t.frame.id, t.frame.payload(), t.end);
}

void CanBus::count_only(void*, const Transmission&) {}

void CanBus::resolve_receivers(IdInfo& i, CanId id) {
  i.receivers_begin = static_cast<std::uint32_t>(receivers_.size());
  for (const auto& d : devices_) {
    if (!d->accepts(id)) continue;
    const DeviceOptions& o = d->options_;
    bool counts = true;
    if (o.on_receive) {
      receivers_.push_back({o.on_receive.function, o.on_receive.context, 0, d->index_.value, counts});
      counts = false;
    }
    // A PDU handler is reached through the device, which is where it lives.
    if (o.on_pdu) {
      receivers_.push_back({&CanBus::deliver_pdu, d.get(), 0, d->index_.value, counts});
      counts = false;
    }
    // A device without callbacks still counts what it receives.
    if (counts) receivers_.push_back({&CanBus::count_only, nullptr, 0, d->index_.value, true});
  }
  i.receivers_count = static_cast<std::uint32_t>(receivers_.size()) - i.receivers_begin;
  i.sender = UINT32_MAX;
  i.receivers_known = true;
}

void CanBus::find_sender(const std::vector<Receiver>& receivers, IdInfo& i, std::uint32_t sender) noexcept {
  // The calls are in attach order, so the sender's (none, one or two) are adjacent.
  const std::uint32_t begin = i.receivers_begin;
  const std::uint32_t end = begin + i.receivers_count;
  std::uint32_t k = begin;
  while (k < end && receivers[k].node < sender) ++k;
  i.sender_begin = k;
  while (k < end && receivers[k].node == sender) ++k;
  i.sender_end = k;
  i.sender = sender;
}

void CanBus::forget_receivers() noexcept {
  fold_receptions();
  for (IdInfo& i : ids_) i.receivers_known = false;
  receivers_.clear();
  receivers_stale_ = false;
}

void CanBus::fold_receptions() noexcept {
  for (const Receiver& r : receivers_)
    if (r.counts) received_[r.node] += r.delivered;
}

std::uint64_t CanBus::receptions(NodeIndex device) const noexcept {
  std::uint64_t n = received_[device.value];
  for (const Receiver& r : receivers_)
    if (r.counts && r.node == device.value) n += r.delivered;
  return n;
}

void CanBus::complete(const Transmission& t) {
  ++frames_;
  // By index: a callback below may add identifiers, which may move ids_.
  const std::uint32_t id_slot = info_index(t.frame.id);
  {
    IdStatistics& s = ids_[id_slot].stats;
    const Duration response = t.end - t.queued;
    ++s.frames;
    s.min_response = std::min(s.min_response, response);
    s.max_response = std::max(s.max_response, response);
    s.response_sum_ns += response.count();
    s.max_queueing = std::max(s.max_queueing, t.arbitration_start - t.queued);
  }

  NetworkInterface& sender = *devices_[t.sender.value];
  kernel_->trace().add_written<trace_record_capacity>(
      TraceHash::Tag::can_frame, trace_record_size(t),
      [&](std::byte* out) { write_trace_record(t, name_hash_, sender.name_hash_, out); });
  for (const FrameHandler& o : observers_) o(t);

  IdInfo& info = ids_[id_slot];
  if (!info.receivers_known) resolve_receivers(info, t.frame.id);
  if (info.receivers_count != 0) {
    if (info.sender != t.sender.value) find_sender(receivers_, info, t.sender.value);
    // Two runs of calls: before the sender's and after them. The bounds are copied: a
    // callback may add identifiers (moving ids_). A device that attaches meanwhile leaves
    // the lists as they are until the delivery is over (see attach()).
    const std::uint32_t begin = info.receivers_begin;
    const std::uint32_t sender_begin = info.sender_begin;
    const std::uint32_t sender_end = info.sender_end;
    const std::uint32_t end = info.receivers_begin + info.receivers_count;
    const Delivery delivery(*this);
    // Nothing moves receivers_ until the delivery is over: the calls are walked by pointer,
    // not looked up in the vector again after every call.
    Receiver* const calls = receivers_.data();
    for (Receiver* r = calls + begin; r != calls + sender_begin; ++r) call(*r, t);
    for (Receiver* r = calls + sender_end; r != calls + end; ++r) call(*r, t);
  }
  ++sender.sent_;
  if (sender.layer() == Layer::driver) {
    sender.wants_fetch_ = true;
    wants_fetch(sender);
  }
  if (sender.options_.on_confirm) sender.options_.on_confirm(t);
}

}  // namespace vecusim::bus
