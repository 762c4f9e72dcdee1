// An error frame on a bus, as the medium reports it: to its error observers (can_frames.csv,
// traces, the statistics) and, through each node's DeviceOptions::on_error_state, to the
// owner of a controller whose error state changed.
//
// A BusError is one error frame: the frame that was on the wire, where the error was first
// detected and by whom, the error frame's bits and times, and every node's part in it with
// its counters afterwards. Times follow error_frame.hpp: the error flag starts at the bit
// after the first detection; `end` is the end of the intermission after the error
// delimiter, when the bus may carry the next SOF (an error-passive transmitter suspends for
// 8 more bits, which the other nodes may use).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "vecusim/bus/device.hpp"
#include "vecusim/bus/error_frame.hpp"
#include "vecusim/bus/fault_confinement.hpp"
#include "vecusim/time.hpp"

namespace vecusim::bus {

/// "bit", "stuff", "crc", "form", "ack".
const char* to_string(ErrorKind kind) noexcept;
/// "error-active", "error-passive", "bus-off".
const char* to_string(ErrorState state) noexcept;

/// One node's part in an error frame.
struct NodeErrorView {
  NodeIndex node;
  NodeRole role = NodeRole::receiver;
  bool took_part = false;                 ///< false: bus-off or off the bus, it saw nothing
  ErrorKind kind = ErrorKind::bit;        ///< what it detected (when it took part)
  int bit = 0;                            ///< where, counted from SOF (error_frame.hpp)
  std::uint16_t transmit_errors = 0;      ///< TEC after the error frame
  std::uint16_t receive_errors = 0;       ///< REC after the error frame
  ErrorState state = ErrorState::active;  ///< after the error frame
};

struct BusError {
  Transmission frame;  ///< the frame as it went on the wire; `end` is that of the error frame
  TimePoint flag_start;
  ErrorKind kind = ErrorKind::bit;  ///< what the first node detected
  int bit = 0;                      ///< where the first detection was, from SOF
  NodeIndex first_detector;
  ErrorFrameBits bits;  ///< flags, delimiter, intermission (suspend: 0, see above)
  /// False for the error of an error-passive receiver alone: its passive flag does not
  /// disturb the bus, the frame goes on for every other node and only it misses the frame.
  bool destroyed = true;
  std::span<const NodeErrorView> nodes;  ///< by node index
  std::uint32_t fault = 0;               ///< the Disturbance::fault that caused it, 0: none (an ACK error)
};

/// Called for every error frame, at its end (Phase::bus).
struct ErrorHandler {
  void (*function)(void* context, const BusError& error) = nullptr;
  void* context = nullptr;

  explicit operator bool() const noexcept { return function != nullptr; }
  void operator()(const BusError& e) const { function(context, e); }
  template <auto Method, class T>
  static ErrorHandler member(T* object) noexcept {
    return {[](void* c, const BusError& e) { (static_cast<T*>(c)->*Method)(e); }, object};
  }
};

}  // namespace vecusim::bus

namespace vecusim::bus {

/// What one node went through (summary.json, per bus node).
struct NodeErrorHistory {
  int max_transmit_errors = 0;
  int max_receive_errors = 0;
  std::uint32_t error_passive = 0;  ///< times it became error-passive
  std::uint32_t bus_off = 0;        ///< times it went bus-off
  std::uint32_t recovered = 0;      ///< times it became error-active again (from passive or bus-off)
  TimePoint first_error_passive{}, first_bus_off{}, last_recovered{};
  /// Each change of its error state, in time order: the first max_recorded_changes.
  struct Change {
    TimePoint at;
    ErrorState state;  ///< the state it changed to
  };
  static constexpr std::size_t max_recorded_changes = 100;
  std::vector<Change> changes;
};

/// A bus's errors so far.
struct BusErrorCounts {
  std::uint64_t error_frames = 0;
  std::uint64_t by_kind[5] = {};    ///< by ErrorKind of the first detection
  std::uint64_t silent_errors = 0;  ///< errors of error-passive receivers alone (no error frame)
  std::uint64_t dropped = 0;        ///< deliveries left out by Disturbance::drop
  std::uint64_t delayed = 0;        ///< deliveries delayed by Disturbance::delay
  /// Time on the wire of the destroyed attempts, SOF to the end of their error frames (not
  /// in BusStatistics::busy_time(), which counts the frames that ended well).
  Duration busy{0};
  std::vector<NodeErrorHistory> nodes;  ///< by node index (empty while nothing happened)
};

}  // namespace vecusim::bus
