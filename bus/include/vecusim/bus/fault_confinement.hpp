// Fault confinement of one CAN node (ISO 11898-1:2015, 12.1.4): its transmit and receive
// error counters (TEC, REC) and the error state they give.
//
// A pure state machine: the medium reports what the node saw on the wire (an error it
// detected as receiver, an error flag it sent as transmitter, dominant bits after its own
// flag, a frame sent or received without error, sequences of 11 recessive bits while
// bus-off) and the counters follow the rules of the standard. Each event returns the new
// state when the event changed it, nothing otherwise, so the owner sees every transition
// where it happens (ESI, the choice of error flag, leaving the bus).
//
// The counting rules, lettered as the standard lists them (12.1.4.2):
//  a) a receiver detects an error: REC + 1, except for a bit error while it sends an active
//     error flag or an overload flag (that is rule e);
//  b) a receiver detects a dominant bit as the first bit after sending an error flag: REC + 8;
//  c) a transmitter sends an error flag: TEC + 8, except (1) an error-passive transmitter that
//     detects an ACK error and no dominant bit while it sends its passive error flag, and
//     (2) a stuff error in arbitration on a stuff bit that should be recessive, was sent
//     recessive and was monitored dominant: no change in either case;
//  d) a transmitter detects a bit error while sending an active error flag or an overload
//     flag: TEC + 8;
//  e) a receiver detects a bit error while sending an active error flag or an overload flag:
//     REC + 8;
//  f) every node tolerates 7 consecutive dominant bits after its active error flag, passive
//     error flag or overload flag; at the 8th (the 14th counting a 6-bit active flag) and at
//     each further 8th consecutive dominant bit: TEC + 8 for a transmitter, REC + 8 for a
//     receiver;
//  g) a successful transmission (ACK received, no error until the end of EOF): TEC - 1 unless 0;
//  h) a successful reception (no error up to the ACK slot, ACK sent): REC - 1 if it was
//     1..127, stays 0 at 0, and is set to a value between 119 and 127 if it was above 127
//     (this model sets it to `receive_count_after_passive_reception`, 127: see there);
//  i) error-passive when TEC > 127 or REC > 127; the error that makes a node error-passive
//     is still signalled with an active error flag (read state() before reporting it);
//  j) bus-off when TEC > 255;
//  k) back to error-active when both TEC and REC are <= 127;
//  l) bus-off to error-active, TEC = REC = 0, after 128 occurrences of 11 consecutive
//     recessive bits monitored on the bus.
//
// While bus-off a node takes no part in the traffic: every counting event is ignored, only
// the recovery of rule l counts. Counters are not bounded by the standard beyond these
// thresholds; here TEC stops at the increment that makes the node bus-off, and REC, which
// has no bus-off of its own, saturates at `receive_count_limit`.
#pragma once

#include <cstdint>
#include <optional>

namespace vecusim::bus {

/// The error state of a node (12.1.4.1).
enum class ErrorState : std::uint8_t {
  active,   ///< takes part fully; signals errors with an active (dominant) error flag
  passive,  ///< signals errors with a passive (recessive) error flag; suspends after sending
  bus_off,  ///< no influence on the bus at all
};

/// What a node was when the event happened: the counting rules differ for the two.
enum class NodeRole : std::uint8_t { transmitter, receiver };

/// Which flag the node had sent before the dominant bits of rule b and f.
enum class OwnFlag : std::uint8_t { error_flag, overload_flag };

/// When a bus-off node starts the recovery of rule l.
enum class BusOffRecovery : std::uint8_t {
  automatic,   ///< at once: the recessive sequences count from entering bus-off
  on_request,  ///< only after request_recovery() (controllers that wait for their host)
};

/// What the transmitter knew about the error it signals, for the two exceptions of rule c.
struct TransmitErrorContext {
  bool ack_error = false;                     ///< no dominant bit in the ACK slot
  bool dominant_bit_in_passive_flag = false;  ///< a dominant bit was monitored during its passive error flag
  /// A stuff error during arbitration on a stuff bit that should be recessive, was sent
  /// recessive and was monitored dominant.
  bool recessive_stuff_bit_overwritten_in_arbitration = false;
};

class FaultConfinement {
 public:
  static constexpr int passive_threshold = 127;        ///< error-passive above this (rule i)
  static constexpr int bus_off_threshold = 255;        ///< bus-off when TEC is above this (rule j)
  static constexpr int error_increment = 8;            ///< rules b..f
  static constexpr int tolerated_dominant_bits = 7;    ///< rule f
  static constexpr int recovery_sequences = 128;       ///< rule l
  static constexpr int recovery_sequence_bits = 11;    ///< rule l: recessive bits per sequence
  static constexpr int suspend_transmission_bits = 8;  ///< interframe space of an error-passive transmitter
  static constexpr int receive_count_limit = 255;      ///< where REC saturates (see above)
  /// Rule h leaves 119..127 open. 127 is the least change the rule allows: the node is
  /// error-active again (rule k) but no healthier than any conforming controller would make
  /// it, so one more receive error makes it error-passive again: the pessimistic side.
  static constexpr int receive_count_after_passive_reception = 127;

