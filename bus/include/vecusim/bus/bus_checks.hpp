// The bus's [[check]] kinds (check_section.hpp), over the frames and error states of one
// CAN bus named by `bus`:
//
//   can-response    id (extended), max     every frame of the id that ends in the window
//                                          took at most `max` from queued to its end
//   can-deadline    (id)                   every frame of a declared periodic message ends
//                                          within its deadline (the message's `deadline`,
//                                          default its period), as the schedulability check
//   can-drops       (id)                   no frame dropped by a full transmit queue
//   can-error-state (node), allow          no node (or `node`) became error-passive or went
//                                          bus-off; allow = "error-passive" allows the first
//   bus-load        max, (window)          the load (the good frames' time on the wire over
//                                          the time) at most `max` (0 to 1): over the whole
//                                          window, or over every full `window` of time in it
//
// Frames are observed as they end (CanBus::add_observer), so a violation has the frame's
// time. The keys and messages are in bus/README.md, "Checks".
#pragma once

#include "vecusim/check_section.hpp"

namespace vecusim::bus {

void register_bus_check_kinds(CheckSection& section);

}  // namespace vecusim::bus
