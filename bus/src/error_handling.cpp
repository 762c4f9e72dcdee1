// The medium's error handling (medium.hpp, "Errors"): the check of a frame at its SOF, what
// happens at the end of a checked frame (fault confinement, the error frame's observers,
// retransmission, suspend transmission), and bus-off recovery.
#include <algorithm>
#include <cstring>

#include "medium_errors.hpp"
#include "name_hash.hpp"
#include "vecusim/bus/bus_statistics.hpp"
#include "vecusim/bus/medium.hpp"
#include "vecusim/bus/network_interface.hpp"

namespace vecusim::bus {

const char* to_string(ErrorKind kind) noexcept {
  switch (kind) {
    case ErrorKind::bit: return "bit";
    case ErrorKind::stuff: return "stuff";
    case ErrorKind::crc: return "crc";
    case ErrorKind::form: return "form";
    case ErrorKind::ack: return "ack";
  }
  return "?";
}

const char* to_string(ErrorState state) noexcept {
  switch (state) {
    case ErrorState::active: return "error-active";
    case ErrorState::passive: return "error-passive";
    case ErrorState::bus_off: return "bus-off";
  }
  return "?";
}

namespace {

// Bits a node sees recessive at the end of a frame: ACK delimiter, EOF, intermission; and
// after an error flag: the error delimiter and the intermission. Either is one sequence of
// rule l.
constexpr int recessive_tail_bits = 1 + 7 + intermission_bits;
static_assert(recessive_tail_bits == FaultConfinement::recovery_sequence_bits);
static_assert(error_delimiter_bits + intermission_bits == FaultConfinement::recovery_sequence_bits);

}  // namespace

detail::MediumErrors& Medium::errors() {
  if (!errors_) {
    errors_ = std::make_unique<detail::MediumErrors>();
    errors_->recessive_tail = bits_duration(recessive_tail_bits, config_.rates.nominal);
  }
  if (errors_->states.size() != nodes_.size()) errors_->resize(nodes_.size());
  return *errors_;
}

const BusErrorCounts& Medium::error_counts() const noexcept {
  static const BusErrorCounts none;
  return errors_ ? errors_->counts : none;
}

void Medium::set_disturbance(DisturbanceSource source) {
  disturbance_ = source;
  checks_ = true;
  errors();
}

void Medium::set_off_bus(NodeIndex node, bool off) {
  detail::MediumErrors& e = errors();
  checks_ = true;
  if ((e.off_bus[node.value] != 0) == off) return;
  e.off_bus[node.value] = off ? 1 : 0;
  const bool active = nodes_[node.value]->controller().confinement().state() == ErrorState::active;
  if (active) off ? ++e.not_plain : --e.not_plain;
  off ? ++e.off_bus_count : --e.off_bus_count;
  if (e.not_plain == 0) {
    std::fill(e.states.begin(), e.states.end(), ErrorState::active);
    std::fill(e.present.begin(), e.present.end(), std::uint8_t{1});
  }
  CanController& c = nodes_[node.value]->controller();
  if (off)
    c.hold(CanController::off_bus);
  else
    c.release(CanController::off_bus);
}

void Medium::set_disconnected(bool disconnected) {
  detail::MediumErrors& e = errors();
  checks_ = true;
  if (e.disconnected == disconnected) return;
  e.disconnected = disconnected;
  disconnected ? ++e.not_plain : --e.not_plain;
  if (e.not_plain == 0) {
    std::fill(e.states.begin(), e.states.end(), ErrorState::active);
    std::fill(e.present.begin(), e.present.end(), std::uint8_t{1});
  }
}

void Medium::request_recovery(NodeIndex node) {
  FaultConfinement& fc = nodes_[node.value]->controller().confinement();
  if (fc.state() != ErrorState::bus_off || fc.recovering()) return;
  fc.request_recovery();
  detail::MediumErrors& e = errors();
  e.recovering.push_back({node.value, kernel().now()});
  if (!busy_) schedule_recovery();
}

// ---- at the SOF ---------------------------------------------------------------------------

void Medium::check_frame() {
  detail::MediumErrors& e = errors();
  checked_ = true;
  const TimePoint sof = in_flight_.arbitration_start;
  const std::uint32_t sender = in_flight_.sender.value;
  if (!e.recovering.empty()) count_recovery_until(sof);
  // Single shot: a frame that lost this arbitration is not tried again.
  for (std::uint32_t i : e.single_shot) {
    CanController& c = nodes_[i]->controller();
    if (i != sender && c.candidate() != nullptr) c.drop_candidate();
  }
  // A cut medium: nobody hears the sender, not even an ideal acknowledgement.
  bool acknowledged = config_.ideal_acknowledge && !e.disconnected;
  if (e.not_plain == 0) {
    // Every node error-active and on the bus: the arrays say so already (see below).
    acknowledged = acknowledged || nodes_.size() >= 2;
  } else {
    for (std::uint32_t i = 0; i < nodes_.size(); ++i) {
      e.states[i] = nodes_[i]->controller().confinement().state();
      e.present[i] = e.off_bus[i] == 0 && e.states[i] != ErrorState::bus_off && (!e.disconnected || i == sender);
      if (i != sender && e.present[i]) acknowledged = true;
    }
  }
  e.disturbance = {};
  if (disturbance_) disturbance_.function(disturbance_.context, in_flight_, e.disturbance);
  e.error = false;
  e.silent = false;
  using Kind = Disturbance::Kind;
  const Kind kind = e.disturbance.kind;
  if (kind == Kind::bit_flip || kind == Kind::stuff_error || kind == Kind::crc_error || !acknowledged) {
    detail::resolve(e.outcome, in_flight_.frame, in_flight_.bits, sender, e.states, e.present, e.disturbance,
                    acknowledged);
    e.silent = e.outcome.silent_error;
    if (e.outcome.error_frame) {
      e.error = true;
      e.flag_start = sof + time_before_bit(in_flight_.bits, e.outcome.first_bit + 1, config_.rates);
      in_flight_.end = e.flag_start + bits_duration(e.outcome.bits.total(), config_.rates.nominal);
    }
  }
}

// ---- at the end ---------------------------------------------------------------------------

void Medium::finish_checked_frame() {
  checked_ = false;
  if (errors_->error)
    finish_error_frame();
  else
    finish_good_frame();
  if (errors_->stuck_pending) stick(false);  // the medium went dominant during this frame's end
}

void Medium::finish_good_frame() {
  detail::MediumErrors& e = *errors_;
  const std::uint32_t sender = in_flight_.sender.value;
  const Disturbance& d = e.disturbance;
  e.recessive_since = in_flight_.end - e.recessive_tail;

  // Fault confinement: rules g and h, and a) for an error-passive receiver's own error.
  const std::uint32_t silent = e.silent ? d.receiver.value : UINT32_MAX;
  if (e.counting || e.silent) {
    bool counting = false;
    for (std::uint32_t i = 0; i < nodes_.size(); ++i) {
      if (!e.present[i]) continue;
      FaultConfinement& fc = nodes_[i]->controller().confinement();
      const ErrorState before = fc.state();
      if (i == sender) {
        if (fc.transmit_error_count() > 0) fc.transmission_succeeded();
      } else if (i == silent) {
        fc.receiver_detected_error();
      } else if (fc.receive_error_count() > 0) {
        fc.reception_succeeded();
      }
      if (fc.state() != before) change_state(i, before, fc.state());
      counting = counting || fc.transmit_error_count() > 0 || fc.receive_error_count() > 0;
    }
    // A node off the bus or bus-off keeps its counters: they count again when it is back.
    e.counting = counting || e.not_plain > 0;
  }
  if (e.silent) ++e.counts.silent_errors;

  // Who does not get it.
  bool any_excluded = false;
  if (e.off_bus_count > 0 || e.silent || d.kind == Disturbance::Kind::drop || d.kind == Disturbance::Kind::delay) {
    for (std::uint32_t i = 0; i < nodes_.size(); ++i) {
      e.excluded[i] = e.off_bus[i];
      any_excluded = any_excluded || e.off_bus[i] != 0;
    }
  }
  if (e.silent) {
    e.excluded[silent] = 1;
    any_excluded = true;
  }
  if (d.kind == Disturbance::Kind::drop || d.kind == Disturbance::Kind::delay) {
    if (d.all_receivers)
      std::fill(e.excluded.begin(), e.excluded.end(), std::uint8_t{1});
    else if (d.receiver.value < nodes_.size())
      e.excluded[d.receiver.value] = 1;
    any_excluded = true;
    if (d.kind == Disturbance::Kind::drop) {
      ++e.counts.dropped;
    } else {
      ++e.counts.delayed;
      Transmission late = in_flight_;
      late.end = in_flight_.end + d.delay;
      e.delayed.emplace(late.end, detail::DelayedDelivery{late, d.receiver, d.all_receivers});
      kernel_->schedule_at(late.end, Phase::bus, Callback::member<&Medium::on_delayed_delivery>(this), owner_);
    }
  }
  complete(in_flight_, any_excluded ? e.excluded.data() : nullptr);
  // Only an error-passive sender suspends; while every node is plain none is.
  if (e.not_plain > 0 && nodes_[sender]->controller().confinement().state() == ErrorState::passive) suspend(sender);
  if (!e.recovering.empty()) schedule_recovery();
}

void Medium::finish_error_frame() {
  detail::MediumErrors& e = *errors_;
  const detail::ErrorOutcome& o = e.outcome;
  const std::uint32_t sender = in_flight_.sender.value;
  const BitRates rates = config_.rates;

  // The bus is recessive from the end of the flags (delimiter and intermission), or, with
  // passive flags only, from the last dominant bit of the frame before them.
  bool any_active = false;
  for (std::uint32_t i = 0; i < nodes_.size(); ++i)
    any_active = any_active || (o.nodes[i].detects && e.states[i] == ErrorState::active);
  if (any_active) {
    e.recessive_since = e.flag_start + bits_duration(o.bits.flag, rates.nominal);
  } else {
    const std::vector<WireBit> w = wire_bits(in_flight_.frame);
    int last_dominant = 0;
    for (int i = 0; i <= o.first_bit && i < static_cast<int>(w.size()); ++i) {
      const bool flipped = e.disturbance.kind == Disturbance::Kind::bit_flip && i == e.disturbance.bit;
      if (w[i].level == flipped) last_dominant = i;
    }
    e.recessive_since = in_flight_.arbitration_start + time_before_bit(in_flight_.bits, last_dominant + 1, rates);
  }

  e.counting = true;

  // Fault confinement: rules a to f for every node that took part.
  for (std::uint32_t i = 0; i < nodes_.size(); ++i) {
    const detail::NodeOutcome& n = o.nodes[i];
    if (!n.detects) continue;
    FaultConfinement& fc = nodes_[i]->controller().confinement();
    const ErrorState before = fc.state();
    if (i == sender) {
      TransmitErrorContext context;
      context.ack_error = n.kind == ErrorKind::ack;
      context.dominant_bit_in_passive_flag = n.dominant_in_flag;
      fc.transmitter_sent_error_flag(context);
      fc.dominant_bits_after_own_flag(n.view.dominant_bits_after_flag, NodeRole::transmitter);
    } else {
      fc.receiver_detected_error();
      fc.dominant_bits_after_own_flag(n.view.dominant_bits_after_flag, NodeRole::receiver);
    }
    if (fc.state() != before) change_state(i, before, fc.state());
  }

  for (std::uint32_t i = 0; i < nodes_.size(); ++i) {
    const FaultConfinement& fc = nodes_[i]->controller().confinement();
    NodeErrorView& v = e.views[i];
    v.node = NodeIndex{i};
    v.role = i == sender ? NodeRole::transmitter : NodeRole::receiver;
    v.took_part = o.nodes[i].detects;
    v.kind = o.nodes[i].kind;
    v.bit = o.nodes[i].bit;
    v.transmit_errors = static_cast<std::uint16_t>(fc.transmit_error_count());
    v.receive_errors = static_cast<std::uint16_t>(fc.receive_error_count());
    v.state = fc.state();
  }
  BusError error;
  error.frame = in_flight_;
  error.flag_start = e.flag_start;
  error.kind = o.kind;
  error.bit = o.first_bit;
  error.first_detector = NodeIndex{o.first_detector};
  error.bits = o.bits;
  error.nodes = e.views;
  error.fault = e.disturbance.fault;

  publish(error);

  CanController& tx = nodes_[sender]->controller();
  tx.retransmit(in_flight_);
  if (tx.confinement().state() == ErrorState::passive) suspend(sender);
  if (!e.recovering.empty()) schedule_recovery();
}

// Counted, into the trace hash (bus, sender, SOF, flag start, end, identifier, what was
// detected first, where and by whom), then to the observers.
void Medium::publish(const BusError& error) {
  const Transmission& t = error.frame;
  BusErrorCounts& counts = errors_->counts;
  ++counts.error_frames;
  ++counts.by_kind[static_cast<int>(error.kind)];
  counts.busy += t.end - t.arbitration_start;
  std::byte record[8 + 8 + 24 + 4 + 1 + 2 + 4];
  const std::int64_t times[3] = {t.arbitration_start.time_since_epoch().count(),
                                 error.flag_start.time_since_epoch().count(), t.end.time_since_epoch().count()};
  const std::uint32_t id = t.frame.id.value | (t.frame.id.extended ? 0x8000'0000u : 0u);
  const std::uint8_t kind = static_cast<std::uint8_t>(error.kind);
  const std::uint16_t bit = static_cast<std::uint16_t>(error.bit);
  std::memcpy(record, &name_hash_, 8);
  std::memcpy(record + 8, &sender_hashes_[t.sender.value], 8);
  std::memcpy(record + 16, times, 24);
  std::memcpy(record + 40, &id, 4);
  std::memcpy(record + 44, &kind, 1);
  std::memcpy(record + 45, &bit, 2);
  std::memcpy(record + 47, &error.first_detector.value, 4);
  kernel_->trace().add(TraceHash::Tag::can_error, record);
  for (const ErrorHandler& observer : error_observers_) observer(error);
}

void Medium::change_state(std::uint32_t node, ErrorState before, ErrorState state) {
  detail::MediumErrors& e = errors();
  NetworkInterface& nic = *nodes_[node];
  CanController& c = nic.controller();
  const FaultConfinement& fc = c.confinement();
  NodeErrorHistory& h = e.counts.nodes[node];
  const TimePoint now = kernel_->now();
  // `state` differs from the one before; error-active is the plain one (check_frame()).
  if (e.off_bus[node] == 0) {
    if (state == ErrorState::active) {
      if (--e.not_plain == 0) {
        std::fill(e.states.begin(), e.states.end(), ErrorState::active);
        std::fill(e.present.begin(), e.present.end(), std::uint8_t{1});
      }
    } else if (before == ErrorState::active) {
      ++e.not_plain;
    }
  }
  h.max_transmit_errors = std::max(h.max_transmit_errors, fc.transmit_error_count());
  h.max_receive_errors = std::max(h.max_receive_errors, fc.receive_error_count());
  if (h.changes.size() < NodeErrorHistory::max_recorded_changes) h.changes.push_back({now, state});
  switch (state) {
    case ErrorState::passive:
      if (h.error_passive++ == 0) h.first_error_passive = now;
      break;
    case ErrorState::bus_off:
      if (h.bus_off++ == 0) h.first_bus_off = now;
      checks_ = true;
      c.hold(CanController::bus_off);
      if (fc.recovering()) e.recovering.push_back({node, TimePoint::min()});
      break;
    case ErrorState::active:
      ++h.recovered;
      h.last_recovered = now;
      if (c.held(CanController::bus_off)) c.release(CanController::bus_off);
      break;
  }
  if (const ErrorStateHandler& handler = nic.options().on_error_state)
    handler(ErrorStateChange{state, fc.transmit_error_count(), fc.receive_error_count(), now});
}

// ---- suspend transmission -------------------------------------------------------------------

void Medium::suspend(std::uint32_t node) {
  detail::MediumErrors& e = errors();
  const TimePoint until =
      in_flight_.end + bits_duration(FaultConfinement::suspend_transmission_bits, config_.rates.nominal);
  nodes_[node]->controller().hold(CanController::suspended);
  e.suspended.emplace_back(node, until);
  kernel_->schedule_at(until, Phase::bus, Callback::member<&Medium::on_suspend_end>(this), owner_);
}

void Medium::on_suspend_end() {
  detail::MediumErrors& e = *errors_;
  const TimePoint now = kernel_->now();
  auto due =
      std::stable_partition(e.suspended.begin(), e.suspended.end(), [now](const auto& s) { return s.second > now; });
  std::vector<std::pair<std::uint32_t, TimePoint>> ending(due, e.suspended.end());
  e.suspended.erase(due, e.suspended.end());
  for (const auto& s : ending) nodes_[s.first]->controller().release(CanController::suspended);
}

// ---- bus-off recovery -----------------------------------------------------------------------

void Medium::count_recovery_until(TimePoint t) {
  detail::MediumErrors& e = *errors_;
  const Duration sequence = bits_duration(FaultConfinement::recovery_sequence_bits, config_.rates.nominal);
  std::vector<std::uint32_t> recovered;
  for (detail::Recovering& r : e.recovering) {
    const TimePoint from = std::max(e.recessive_since, r.count_from);
    if (t <= from) continue;
    const std::int64_t n = (t - from) / sequence;
    if (n == 0) continue;
    r.count_from = from + n * sequence;
    FaultConfinement& fc = nodes_[r.node]->controller().confinement();
    const int seen = fc.recovery_sequences_seen();
    const int credit = static_cast<int>(std::min<std::int64_t>(n, FaultConfinement::recovery_sequences - seen));
    if (fc.recessive_sequences_monitored(credit)) recovered.push_back(r.node);
  }
  if (recovered.empty()) return;
  std::erase_if(e.recovering, [&](const detail::Recovering& r) {
    return std::find(recovered.begin(), recovered.end(), r.node) != recovered.end();
  });
  for (std::uint32_t node : recovered) change_state(node, ErrorState::bus_off, ErrorState::active);
}

void Medium::schedule_recovery() {
  detail::MediumErrors& e = *errors_;
  if (e.recovering.empty() || e.stuck) return;  // no recessive bit while stuck dominant
  const Duration sequence = bits_duration(FaultConfinement::recovery_sequence_bits, config_.rates.nominal);
  TimePoint due = TimePoint::max();
  for (const detail::Recovering& r : e.recovering) {
    const FaultConfinement& fc = nodes_[r.node]->controller().confinement();
    const TimePoint from = std::max(e.recessive_since, r.count_from);
    due = std::min(due, from + (FaultConfinement::recovery_sequences - fc.recovery_sequences_seen()) * sequence);
  }
  kernel_->cancel(e.recovery_event);
  due = std::max(due, kernel_->now());
  e.recovery_event = kernel_->schedule_at(due, Phase::bus, Callback::member<&Medium::on_recovery_due>(this), owner_);
}

void Medium::on_recovery_due() {
  errors_->recovery_event = {};
  if (busy_) return;  // a frame started since: its SOF counted, its end schedules again
  count_recovery_until(kernel_->now());
  schedule_recovery();
}

// ---- abstract delay -------------------------------------------------------------------------

void Medium::on_delayed_delivery() {
  detail::MediumErrors& e = *errors_;
  auto it = e.delayed.begin();
  const detail::DelayedDelivery late = it->second;
  e.delayed.erase(it);
  const std::uint32_t slot = statistics_->slot(late.frame.frame.id);
  receivers_.deliver_unless(slot, late.frame, nodes_, [&](std::uint32_t node) {
    return e.off_bus[node] != 0 || (!late.all_receivers && node != late.receiver.value);
  });
}

}  // namespace vecusim::bus