  explicit FaultConfinement(BusOffRecovery recovery = BusOffRecovery::automatic) noexcept : recovery_(recovery) {}

  int transmit_error_count() const noexcept { return transmit_; }
  int receive_error_count() const noexcept { return receive_; }
  ErrorState state() const noexcept { return state_; }
  BusOffRecovery recovery() const noexcept { return recovery_; }
  /// Recessive sequences counted towards rule l so far (0 unless bus-off and recovering).
  int recovery_sequences_seen() const noexcept { return sequences_seen_; }
  /// Bus-off and counting the recessive sequences of rule l.
  bool recovering() const noexcept { return state_ == ErrorState::bus_off && recovery_requested_; }
  /// Recessive bits an error-passive transmitter waits after its frame before it may start
  /// another (suspend transmission): 8 when error-passive, else 0.
  int suspend_bits_after_transmission() const noexcept {
    return state_ == ErrorState::passive ? suspend_transmission_bits : 0;
  }

  // ---- events reported by the medium; each returns the new state if it changed ----

  /// Rule a: the node, as receiver, detected an error (any but a bit error during its own
  /// active error flag or overload flag, which is bit_error_in_own_flag()).
  std::optional<ErrorState> receiver_detected_error() noexcept;
  /// Rule c: the node, as transmitter, sent an error flag. An error-passive transmitter
  /// reports it when its passive flag is complete, so that it knows whether a dominant bit
  /// came during the flag (exception 1).
  std::optional<ErrorState> transmitter_sent_error_flag(TransmitErrorContext context = {}) noexcept;
  /// Rules d (transmitter) and e (receiver): a bit error while the node sent an active error
  /// flag or an overload flag.
  std::optional<ErrorState> bit_error_in_own_flag(NodeRole role) noexcept;
  /// Rules b and f: the node saw `dominant_bits` consecutive dominant bits right after its own
  /// flag (reported once, when the run ends). Rule b (receivers, after an error flag) for the
  /// first of them, rule f for every 8th.
  std::optional<ErrorState> dominant_bits_after_own_flag(int dominant_bits, NodeRole role,
                                                         OwnFlag flag = OwnFlag::error_flag) noexcept;
  /// Rule f alone, for a run of dominant bits followed bit by bit (a medium stuck dominant):
  /// another 8th consecutive dominant bit after the node's flag, + 8.
  std::optional<ErrorState> further_dominant_bits(NodeRole role) noexcept;
  /// Rule g: a frame the node sent was acknowledged and had no error until the end of EOF.
  std::optional<ErrorState> transmission_succeeded() noexcept;
  /// Rule h: a frame was received without error up to the ACK slot and the ACK was sent.
  std::optional<ErrorState> reception_succeeded() noexcept;
  /// Rule l: `occurrences` more sequences of 11 consecutive recessive bits were monitored.
  /// Counted only while bus-off and recovering (see BusOffRecovery).
  std::optional<ErrorState> recessive_sequences_monitored(int occurrences = 1) noexcept;
  /// On-request recovery: the host allows the recovery of rule l to start. No effect unless
  /// bus-off with BusOffRecovery::on_request (automatic recovery needs no request).
  void request_recovery() noexcept;

 private:
  void add_transmit(int amount) noexcept;
  void add_receive(int amount) noexcept;
  void add(NodeRole role, int amount) noexcept;
  // The state the counters give (rules i, j, k) and the change from `before`, if any.
  std::optional<ErrorState> settle(ErrorState before) noexcept;

  int transmit_ = 0;
  int receive_ = 0;
  ErrorState state_ = ErrorState::active;
  BusOffRecovery recovery_;
  bool recovery_requested_ = false;  // bus-off: the sequences of rule l are being counted
  int sequences_seen_ = 0;
};

}  // namespace vecusim::bus
