// The [[check]] kind `within` (check_section.hpp): a value stays in a band around a
// reference, at every macro step in the window.
//
//   [[check]]
//   name = "SiL brake torque follows MiL"
//   kind = "within"
//   signal = "brakes.brake_torque_fl_nm"   # an expression: what is measured
//   reference_run = "golden/mil"            # a run folder (signals.mf4 or signals.csv), relative to the file
//   reference_signal = "brakes.brake_torque_fl_nm"   # its column; default: `signal`
//   # or: reference = "<expression>" over this run's signals
//   tolerance = 0.2                         # |signal - reference| <= tolerance + relative * |reference|
//   relative = 0.0                          # default 0
//
// A recorded reference is read when the scenario is built, and looked up at each step's
// time: the row of that time, or the straight line between the rows around it (a run with
// another macro step). Past its last row the check is an error: it cannot say.
// A violation is a run of steps outside the band, counted once at its first step.
#pragma once

#include "vecusim/check_section.hpp"

namespace vecusim::report {

void register_reference_check_kinds(CheckSection& section);

}  // namespace vecusim::report
