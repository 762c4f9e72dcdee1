// Signal stimuli: the kernel's [[stimulus]] kinds, which drive a signal.
//
//   [[stimulus]]
//   name = "driver brakes"
//   kind = "ramp"                # set, step or ramp; keys in kernel/README.md, "Stimuli"
//   signal = "acc.brake_demand"  # required: "component.port", an input or an output
//   end_value = 1.0
//   from = "2s"
//   until = "2.5s"
//
// Where the value goes depends on what `signal` names:
//  - a connected input: a filter on its connection (SignalStore::add_filter), as a signal
//    fault does: the input reads the stimulus, its source is untouched;
//  - an output: a filter on every connection from it, so that every input it feeds reads
//    the stimulus; the output's own slot keeps what its producer writes (a recorder of the
//    output shows the producer's value, a recorder of an input the stimulus);
//  - an input without a source: the "stimuli" component writes it at every commit.
// So a stimulus acts at each macro step's commit, as a signal fault does (under
// Gauss-Seidel also at each write of the source): every component that steps at a time in
// its window sees it. Several stimuli (or stimuli and faults) on one signal apply in the
// order of their entries, each to what the one before it delivers; a stimulus replaces that
// value, so the last active one wins. [[fault]] comes after [[stimulus]]: a fault on a
// connection changes what a stimulus delivers, as a broken line would.
#pragma once

#include "vecusim/stimulus_section.hpp"

namespace vecusim {

/// set, step and ramp.
void register_signal_stimulus_kinds(StimulusSection& section);

}  // namespace vecusim
