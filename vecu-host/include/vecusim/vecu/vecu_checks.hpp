// The vECU host's [[check]] kinds (check_section.hpp), over the OS of one vECU named by
// `vecu`:
//
//   vecu-overrun     (task)                    no activation of a task (or of `task`) was
//                                              lost because the one before had not ended
//   vecu-executions  task | runnable, min, max a task ran (or a runnable, which runs once
//                                              at each end of its task's activation) from
//                                              `min` to `max` times in the window
//
// They read the task statistics the OS keeps (task_scheduler.hpp): overruns with their times,
// activations run to their end. The keys and messages are in vecu-host/README.md, "Checks".
#pragma once

#include "vecusim/check_section.hpp"

namespace vecusim::vecu {

void register_vecu_check_kinds(CheckSection& section);

}  // namespace vecusim::vecu
