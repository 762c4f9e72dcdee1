// The counting rules of ISO 11898-1:2015 12.1.4.2; the letters refer to the list in
// fault_confinement.hpp.
#include "vecusim/bus/fault_confinement.hpp"

#include <algorithm>

namespace vecusim::bus {

void FaultConfinement::add_transmit(int amount) noexcept {
  // Rule j ends counting: the first increment above 255 makes the node bus-off.
  transmit_ = std::max(transmit_ + amount, 0);
}

void FaultConfinement::add_receive(int amount) noexcept {
  receive_ = std::clamp(receive_ + amount, 0, receive_count_limit);
}

void FaultConfinement::add(NodeRole role, int amount) noexcept {
  if (role == NodeRole::transmitter)
    add_transmit(amount);
  else
    add_receive(amount);
}

std::optional<ErrorState> FaultConfinement::settle(ErrorState before) noexcept {
  if (transmit_ > bus_off_threshold) {
    state_ = ErrorState::bus_off;  // rule j
    recovery_requested_ = recovery_ == BusOffRecovery::automatic;
    sequences_seen_ = 0;
  } else if (transmit_ > passive_threshold || receive_ > passive_threshold) {
    state_ = ErrorState::passive;  // rule i
  } else {
    state_ = ErrorState::active;  // rule k
  }
  if (state_ == before) return std::nullopt;
  return state_;
}

std::optional<ErrorState> FaultConfinement::receiver_detected_error() noexcept {
  if (state_ == ErrorState::bus_off) return std::nullopt;
  const ErrorState before = state_;
  add_receive(1);  // rule a
  return settle(before);
}

std::optional<ErrorState> FaultConfinement::transmitter_sent_error_flag(TransmitErrorContext context) noexcept {
  if (state_ == ErrorState::bus_off) return std::nullopt;
  // Rule c, exception 1: an error-passive transmitter alone on the bus (nobody acknowledges)
  // would otherwise count itself into bus-off; it stays error-passive instead.
  const bool unacknowledged_passive =
      state_ == ErrorState::passive && context.ack_error && !context.dominant_bit_in_passive_flag;
  // Rule c, exception 2: the dominant level came from another node, not from this one.
  if (unacknowledged_passive || context.recessive_stuff_bit_overwritten_in_arbitration) return std::nullopt;
  const ErrorState before = state_;
  add_transmit(error_increment);  // rule c
  return settle(before);
}

std::optional<ErrorState> FaultConfinement::bit_error_in_own_flag(NodeRole role) noexcept {
  if (state_ == ErrorState::bus_off) return std::nullopt;
  const ErrorState before = state_;
  add(role, error_increment);  // rule d (transmitter), rule e (receiver)
  return settle(before);
}

std::optional<ErrorState> FaultConfinement::dominant_bits_after_own_flag(int dominant_bits, NodeRole role,
                                                                         OwnFlag flag) noexcept {
  if (state_ == ErrorState::bus_off || dominant_bits <= 0) return std::nullopt;
  const ErrorState before = state_;
  // Rule b: a receiver that sees a dominant bit right after its error flag was probably
  // the first (or only) node to detect the error, so the fault is likely its own.
  if (role == NodeRole::receiver && flag == OwnFlag::error_flag) add_receive(error_increment);
  // Rule f: 7 tolerated, then + 8 at the 8th and at every further 8th dominant bit.
  add(role, error_increment * (dominant_bits / (tolerated_dominant_bits + 1)));
  return settle(before);
}

std::optional<ErrorState> FaultConfinement::further_dominant_bits(NodeRole role) noexcept {
  if (state_ == ErrorState::bus_off) return std::nullopt;
  const ErrorState before = state_;
  add(role, error_increment);  // rule f
  return settle(before);
}

std::optional<ErrorState> FaultConfinement::transmission_succeeded() noexcept {
  if (state_ == ErrorState::bus_off) return std::nullopt;
  const ErrorState before = state_;
  if (transmit_ > 0) add_transmit(-1);  // rule g
  return settle(before);
}

std::optional<ErrorState> FaultConfinement::reception_succeeded() noexcept {
  if (state_ == ErrorState::bus_off) return std::nullopt;
  const ErrorState before = state_;
  // Rule h.
  if (receive_ > passive_threshold)
    receive_ = receive_count_after_passive_reception;
  else if (receive_ > 0)
    add_receive(-1);
  return settle(before);
}

std::optional<ErrorState> FaultConfinement::recessive_sequences_monitored(int occurrences) noexcept {
  if (!recovering() || occurrences <= 0) return std::nullopt;
  sequences_seen_ = std::min(sequences_seen_ + occurrences, recovery_sequences);
  if (sequences_seen_ < recovery_sequences) return std::nullopt;
  // Rule l.
  transmit_ = 0;
  receive_ = 0;
  sequences_seen_ = 0;
  recovery_requested_ = false;
  state_ = ErrorState::active;
  return state_;
}

void FaultConfinement::request_recovery() noexcept {
  if (state_ == ErrorState::bus_off) recovery_requested_ = true;
}

}  // namespace vecusim::bus
