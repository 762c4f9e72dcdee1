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
  bool disconnected = false;   // the medium is cut: every node is alone (counts as not plain)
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
