// The bus's setup, statistics, MAC bookkeeping and arbitration. What happens when a frame
// ends is in frame_end.cpp, the device's side in network_interface.cpp.
#include "vecusim/bus/can_bus.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "classical_stuffing.hpp"
#include "name_hash.hpp"
#include "vecusim/error.hpp"

namespace vecusim::bus {

// ---- CanBus: setup ------------------------------------------------------------------------

CanBus::CanBus(BusConfig config)
    : config_(std::move(config)),
      exact_classical_(config_.stuffing == StuffingMode::exact ? &detail::classical_counters(detail::StuffWalk::fastest)
                                                               : nullptr),
      name_hash_(detail::name_hash(config_.name)) {
  if (config_.rates.nominal == 0) throw Error(errc::bad_value, fmt::format("bus '{}': bit rate 0", config_.name));
  if (!config_.fd && config_.rates.data != 0 && config_.rates.data != config_.rates.nominal)
    throw Error(errc::bad_value,
                fmt::format("bus '{}': a data bit rate needs a CAN FD bus (kind \"can-fd\")", config_.name));
  if (config_.fd && config_.rates.data != 0 && config_.rates.data < config_.rates.nominal)
    throw Error(errc::bad_value, fmt::format("bus '{}': data bit rate {} is below the nominal bit rate {}", config_.name,
                                             config_.rates.data, config_.rates.nominal));
  if (1'000'000'000 % config_.rates.nominal == 0) nominal_bit_ns_ = 1'000'000'000 / config_.rates.nominal;
  const std::uint32_t data = config_.rates.data_or_nominal();
  if (1'000'000'000 % data == 0) data_bit_ns_ = 1'000'000'000 / data;
}

CanBus::~CanBus() = default;

FrameBits CanBus::bits_of(const CanFrame& frame) const noexcept {
  // The common case without the dispatch of frame_bits() (same functions behind it).
  return exact_classical_ != nullptr && !frame.fd ? (*exact_classical_)(frame) : frame_bits(frame, config_.stuffing);
}

Duration CanBus::duration_of(const FrameBits& bits) const noexcept {
  if (nominal_bit_ns_ != 0 && (bits.data_phase == 0 || data_bit_ns_ != 0))
    return Duration{bits.nominal_phase() * nominal_bit_ns_ + bits.data_phase * data_bit_ns_};
  return frame_duration(bits, config_.rates);
}

void CanBus::bind(Kernel& kernel) {
  if (kernel_ == &kernel) return;
  if (kernel_ != nullptr) throw Error(errc::bad_value, fmt::format("bus '{}' is bound to a kernel already", name()));
  kernel_ = &kernel;
  owner_ = kernel.add_owner(config_.name);
}

void CanBus::throw_unbound() const {
  throw Error(errc::bad_value, fmt::format("bus '{}' is not bound to a kernel (CanBus::bind)", config_.name));
}

NetworkInterface& CanBus::attach(std::string device, DeviceOptions options) {
  if (find_device(device) != nullptr)
    throw Error(errc::bad_value, fmt::format("bus '{}': a device named '{}' is attached already", name(), device));
  if (options.layer == Layer::driver && !options.source)
    throw Error(errc::bad_value, fmt::format("bus '{}', device '{}': a driver-layer device needs a FrameSource", name(),
                                             device));
  if (options.fd && !config_.fd)
    throw Error(errc::bad_value, fmt::format("bus '{}', device '{}': CAN FD frames on a classical bus", name(), device));
  const NodeIndex index{static_cast<std::uint32_t>(devices_.size())};
  devices_.push_back(std::unique_ptr<NetworkInterface>(new NetworkInterface(*this, std::move(device), index,
                                                                             std::move(options))));
  candidates_.resize(static_cast<std::uint32_t>(devices_.size()));
  received_.push_back(0);
  fetch_list_.reserve(devices_.size());
  // Which devices receive an identifier is worked out again when it is next sent; during a
  // delivery, once it is over: the device joins after the frame being delivered.
  if (delivering_)
    receivers_stale_ = true;
  else
    forget_receivers();
  return *devices_.back();
}

NetworkInterface* CanBus::find_device(std::string_view device) noexcept {
  for (auto& d : devices_)
    if (d->name() == device) return d.get();
  return nullptr;
}

std::uint32_t CanBus::add_id(CanId id) {
  const std::uint32_t index = id_index_.insert(id);
  ids_.emplace_back();
  ids_.back().stats.id = id;
  return index;
}

std::vector<IdStatistics> CanBus::id_statistics() const {
  std::vector<IdStatistics> out;
  out.reserve(ids_.size());
  for (const IdInfo& i : ids_) out.push_back(i.stats);
  std::sort(out.begin(), out.end(), [](const IdStatistics& a, const IdStatistics& b) {
    return a.id.extended != b.id.extended ? !a.id.extended : a.id.value < b.id.value;
  });
  return out;
}

void CanBus::count_drop(CanId id) {
  ++dropped_;
  ++info(id).stats.dropped;
  kernel().trace().record(kernel().now(), config_.name, "frame dropped: transmit queue full");
}

// ---- MAC bookkeeping ----------------------------------------------------------------------

QueuedFrame* CanBus::best_frame(NetworkInterface& d) noexcept {
  if (d.layer() == Layer::driver) return d.mailbox_full_ ? &d.mailbox_ : nullptr;
  return d.queue_.empty() ? nullptr : &d.queue_.front();
}

[[gnu::always_inline]] inline void CanBus::offer(NetworkInterface& d, QueuedFrame* frame, bool winner) noexcept {
  d.candidate_ = frame;
  if (frame != nullptr) {
    frame->candidate = true;
    frame->joined = arbitrations_;
    if (winner)
      candidates_.set_top(frame->key.value);
    else
      candidates_.set(d.index_.value, frame->key.value);
  } else if (winner) {
    candidates_.remove_top();
  } else {
    candidates_.remove(d.index_.value);
  }
}

void CanBus::refresh_candidate(NetworkInterface& d) noexcept {
  QueuedFrame* front = best_frame(d);
  // The same frame is still offered (a frame was queued behind it): nothing to do. A slot
  // that was freed and reused does not hold the same frame: its `candidate` flag was cleared.
  if (front == d.candidate_ && (front == nullptr || front->candidate)) return;
  replace_candidate(d, front);
}

[[gnu::always_inline]] inline void CanBus::replace_candidate(NetworkInterface& d, QueuedFrame* front) noexcept {
  QueuedFrame* old = d.candidate_;
  // A frame pushed back by a better one keeps the arbitrations it took part in.
  if (old != nullptr && old != front && old->candidate && old->ticket != 0) {
    old->attempts += static_cast<std::uint32_t>(arbitrations_ - old->joined);
    old->candidate = false;
  }
  offer(d, front);
}

void CanBus::queue_changed(NetworkInterface& d) {
  refresh_candidate(d);
  if (!busy_ && !arbitration_scheduled_) schedule_arbitration();
}

void CanBus::queued_at_front(NetworkInterface& d) {
  replace_candidate(d, &d.queue_.front());
  if (!busy_ && !arbitration_scheduled_) schedule_arbitration();
}

void CanBus::wants_fetch(NetworkInterface& d) {
  if (!d.mailbox_full_ && !d.in_fetch_list_) {
    d.in_fetch_list_ = true;
    fetch_list_.push_back(d.index_.value);
  }
  if (!busy_ && !arbitration_scheduled_) schedule_arbitration();
}

void CanBus::schedule_arbitration() {
  arbitration_scheduled_ = true;
  Kernel& k = kernel();
  k.schedule_at(k.now(), Phase::arbitration, Callback::member<&CanBus::on_arbitration>(this), owner_);
}

void CanBus::fetch_from_drivers() {
  // In attach order, so that the calls into devices do not depend on who asked first.
  std::sort(fetch_list_.begin(), fetch_list_.end());
  for (std::uint32_t index : fetch_list_) {
    NetworkInterface& d = *devices_[index];
    d.in_fetch_list_ = false;
    if (d.mailbox_full_ || !d.wants_fetch_) continue;
    CanFrame frame;
    TimePoint queued = kernel_->now();
    std::uint64_t user = 0;
    if (!d.options_.source.function(d.options_.source.context, d.options_.selector, frame, queued, user)) {
      d.wants_fetch_ = false;
      continue;
    }
    if (!is_valid(frame, config_.fd))
      if (auto why = validate(frame, config_.fd))
        throw Error(errc::bad_value, fmt::format("bus '{}', device '{}': invalid CAN frame {} from its FrameSource: {}",
                                               name(), d.name(), to_string(frame), *why));
    d.mailbox_ = QueuedFrame{frame, queued, arbitration_key(frame), ++d.mailbox_.ticket, 0, 0, false, user, bits_of(frame)};
    d.mailbox_full_ = true;
    refresh_candidate(d);
  }
  fetch_list_.clear();
}

// ---- arbitration and frames ---------------------------------------------------------------

bool CanBus::take_winner(Transmission& out) {
  if (!fetch_list_.empty()) fetch_from_drivers();
  if (candidates_.empty()) return false;
  ++arbitrations_;
  NetworkInterface& d = *devices_[candidates_.top()];
  QueuedFrame& q = *d.candidate_;
  out.frame = q.frame;
  out.sender = d.index_;
  out.queued = q.queued;
  out.attempts = q.attempts + static_cast<std::uint32_t>(arbitrations_ - q.joined);
  out.arbitration_start = kernel_->now();
  out.user = q.user;
  out.bits = q.bits;
  if (d.layer() == Layer::driver) {
    d.mailbox_full_ = false;
    d.mailbox_.candidate = false;
    d.mailbox_.ticket = 0;
  } else {
    d.queue_.pop_front();
  }
  offer(d, best_frame(d), true);  // the winner is gone: whatever comes next is a new candidate
  return true;
}

// Exact timing: the winner of this instant's arbitration goes on the wire until its end.
bool CanBus::begin_frame() {
  if (!take_winner(in_flight_)) return false;
  in_flight_.end = in_flight_.arbitration_start + duration_of(in_flight_.bits);
  busy_ = true;
  return true;
}

void CanBus::start_frame() {
  if (begin_frame()) schedule_frame_end();
}

void CanBus::schedule_frame_end() {
  kernel_->schedule_at(in_flight_.end, Phase::bus, Callback::member<&CanBus::on_frame_end>(this), owner_);
}

// A frame that follows another back to back ends by an event of its own unless nothing
// else comes before its end: then the clock moves there in place (Kernel::advance_to),
// which is the same order of everything without the trip through the queue, and a
// saturated bus that is alone runs frame after frame in one event. (The first frame of a
// burst, started by an arbitration event, always gets its event: where frames are sparse,
// as in the case study, the check would cost more than it saves.)
void CanBus::run_frames() {
  while (kernel_->advance_to(in_flight_.end, Phase::bus))
    if (!end_frame()) return;
  schedule_frame_end();
}

void CanBus::on_arbitration() {
  arbitration_scheduled_ = false;
  if (busy_) return;
  if (config_.timing == BusTiming::exact) {
    start_frame();
    return;
  }
  // Ideal: the whole burst now, in arbitration order.
  std::uint64_t burst = 0;
  busy_ = true;
  while (take_winner(in_flight_)) {
    if (++burst > config_.ideal_burst_limit)
      throw Error(errc::model_failed, fmt::format("bus '{}' (timing \"ideal\"): more than {} frames at one instant; "
                                                  "devices keep answering each other without time passing",
                                                  name(), config_.ideal_burst_limit));
    in_flight_.end = in_flight_.arbitration_start;
    complete(in_flight_);
  }
  busy_ = false;
}

void CanBus::on_frame_end() {
  if (end_frame()) run_frames();
}

bool CanBus::end_frame() {
  busy_time_ += in_flight_.end - in_flight_.arbitration_start;
  complete(in_flight_);
  busy_ = false;
  if (candidates_.empty() && fetch_list_.empty()) return false;
  // The next arbitration belongs in Phase::arbitration of this instant, after every device
  // that reacts to this frame in Phase::ecu had its chance to queue. When no other event is
  // pending at this instant and no device code would run during the arbitration (no driver
  // to ask), nothing can happen in between, and arbitrating right now is the same: it saves
  // one event per frame on a busy bus.
  TimePoint next;
  if (fetch_list_.empty() && (!kernel_->next_event_time(next) || next > kernel_->now())) return begin_frame();
  if (!arbitration_scheduled_) schedule_arbitration();
  return false;
}

}  // namespace vecusim::bus
