// What a bus is: its name, classical or CAN FD, bit rates, how stuff bits count, and whether
// frames take time at all. Fixed when the bus is made.
#pragma once

#include <cstdint>
#include <string>

#include "vecusim/bus/bit_timing.hpp"

namespace vecusim::bus {

enum class BusTiming : std::uint8_t {
  exact,  ///< every frame takes its bits on the wire (bit_timing.hpp)
  ideal,  ///< no bus time: frames end in the instant they were queued, in arbitration order
};

struct BusConfig {
  std::string name = "can";
  bool fd = false;  ///< a CAN FD bus: FD frames allowed (a classical bus refuses them)
  BitRates rates;
  StuffingMode stuffing = StuffingMode::exact;
  BusTiming timing = BusTiming::exact;
  /// Every frame is acknowledged even when no other node is there to do it (a test set-up
  /// with one sender and a logger that listens only). Off: a lone sender gets an ACK error
  /// on every attempt, as on a real bus.
  bool ideal_acknowledge = false;
  /// Ideal timing: the most frames one instant may carry before the bus reports a livelock.
  std::uint64_t ideal_burst_limit = 1'000'000;
};

}  // namespace vecusim::bus
