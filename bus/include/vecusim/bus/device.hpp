// How a device (a vECU, a traffic generator, a test) attaches to a CAN bus, at one of three
// layers, and what the bus calls back. All callbacks are a plain function pointer and a
// context pointer: nothing is allocated per frame, and a device resolves everything once,
// at attach time.
//
//   functional  transmit_pdu(payload, id); the bus calls on_pdu(id, payload, time) for every
//               accepted frame. Frames are built by the interface (format from DeviceOptions),
//               signals packed by an En-/Decoder (signal_codec.hpp).
//   protocol    add(frame) puts a complete frame into the device's transmit queue; the bus
//               calls on_receive(transmission) for every accepted frame.
//   driver      the device keeps its own queue (a vECU's HAL / CanIf queue). It calls
//               request_transmission() when it has frames; whenever its MAC has an empty
//               transmit buffer at an arbitration, the MAC asks source(selector, frame) for
//               one frame, keeps it until it wins (a single hardware mailbox) and asks for the
//               next one after its confirmation. So a HAL that hands out its lowest-priority
//               frame first suffers the priority inversion it would suffer on a real bus.
//
// Every layer gets on_confirm(transmission) when one of its frames has been sent. Receivers
// never get their own frames. Acceptance filters (id/mask lists) select what a device
// receives; an empty list accepts everything.
//
// When the bus calls back: at the end of a frame, in Phase::bus (timing "exact"), or at the
// instant it was queued, in Phase::arbitration (timing "ideal"). A callback may queue frames
// on any bus.
#pragma once

#include <cstdint>
#include <span>
#include <type_traits>
#include <string>
#include <vector>

#include "vecusim/bus/bit_timing.hpp"
#include "vecusim/bus/can_frame.hpp"
#include "vecusim/bus/fault_confinement.hpp"
#include "vecusim/bus/transmit_queue.hpp"
#include "vecusim/time.hpp"

namespace vecusim::bus {

/// Index of a device on its bus, in attach order (also the deterministic tie-break).
struct NodeIndex {
  std::uint32_t value = 0;
  friend constexpr bool operator==(NodeIndex, NodeIndex) noexcept = default;
};

/// A frame that went over the bus, with its times (end points as in bit_timing.hpp).
struct Transmission {
  CanFrame frame;
  NodeIndex sender;
  TimePoint queued;             ///< handed to the network interface
  TimePoint arbitration_start;  ///< SOF of the arbitration it won
  TimePoint end;                ///< end of intermission; delivery and confirmation time
  FrameBits bits;
  std::uint32_t attempts = 0;  ///< arbitrations it took part in, the won one included
  /// The sender's tag of the frame (NetworkInterface::add, FrameSource), as SIL Kit's user
  /// context, but given to the receivers too: the vECU host carries the exact values of a
  /// quantized frame's signals this way.
  std::uint64_t user = 0;

  Duration response_time() const noexcept { return end - queued; }
  Duration queueing_delay() const noexcept { return arbitration_start - queued; }
};

enum class Layer : std::uint8_t { functional, protocol, driver };

/// Accepts a frame when (id & mask) == (filter id & mask) and the format matches.
struct AcceptanceFilter {
  enum class Format : std::uint8_t { standard, extended, any };
  std::uint32_t id = 0;
  std::uint32_t mask = 0;  ///< 0 = every identifier of the format
  Format format = Format::any;

  constexpr bool matches(CanId frame_id) const noexcept {
    if (format == Format::standard && frame_id.extended) return false;
    if (format == Format::extended && !frame_id.extended) return false;
    return (frame_id.value & mask) == (id & mask);
  }
  static constexpr AcceptanceFilter exact(CanId id) noexcept {
    return {id.value, id.extended ? CanId::max_extended : CanId::max_standard,
            id.extended ? Format::extended : Format::standard};
  }
};

/// Which frame a driver-layer MAC asks for.
struct MessageSelector {
  enum class Kind : std::uint8_t {
    any,      ///< whatever the device's queue gives first
    id,       ///< only this identifier (a mailbox dedicated to one id)
    highest,  ///< the highest-priority frame (lowest identifier)
    lowest,   ///< the lowest-priority frame
  };
  Kind kind = Kind::any;
  CanId id{};
};

/// Called with a transmission (reception or confirmation).
struct FrameHandler {
  void (*function)(void* context, const Transmission& transmission) = nullptr;
  void* context = nullptr;

