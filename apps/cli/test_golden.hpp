// Golden runs for `vecusim test --golden DIR`: DIR/<scenario name>/ holds the recorded
// files of a run that was accepted (signals.csv or signals.mf4, can_frames.csv), and a new
// run must give the same, within the tolerances its scenario declares in [golden]
// (vecusim/report/golden_settings.hpp). The signals are read row by row
// (report::SignalStream), so a long run costs no memory.
#pragma once

#include <filesystem>
#include <map>
#include <string>

#include "test_suite.hpp"
#include "vecusim/report/golden_settings.hpp"
#include "vecusim/time.hpp"

namespace vecusim::cli {

using report::GoldenSettings;
using report::read_golden_settings;

/// The files of a run that a golden run holds.
inline constexpr const char* golden_files[] = {"signals.csv", "signals.mf4", "can_frames.csv"};

/// Compares the run in `run_dir` with the golden run in `golden_dir`: a "golden" check that
/// passes, fails with the first difference of each signal (time, golden value, run value)
/// and of the frames, or is an error (no golden run there, a file that does not read).
CheckResult compare_golden(const std::filesystem::path& golden_dir, const std::filesystem::path& run_dir,
                           const GoldenSettings& settings);

/// Makes the run in `run_dir` the golden run: copies its golden_files into `golden_dir`
/// (created if needed) and removes those the run did not write. A "golden" check that
/// passes, saying what it wrote, or is an error when a file cannot be written.
CheckResult update_golden(const std::filesystem::path& golden_dir, const std::filesystem::path& run_dir);

}  // namespace vecusim::cli
