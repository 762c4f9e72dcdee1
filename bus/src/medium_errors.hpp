// The medium's error-handling state (error_handling.cpp), made when a bus first needs it, so
// that a bus on which no frame can fail carries none of it.
#pragma once

#include <cstdint>
#include <map>
#include <vector>

#include "error_signalling.hpp"
#include "vecusim/bus/bus_error.hpp"
#include "vecusim/bus/disturbance.hpp"
#include "vecusim/event.hpp"

namespace vecusim::bus::detail {

/// A bus-off node counting the recessive sequences of rule l.
struct Recovering {
  std::uint32_t node = 0;
  TimePoint count_from = TimePoint::min();  // sequences count from here at the earliest
};

/// A frame to hand to its receivers later (Disturbance::delay).
struct DelayedDelivery {
  Transmission frame;
  NodeIndex receiver;
  bool all_receivers = false;
};

/// A node's part while the medium is stuck dominant: its detection, then rule b (a
/// receiver) and rule f every 8 bits after its flag, each at its time.
struct StuckNode {
  std::uint32_t node = 0;
  NodeRole role = NodeRole::receiver;
  ErrorKind kind = ErrorKind::stuff;
  int bit = 0;              // where it detected, from SOF
  TimePoint detected{};     // end of that bit
  TimePoint flag_end{};     // end of its 6-bit flag
  TimePoint next{};         // its next counting step
  int stage = 0;            // 0: detection, 1: rule b, 2: rule f
  std::int64_t octets = 0;  // rule f steps so far
  bool done = false;        // bus-off, or nothing left to count
};

struct MediumErrors {
  // Per node, by index
  std::vector<ErrorState> states;      // at the SOF of the frame on the wire
  std::vector<std::uint8_t> present;   // takes part: on the bus and not bus-off
  std::vector<std::uint8_t> off_bus;   // left the bus (a fault)
  std::vector<std::uint8_t> excluded;  // does not get the frame being delivered
  std::vector<NodeErrorView> views;

  // The frame on the wire
  Disturbance disturbance;
  ErrorOutcome outcome;
  bool error = false;   // it ends in an error frame
  bool silent = false;  // an error-passive receiver's own error
  TimePoint flag_start{};

  std::vector<std::uint32_t> single_shot;  // nodes with single-shot controllers
  std::vector<Recovering> recovering;
  // Start of the bus's present run of recessive bits (valid while the bus is idle).
  TimePoint recessive_since{};
  EventId recovery_event{};
  std::vector<std::pair<std::uint32_t, TimePoint>> suspended;  // node, end of its suspension
  std::multimap<TimePoint, DelayedDelivery> delayed;

  BusErrorCounts counts;

  // What lets a frame skip the loops over the nodes (the common case, even with faults on):
  // every node error-active and on the bus (then `states` and `present` hold just that), and
  // no node with a counter above 0 (then a good frame changes no counter).
  std::uint32_t not_plain = 0;  // nodes not error-active, or off the bus
  std::uint32_t off_bus_count = 0;
  bool disconnected = false;  // the medium is cut: every node is alone (counts as not plain)
  // Stuck dominant
  bool stuck = false;
  bool stuck_pending = false;  // from the end of the frame or error frame on the wire
  bool stuck_frame = false;    // a frame was destroyed by it
  TimePoint stuck_since{};
  std::vector<StuckNode> stuck_nodes;
  EventId stuck_tick{};
  bool counting = false;       // some node may have TEC or REC above 0
  Duration recessive_tail{0};  // 11 nominal bit times (error_handling.cpp), worked out once

  void resize(std::size_t n) {
    states.resize(n, ErrorState::active);
    present.resize(n, 1);
    off_bus.resize(n, 0);
    excluded.resize(n, 0);
    views.resize(n);
    counts.nodes.resize(n);
  }
};

}  // namespace vecusim::bus::detail
