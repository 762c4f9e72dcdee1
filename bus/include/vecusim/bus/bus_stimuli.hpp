// The bus module's [[stimulus]] kind (stimulus_section.hpp): can-send, a frame put on a bus
// at given times, or when a condition becomes true.
//
//   [[stimulus]]
//   name = "obd request"
//   kind = "can-send"
//   bus = "chassis"          # required: a CAN bus of the scenario
//   id = 0x7DF               # required; extended = true for a 29-bit identifier
//   data = "02 01 0D"        # hex bytes, as in [[bus.node.message]]; default: none
//   dlc = 3                  # optional: from the length of `data` (without data: zeros)
//   fd = false               # a CAN FD frame (on a can-fd bus), brs = bit rate switch
//   at = "10ms"              # one frame; or period = "100ms" with from / until: one
//                            # frame every period in the window; or when = "<condition>"
//
// The stimulus sends from a protocol-layer device of its own, "stimulus/<name>", attached to
// the bus after every other device (so that it renumbers none of them). A frame is queued
// at its time in Phase::ecu, as a traffic generator's, and goes through arbitration as any
// frame: on an idle bus its SOF is the time it was queued. With `when`, it sends one frame
// at the trigger (one macro step after the condition became true) or, with `period`, one
// every period from the trigger on until one macro step after the condition became false.
#pragma once

#include "vecusim/stimulus_section.hpp"

namespace vecusim::bus {

/// can-send.
void register_bus_stimulus_kinds(StimulusSection& section);

}  // namespace vecusim::bus
