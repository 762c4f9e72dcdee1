// The medium's setup, arbitration and the frames on the wire. What happens when a frame
// ends is in frame_end.cpp.
#include "vecusim/bus/medium.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "classical_stuffing.hpp"
#include "medium_errors.hpp"
#include "name_hash.hpp"
#include "vecusim/bus/network_interface.hpp"
#include "vecusim/detail/kernel_fast_path.hpp"
#include "vecusim/error.hpp"

namespace vecusim::bus {

// ---- setup --------------------------------------------------------------------------------

Medium::Medium(BusConfig config, BusStatistics& statistics)
    : config_(std::move(config)),
      statistics_(&statistics),
      exact_classical_(config_.stuffing == StuffingMode::exact ? &detail::classical_counters(detail::StuffWalk::fastest)
                                                               : nullptr),
      name_hash_(detail::name_hash(config_.name)) {
  if (config_.rates.nominal == 0) throw Error(errc::bad_value, fmt::format("bus '{}': bit rate 0", config_.name));
  if (!config_.fd && config_.rates.data != 0 && config_.rates.data != config_.rates.nominal)
    throw Error(errc::bad_value,
                fmt::format("bus '{}': a data bit rate needs a CAN FD bus (kind \"can-fd\")", config_.name));
  if (config_.fd && config_.rates.data != 0 && config_.rates.data < config_.rates.nominal)
    throw Error(errc::bad_value, fmt::format("bus '{}': data bit rate {} is below the nominal bit rate {}",
                                             config_.name, config_.rates.data, config_.rates.nominal));
  if (1'000'000'000 % config_.rates.nominal == 0) nominal_bit_ns_ = 1'000'000'000 / config_.rates.nominal;
  const std::uint32_t data = config_.rates.data_or_nominal();
  if (1'000'000'000 % data == 0) data_bit_ns_ = 1'000'000'000 / data;
}

Medium::~Medium() = default;

FrameBits Medium::bits_of(const CanFrame& frame) const noexcept {
  // The common case without the dispatch of frame_bits() (same functions behind it).
  return exact_classical_ != nullptr && !frame.fd ? (*exact_classical_)(frame) : frame_bits(frame, config_.stuffing);
}

Duration Medium::duration_of(const FrameBits& bits) const noexcept {
  if (nominal_bit_ns_ != 0 && (bits.data_phase == 0 || data_bit_ns_ != 0))
    return Duration{bits.nominal_phase() * nominal_bit_ns_ + bits.data_phase * data_bit_ns_};
  return frame_duration(bits, config_.rates);
}

void Medium::bind(Kernel& kernel) {
  if (kernel_ == &kernel) return;
  if (kernel_ != nullptr) throw Error(errc::bad_value, fmt::format("bus '{}' is bound to a kernel already", name()));
  kernel_ = &kernel;
  owner_ = kernel.add_owner(config_.name);
}

void Medium::throw_unbound() const {
  throw Error(errc::bad_value, fmt::format("bus '{}' is not bound to a kernel (CanBus::bind)", config_.name));
}

void Medium::connect(NetworkInterface& node) {
  nodes_.push_back(&node);
  sender_hashes_.push_back(detail::name_hash(node.name()));
  candidates_.resize(static_cast<std::uint32_t>(nodes_.size()));
  fetch_list_.reserve(nodes_.size());
  receivers_.node_attached();
  if (node.options().single_shot) {
    checks_ = true;
    errors().single_shot.push_back(static_cast<std::uint32_t>(nodes_.size() - 1));
  }
}

// ---- arbitration and frames ---------------------------------------------------------------

void Medium::schedule_arbitration() {
  arbitration_scheduled_ = true;
  Kernel& k = kernel();
  k.schedule_at(k.now(), Phase::arbitration, Callback::member<&Medium::on_arbitration>(this), owner_);
}

void Medium::fetch_from_drivers() {
  // In attach order, so that the calls into devices do not depend on who asked first.
  std::sort(fetch_list_.begin(), fetch_list_.end());
  for (std::uint32_t index : fetch_list_) {
    NetworkInterface& d = *nodes_[index];
    CanFrame frame;
    TimePoint queued = kernel_->now();
    std::uint64_t user = 0;
    if (!d.controller().ask_source(frame, queued, user)) continue;
    if (!is_valid(frame, config_.fd))
      if (auto why = validate(frame, config_.fd))
        throw Error(errc::bad_value, fmt::format("bus '{}', device '{}': invalid CAN frame {} from its FrameSource: {}",
                                                 name(), d.name(), to_string(frame), *why));
    d.controller().load_buffer(frame, queued, user, bits_of(frame));
  }
  fetch_list_.clear();
}

bool Medium::take_winner(Transmission& out) {
  if (!fetch_list_.empty()) fetch_from_drivers();
  if (candidates_.empty()) return false;
  ++arbitrations_;
  nodes_[candidates_.top()]->controller().transmit(out, arbitrations_);
  out.arbitration_start = kernel_->now();
  return true;
}

// Exact timing: the winner of this instant's arbitration goes on the wire until its end.
bool Medium::begin_frame() {
  if (!take_winner(in_flight_)) return false;
  in_flight_.end = in_flight_.arbitration_start + duration_of(in_flight_.bits);
  busy_ = true;
  // A frame can fail (see the file comment), or nobody may be there to acknowledge it.
  if (checks_ || nodes_.size() < 2) [[unlikely]]
    check_frame();
  return true;
}

void Medium::start_frame() {
  if (begin_frame()) schedule_frame_end();
}

void Medium::schedule_frame_end() {
  frame_end_event_ =
      kernel_->schedule_at(in_flight_.end, Phase::bus, Callback::member<&Medium::on_frame_end>(this), owner_);
}

// A frame that follows another back to back ends by an event of its own unless nothing
// else comes before its end: then the clock moves there in place (KernelFastPath::advance_to),
// which is the same order of everything without the trip through the queue, and a
// saturated bus that is alone runs frame after frame in one event. (The first frame of a
// burst, started by an arbitration event, always gets its event: where frames are sparse,
// as in the case study, the check would cost more than it saves.)
void Medium::run_frames() {
  while (vecusim::detail::KernelFastPath::advance_to(*kernel_, in_flight_.end, Phase::bus))
    if (!end_frame()) return;
  schedule_frame_end();
}

void Medium::on_arbitration() {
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

void Medium::on_frame_end() {
  if (end_frame()) run_frames();
}

bool Medium::end_frame() {
  if (checked_) [[unlikely]] {
    finish_checked_frame();
    if (stuck_) return false;  // the medium went dominant at this frame's end
  } else {
    complete(in_flight_);
  }
  busy_ = false;
  if (candidates_.empty() && fetch_list_.empty()) return false;
  // The next arbitration belongs in Phase::arbitration of this instant, after every device
  // that reacts to this frame in Phase::ecu had its chance to queue. When no other event is
  // pending at this instant and no device code would run during the arbitration (no driver
  // to ask), nothing can happen in between, and arbitrating right now is the same: it saves
  // one event per frame on a busy bus.
  TimePoint next;
  if (fetch_list_.empty() &&
      (!vecusim::detail::KernelFastPath::next_event_time(*kernel_, next) || next > kernel_->now()))
    return begin_frame();
  if (!arbitration_scheduled_) schedule_arbitration();
  return false;
}

}  // namespace vecusim::bus
