// What happens to a frame on the wire beyond its own bits: a bit that flips, a receiver that
// sees an error of its own, a frame a receiver never gets or gets late. The medium asks its
// DisturbanceSource at the SOF of every frame while one is installed (the fault injection of
// bus_faults.hpp installs one); without a source, frames go through untouched and the
// medium's fast path has no test for it.
//
// Bit-level disturbances follow ISO 11898-1 error detection (error_frame.hpp); the medium
// works out who detects what and when (detail/error_signalling). Which bits may be hit:
// corruptible_bits().
#pragma once

#include <cstdint>
#include <optional>

#include "vecusim/bus/can_frame.hpp"
#include "vecusim/bus/device.hpp"
#include "vecusim/time.hpp"

namespace vecusim::bus {

struct Disturbance {
  enum class Kind : std::uint8_t {
    none,
    /// Bit `bit` flips on the wire, for every node: the transmitter detects a bit error there,
    /// the receivers the error flag that follows (a stuff error).
    bit_flip,
    /// `receiver` alone sees a stuff error at bit `bit` (a local disturbance at its input).
    stuff_error,
    /// `receiver` alone computes a wrong CRC: it signals a CRC error after the ACK delimiter.
    crc_error,
    /// Abstract loss (no error frame): `receiver`, or every receiver when `all_receivers`,
    /// does not get the frame; the sender gets its confirmation.
    drop,
    /// Abstract delay: `receiver`, or every receiver, gets the frame `delay` after its end.
    delay,
  };
  Kind kind = Kind::none;
  int bit = 0;
  NodeIndex receiver{};
  bool all_receivers = false;
  Duration delay{0};
  std::uint32_t fault = 0;  ///< the source's tag (which fault): it comes back in BusError
};

/// Decides, at the frame's SOF, what happens to it. The Transmission has its frame, sender,
/// bits and arbitration start (not yet its end). Returns false for "nothing".
struct DisturbanceSource {
  bool (*function)(void* context, const Transmission& on_wire, Disturbance& out) = nullptr;
  void* context = nullptr;

  explicit operator bool() const noexcept { return function != nullptr; }
  template <auto Method, class T>
  static DisturbanceSource member(T* object) noexcept {
    return {[](void* c, const Transmission& t, Disturbance& d) { return (static_cast<T*>(c)->*Method)(t, d); }, object};
  }
};

/// The bits of a frame (positions from SOF, exact stuffing) that a bit_flip or stuff_error
/// may hit: after the arbitration field (where a flipped bit would be lost arbitration, not
/// an error) and at least 7 bits before the end of the dynamically stuffed region, so that
/// every node detects the error flag within it (error_frame.hpp). Nothing for a frame too
/// short to have such bits.
struct BitRange {
  int first = 0;
  int last = 0;  ///< included
};
std::optional<BitRange> corruptible_bits(const CanFrame& frame);

}  // namespace vecusim::bus
