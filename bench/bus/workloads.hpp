// The two defined bus workloads (README.md in this folder), as plain functions, so that the
// benchmarks and the one-shot runner (bus_run, for instruction counts under callgrind) run
// exactly the same code.
#pragma once

#include <cstdint>

#include "vecusim/time.hpp"

namespace vecusim::bus::bench {

struct W1Result {
  std::uint64_t frames = 0;
  TimePoint simulated{};
  std::uint64_t checksum = 0;
  std::uint64_t allocations = 0;  ///< after the warm-up (the first 10 ms)
};

/// W1, saturated in rounds: `nodes` nodes, stop after `frames` delivered frames.
W1Result run_w1(std::uint32_t nodes, std::uint64_t frames = 1'000'000);

struct W2Result {
  std::uint64_t frames = 0;
  double load = 0;
  Duration max_response_top8{0};
  std::uint64_t allocations = 0;  ///< after the warm-up (the first second)
};

/// W2, periodic: simulated over [0, stop). `error_every` = n > 0: every n-th frame on the
/// wire has a bit flipped (a bit error, an error frame and the retransmission).
W2Result run_w2(TimePoint stop, std::uint64_t error_every = 0);

/// Heap allocations of the process so far (the counter of the allocation tests).
std::uint64_t allocations_so_far() noexcept;

}  // namespace vecusim::bus::bench
