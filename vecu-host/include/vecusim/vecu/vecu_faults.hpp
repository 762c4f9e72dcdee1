// [[fault]] kinds that hit a vECU (the keys, defaults and what counts as a firing are in
// vecu-host/README.md, "Faults"):
//
//   [[fault]]
//   name = "brake ECU hangs"
//   kind = "vecu-freeze"     # vecu-crash, vecu-freeze, vecu-reset, vecu-overrun
//   vecu = "brakes"          # required: a [[vecu]] of the scenario
//   from = "2s"
//   until = "2.05s"          # freeze and overrun only
//   # vecu-overrun: task = "Task_1ms" (a declared task with an execution time), factor = 3.0
//
// A fault acts inside the vECU's OS (task_scheduler.hpp), at simulated instants, and draws
// nothing: the same scenario gives the same faults. A vECU without faults pays one pointer
// test per timer event and per job with an execution time.
#pragma once

#include "vecusim/fault_section.hpp"

namespace vecusim::vecu {

/// vecu-crash, vecu-freeze, vecu-reset and vecu-overrun.
void register_vecu_fault_kinds(FaultSection& section);

}  // namespace vecusim::vecu
