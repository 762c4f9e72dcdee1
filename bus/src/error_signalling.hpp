// Who detects what, and where, when a frame is disturbed (ISO 11898-1 error detection and
// signalling): from the frame's wire bits, the disturbance and every node's error state, the
// first detection, each node's detection after it, the error frame on the wire (the
// superposed flags of error_frame.hpp) and each node's view of it for fault confinement.
//
// Conventions (bus/README.md, "Error handling"):
//  - a bit flip is seen by every node; the transmitter detects a bit error at the flipped
//    bit, the receivers a stuff error where their run of equal bits, the flipped bit and the
//    transmitter's flag included, reaches 6;
//  - a receiver's own stuff error: the transmitter detects a bit error at the first bit of
//    the receiver's active flag where it sends recessive, the other receivers a stuff error
//    as above;
//  - a receiver's CRC error is signalled from the first EOF bit, which the transmitter and
//    the other receivers, expecting a recessive EOF, detect as a form error there;
//  - no node to acknowledge: the transmitter detects an ACK error in the ACK slot;
//  - an error-passive receiver's own error (stuff or CRC) leaves the bus recessive: the frame
//    goes on for everyone else, and that receiver misses it.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "vecusim/bus/bit_timing.hpp"
#include "vecusim/bus/bus_error.hpp"
#include "vecusim/bus/disturbance.hpp"
#include "vecusim/bus/error_frame.hpp"

namespace vecusim::bus::detail {

/// One node's part (by node index).
struct NodeOutcome {
  bool takes_part = false;  ///< on the bus and not bus-off
  bool detects = false;     ///< it detects an error (every node that takes part does, when error)
  ErrorKind kind = ErrorKind::bit;
  int bit = 0;
  NodeErrorFlag view{};           ///< its view of the error frame (bits after the first detection)
  bool dominant_in_flag = false;  ///< a dominant bit came during its (passive) flag
};

struct ErrorOutcome {
  bool error_frame = false;   ///< an error frame on the wire: the frame is destroyed
  bool silent_error = false;  ///< an error-passive receiver's own error: the frame goes on
  std::uint32_t first_detector = 0;
  ErrorKind kind = ErrorKind::bit;
  int first_bit = 0;
  ErrorFrameBits bits;  ///< suspend left 0
  std::vector<NodeOutcome> nodes;
};

/// What happens to `frame` (sent by `sender`, with `bits` as the medium counts them) under
/// `disturbance` (Kind::none, or a bit-level kind), with the nodes in `states` (by node index;
/// `present[i]` false: not taking part). `acknowledged`: some node acknowledges (another node
/// takes part, or the bus acknowledges ideally). Writes `out` (its vector reused).
void resolve(ErrorOutcome& out, const CanFrame& frame, const FrameBits& bits, std::uint32_t sender,
             std::span<const ErrorState> states, std::span<const std::uint8_t> present, const Disturbance& disturbance,
             bool acknowledged);

}  // namespace vecusim::bus::detail
