// A medium stuck dominant (bus/README.md, "Error handling"): every node that takes part
// detects an error (the transmitter of the frame on the wire a bit error at its first
// recessive bit, the receivers a stuff error at their 6th equal bit or a form error at the
// first fixed-form bit; on an idle bus every node sees an SOF and its stuff error 5 bits
// later), sends its flag, and then, as long as the bus stays dominant, counts rule b (a
// receiver, at the first bit after its flag) and rule f (+ 8 at every 8th bit), each at its
// bit's end, so that error-passive and bus-off happen at their exact times. When the bus is
// recessive again, the nodes' error delimiters and the intermission follow (11 bits), the
// destroyed frame is one error frame for the observers, and it is sent again.
#include <algorithm>

#include "medium_errors.hpp"
#include "vecusim/bus/bus_statistics.hpp"
#include "vecusim/bus/medium.hpp"
#include "vecusim/bus/network_interface.hpp"

namespace vecusim::bus {
namespace {

constexpr bool recessive = true;

// Where a receiver of `w` detects the error when every bit from `k0` on is dominant.
std::pair<ErrorKind, int> receiver_detection(const std::vector<WireBit>& w, int k0) {
  int limit = static_cast<int>(w.size());
  for (int i = 0; i < static_cast<int>(w.size()); ++i)
    if (w[i].field == BitField::fixed_stuff || w[i].field == BitField::stuff_count ||
        w[i].field == BitField::crc_delimiter) {
      limit = i;
      break;
    }
  auto level = [&](int i) { return i >= k0 ? !recessive : w[i].level; };
  int run = 0;
  for (int i = 0; i < limit; ++i) {
    run = (i > 0 && level(i) == level(i - 1)) ? run + 1 : 1;
    if (i >= k0 && run >= error_flag_bits) return {ErrorKind::stuff, i};
  }
  for (int i = std::max(k0, limit); i < static_cast<int>(w.size()); ++i) {
    const BitField f = w[i].field;
    // A CAN FD fixed stuff bit is the complement of the bit before it: dominant before it,
    // it must be recessive.
    if (f == BitField::fixed_stuff && !level(i - 1)) return {ErrorKind::stuff, i};
    if (f == BitField::crc_delimiter || f == BitField::ack_delimiter || f == BitField::eof) return {ErrorKind::form, i};
  }
  return {ErrorKind::form, static_cast<int>(w.size()) - 1};
}

}  // namespace

void Medium::set_stuck_dominant(bool stuck_now) {
  detail::MediumErrors& e = errors();
  checks_ = true;
  if (!stuck_now) {
    if (e.stuck_pending) {
      e.stuck_pending = false;
      return;
    }
    if (!e.stuck) return;
    const TimePoint t1 = kernel_->now();
    process_stuck_until(t1);
    kernel_->cancel(e.stuck_tick);
    e.stuck = false;
    stuck_ = false;
    const Duration bit = bits_duration(1, config_.rates.nominal);
    const TimePoint end = t1 + (error_delimiter_bits + intermission_bits) * bit;
    e.recessive_since = t1;
    if (e.stuck_frame) {
      // The destroyed frame as one error frame: from the first detection to the end.
      const detail::StuckNode* first = &e.stuck_nodes.front();
      for (const detail::StuckNode& s : e.stuck_nodes)
        if (s.bit < first->bit || (s.bit == first->bit && s.role == NodeRole::transmitter)) first = &s;
      in_flight_.end = end;
      for (std::uint32_t i = 0; i < nodes_.size(); ++i) {
        const FaultConfinement& fc = nodes_[i]->controller().confinement();
        NodeErrorView& v = e.views[i];
        v = NodeErrorView{NodeIndex{i},
                          i == in_flight_.sender.value ? NodeRole::transmitter : NodeRole::receiver,
                          false,
                          ErrorKind::bit,
                          0,
                          static_cast<std::uint16_t>(fc.transmit_error_count()),
                          static_cast<std::uint16_t>(fc.receive_error_count()),
                          fc.state()};
      }
      for (const detail::StuckNode& s : e.stuck_nodes) {
        e.views[s.node].took_part = true;
        e.views[s.node].kind = s.kind;
        e.views[s.node].bit = s.bit;
      }
      BusError error;
      error.frame = in_flight_;
      error.flag_start = first->detected;
      error.kind = first->kind;
      error.bit = first->bit;
      error.first_detector = NodeIndex{first->node};
      error.bits.flag = static_cast<int>((t1 - first->detected) / bit);
      error.nodes = e.views;
      publish(error);
      nodes_[in_flight_.sender.value]->controller().retransmit(in_flight_);
    }
    e.stuck_nodes.clear();
    kernel_->schedule_at(end, Phase::bus, Callback::member<&Medium::on_stuck_over>(this), owner_);
    return;
  }
  if (e.stuck || e.stuck_pending) return;
  const Duration bit = bits_duration(1, config_.rates.nominal);
  if (busy_) {
    // An error frame on the wire, or a frame in its last EOF bit or its intermission (where a
    // dominant bit starts an overload frame, not modelled): the medium goes dominant at its
    // end, on an idle bus.
    const bool error_frame = checked_ && e.error;
    if (error_frame || kernel_->now() + 4 * bit > in_flight_.end) {
      e.stuck_pending = true;
      if (!checked_) {
        // The frame started before any check ran: it ends as a good one, through the path
        // that looks at the pending state.
        e.disturbance = {};
        e.error = false;
        e.silent = false;
        checked_ = true;
      }
      return;
    }
    stick(true);
    return;
  }
  stick(false);
}

void Medium::stick(bool frame_on_wire) {
  detail::MediumErrors& e = *errors_;
  const TimePoint t0 = kernel_->now();
  const Duration bit = bits_duration(1, config_.rates.nominal);
  e.stuck = true;
  stuck_ = true;
  e.stuck_pending = false;
  e.stuck_frame = frame_on_wire;
  e.stuck_since = t0;
  e.recessive_since = TimePoint::max();  // no recovery sequence while dominant
  busy_ = true;
  e.stuck_nodes.clear();
  auto present = [&](std::uint32_t i) {
    return e.off_bus[i] == 0 && nodes_[i]->controller().confinement().state() != ErrorState::bus_off && !e.disconnected;
  };
  if (frame_on_wire) {
    kernel_->cancel(frame_end_event_);
    if (checked_) {
      checked_ = false;
      e.error = false;
    }
    const std::vector<WireBit> w = wire_bits(in_flight_.frame);
    const TimePoint sof = in_flight_.arbitration_start;
    int k0 = 0;
    while (k0 < static_cast<int>(w.size()) && sof + time_before_bit(in_flight_.bits, k0, config_.rates) < t0) ++k0;
    const std::uint32_t sender = in_flight_.sender.value;
    int tx = k0;
    while (tx < static_cast<int>(w.size()) && (w[tx].level != recessive || w[tx].field == BitField::ack_slot)) ++tx;
    const auto [kind, bit_at] = receiver_detection(w, k0);
    for (std::uint32_t i = 0; i < nodes_.size(); ++i) {
      if (i != sender && !present(i)) continue;
      detail::StuckNode s;
      s.node = i;
      s.role = i == sender ? NodeRole::transmitter : NodeRole::receiver;
      s.kind = i == sender ? ErrorKind::bit : kind;
      s.bit = i == sender ? tx : bit_at;
      s.detected = sof + time_before_bit(in_flight_.bits, s.bit + 1, config_.rates);
      s.flag_end = s.detected + error_flag_bits * bit;
      s.next = s.detected;
      e.stuck_nodes.push_back(s);
    }
  } else {
    // An idle bus: the dominant edge is an SOF for every node, and SOF and the first 5
    // identifier bits make 6 equal bits: a stuff error at bit 5.
    for (std::uint32_t i = 0; i < nodes_.size(); ++i) {
      if (!present(i)) continue;
      detail::StuckNode s;
      s.node = i;
      s.bit = 5;
      s.detected = t0 + 6 * bit;
      s.flag_end = s.detected + error_flag_bits * bit;
      s.next = s.detected;
      e.stuck_nodes.push_back(s);
    }
  }
  schedule_stuck_tick();
}

void Medium::process_stuck_until(TimePoint t) {
  detail::MediumErrors& e = *errors_;
  const Duration bit = bits_duration(1, config_.rates.nominal);
  const Duration octet = (FaultConfinement::tolerated_dominant_bits + 1) * bit;
  for (;;) {
    // The earliest step of any node first, so that state changes come in time order.
    detail::StuckNode* s = nullptr;
    for (detail::StuckNode& n : e.stuck_nodes)
      if (!n.done && n.next <= t && (s == nullptr || n.next < s->next)) s = &n;
    if (s == nullptr) return;
    FaultConfinement& fc = nodes_[s->node]->controller().confinement();
    const ErrorState before = fc.state();
    if (s->stage == 0) {
      if (s->role == NodeRole::transmitter)
        fc.transmitter_sent_error_flag();
      else
        fc.receiver_detected_error();
      s->stage = s->role == NodeRole::receiver ? 1 : 2;
      s->next = s->role == NodeRole::receiver ? s->flag_end + bit : s->flag_end + octet;
    } else if (s->stage == 1) {
      fc.dominant_bits_after_own_flag(1, NodeRole::receiver);  // rule b
      s->stage = 2;
      s->next = s->flag_end + octet;
    } else {
      fc.further_dominant_bits(s->role);  // rule f
      ++s->octets;
      s->next = s->flag_end + (s->octets + 1) * octet;
    }
    // A receiver at the top of its count has nothing left to show.
    s->done = fc.state() == ErrorState::bus_off ||
              (s->role == NodeRole::receiver && fc.receive_error_count() >= FaultConfinement::receive_count_limit);
    if (fc.state() != before) change_state(s->node, before, fc.state());
  }
}

void Medium::schedule_stuck_tick() {
  detail::MediumErrors& e = *errors_;
  TimePoint next = TimePoint::max();
  for (const detail::StuckNode& n : e.stuck_nodes)
    if (!n.done) next = std::min(next, n.next);
  if (next == TimePoint::max()) return;
  e.stuck_tick = kernel_->schedule_at(next, Phase::bus, Callback::member<&Medium::on_stuck_tick>(this), owner_);
}

void Medium::on_stuck_tick() {
  process_stuck_until(kernel_->now());
  schedule_stuck_tick();
}

void Medium::on_stuck_over() {
  detail::MediumErrors& e = *errors_;
  if (e.stuck) return;  // dominant again meanwhile
  busy_ = false;
  e.counting = true;
  if (!candidates_.empty() || !fetch_list_.empty()) schedule_arbitration();
  if (!e.recovering.empty()) schedule_recovery();
}

}  // namespace vecusim::bus
