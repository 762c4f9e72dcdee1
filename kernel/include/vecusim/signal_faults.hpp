// Signal faults: [[fault]] kinds that change what a connected input receives from its
// source while the fault is active, as a broken sensor line would. Outside the fault's
// window the connection is untouched, bit for bit.
//
//   [[fault]]
//   name = "wheel speed frozen"
//   kind = "signal-stuck"        # the kinds and their keys are in kernel/README.md, "Faults"
//   signal = "abs.wheel_speed"   # required: a connected input, "component.port", real or integer
//   value = 12.5
//   from = "2s"
//   until = "3s"
//
// The fault sits on the connection (SignalStore::add_filter): it changes the value at each
// delivery, under Jacobi at each macro step, under Gauss-Seidel also at each write of the
// source. Faults on one input apply in the order of their entries. `fired` counts the macro
// steps in which the fault changed the value.
#pragma once

#include "vecusim/fault_section.hpp"

namespace vecusim {

/// signal-stuck, signal-offset, signal-gain, signal-noise and signal-dropout.
void register_signal_fault_kinds(FaultSection& section);

}  // namespace vecusim