  explicit operator bool() const noexcept { return function != nullptr; }
  void operator()(const Transmission& t) const { function(context, t); }
  /// Calls (object->*Method)(transmission).
  template <auto Method, class T>
  static FrameHandler member(T* object) noexcept {
    return {[](void* c, const Transmission& t) { (static_cast<T*>(c)->*Method)(t); }, object};
  }
};

/// Functional-layer reception: identifier, payload, time.
struct PduHandler {
  void (*function)(void* context, CanId id, std::span<const std::uint8_t> payload, TimePoint time) = nullptr;
  void* context = nullptr;

  explicit operator bool() const noexcept { return function != nullptr; }
  template <auto Method, class T>
  static PduHandler member(T* object) noexcept {
    return {[](void* c, CanId id, std::span<const std::uint8_t> p, TimePoint t) {
              (static_cast<T*>(c)->*Method)(id, p, t);
            },
            object};
  }
};

/// Driver layer: fills `frame` (and `queued`, preset to now, if the device knows when the
/// frame was queued in its own queue; `user`, preset to 0, with the frame's tag) with a frame
/// that fits `selector`, or returns false.
struct FrameSource {
  bool (*function)(void* context, MessageSelector selector, CanFrame& frame, TimePoint& queued,
                   std::uint64_t& user) = nullptr;
  void* context = nullptr;

  explicit operator bool() const noexcept { return function != nullptr; }
  /// A method (selector, frame, queued) or (selector, frame, queued, user).
  template <auto Method, class T>
  static FrameSource member(T* object) noexcept {
    return {[](void* c, MessageSelector s, CanFrame& f, TimePoint& q, std::uint64_t& u) {
              if constexpr (std::is_invocable_v<decltype(Method), T*, MessageSelector, CanFrame&, TimePoint&,
                                                std::uint64_t&>)
                return (static_cast<T*>(c)->*Method)(s, f, q, u);
              else
                return (static_cast<T*>(c)->*Method)(s, f, q);
            },
            object};
  }
};

/// A controller's error state changed (fault_confinement.hpp), or it recovered from bus-off:
/// the new state and the counters then.
struct ErrorStateChange {
  ErrorState state = ErrorState::active;
  int transmit_errors = 0;
  int receive_errors = 0;
  TimePoint time{};
};
struct ErrorStateHandler {
  void (*function)(void* context, const ErrorStateChange& change) = nullptr;
  void* context = nullptr;

  explicit operator bool() const noexcept { return function != nullptr; }
  void operator()(const ErrorStateChange& c) const { function(context, c); }
  template <auto Method, class T>
  static ErrorStateHandler member(T* object) noexcept {
    return {[](void* c, const ErrorStateChange& e) { (static_cast<T*>(c)->*Method)(e); }, object};
  }
};

struct DeviceOptions {
  Layer layer = Layer::protocol;
  std::vector<AcceptanceFilter> filters;  ///< empty: accept everything
  FrameHandler on_receive;                ///< protocol and driver layer
  PduHandler on_pdu;                      ///< functional layer
  FrameHandler on_confirm;                ///< every layer
  QueueConfig queue;                      ///< functional and protocol layer
  bool fd = false;                        ///< functional layer: send CAN FD frames
  bool brs = false;                       ///< functional layer: with bit rate switch
  FrameSource source;                     ///< driver layer (required)
  MessageSelector selector;               ///< driver layer
  /// Error handling of its controller (bus/README.md, "Error handling"): no automatic
  /// retransmission (a frame that loses arbitration or is destroyed is dropped), how it
  /// leaves bus-off, and who hears of its error state changes.
  bool single_shot = false;
  BusOffRecovery recovery = BusOffRecovery::automatic;
  ErrorStateHandler on_error_state;
};

}  // namespace vecusim::bus
