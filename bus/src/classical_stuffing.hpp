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

/// One walk's counters, one per format and data length: each a function of its own, so
/// that every shift and table position in it is a constant. The table is indexed by the
/// fields as they are (format, remote, DLC), so that choosing the counter takes no test:
/// the entries of a remote frame or a DLC over 8 are those of the length it sends.
struct ClassicalCounters {
  using Counter = FrameBits (*)(const CanFrame&) noexcept;
  Counter by[2][2][16];  ///< [extended][remote][dlc]

  FrameBits operator()(const CanFrame& f) const noexcept {
    return by[f.id.extended ? 1 : 0][f.remote ? 1 : 0][f.dlc & 0x0Fu](f);
  }
};

/// The counters of `walk`, which must be available().
const ClassicalCounters& classical_counters(StuffWalk walk) noexcept;

/// frame_bits(frame, StuffingMode::exact) for a valid classical frame. Inline: this is the
/// bus's count of every classical frame, and the call through the table is all it takes.
inline FrameBits classical_exact_bits(const CanFrame& frame) noexcept {
  static const ClassicalCounters& fastest = classical_counters(StuffWalk::fastest);
  return fastest(frame);
}
/// The same with a given walk; `walk` must be available().
inline FrameBits classical_exact_bits(const CanFrame& frame, StuffWalk walk) noexcept {
  return classical_counters(walk)(frame);
}

}  // namespace vecusim::bus::detail
