// The bits of a classical (CAN 2.0A/B) frame with exact stuffing: what frame_bits() gives
// for StuffingMode::exact. Internal to the bus library.
#pragma once

#include "vecusim/bus/bit_timing.hpp"
#include "vecusim/bus/can_frame.hpp"

namespace vecusim::bus::detail {

/// How the stuff bits of the region are counted: the same count by different instructions.
enum class StuffWalk {
  fastest,     ///< the fastest of the others this processor has
  byte_table,  ///< a chain of lookups, one per byte, in a table of states (any processor)
  byte_maps,   ///< byte maps composed in a tree with byte shuffles (x86-64 with SSSE3)
};

/// Whether this build and processor can count with `walk`.
bool available(StuffWalk walk) noexcept;

/// frame_bits(frame, StuffingMode::exact) for a valid classical frame.
FrameBits classical_exact_bits(const CanFrame& frame) noexcept;
/// The same with a given walk; `walk` must be available().
FrameBits classical_exact_bits(const CanFrame& frame, StuffWalk walk) noexcept;

}  // namespace vecusim::bus::detail
