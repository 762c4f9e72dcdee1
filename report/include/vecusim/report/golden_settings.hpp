// What a scenario says of its golden run (`vecusim test --golden DIR`): how close a new
// run's recorded files must be to those of the run that was accepted.
//
//   [golden]
//   tolerance = 1e-9                  # absolute, for every signal not listed below; default 0
//   frames = "exact"                  # can_frames.csv: "exact" (default) or "ignore"
//   frame_time_tolerance = "10us"     # or: its time columns (t_queued, t_arb_start, t_end) may
//                                     # differ by this much; every other column is exact
//   [golden.signals]
//   "ego.speed_mps" = 0.01            # absolute tolerance of one signal
//
// Runs are deterministic, so the default is exact: a difference means the behaviour changed.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <string_view>

#include "vecusim/config.hpp"
#include "vecusim/scenario.hpp"
#include "vecusim/time.hpp"

namespace vecusim::report {

struct GoldenSettings {
  double tolerance = 0;
  std::map<std::string, double, std::less<>> signal_tolerances;
  bool compare_frames = true;
  Duration frame_time_tolerance{0};

  double tolerance_of(std::string_view signal) const;
};

/// The scenario's [golden] table, checked key by key (errors located, as the scenario
/// builder's: bad_scenario); the defaults when it has none.
GoldenSettings read_golden_settings(const Scenario& scenario);
GoldenSettings read_golden_settings(const ConfigTable& golden);

/// [golden] for the scenario builder: checked with the rest of the scenario (`vecusim
/// check`), used by `vecusim test` only.
std::unique_ptr<SectionBuilder> golden_section();

}  // namespace vecusim::report
