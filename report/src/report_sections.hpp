// The sections of report.html drawn from a run's data files, each read as a stream and
// reduced to what its charts draw while it is read, so that the page of a run of hours needs
// no more memory than that of a minute.
#pragma once

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "vecusim/report/run_report.hpp"

namespace vecusim::report {

/// The signals over time, from the folder's signals.mf4 or signals.csv (one pass).
std::string signals_section(const std::filesystem::path& dir, const RunReportOptions& options);

/// Bus load and response-time histograms from can_frames.csv (two passes: the first finds
/// the ids, their frame counts and value ranges, the second counts into the bins).
std::string frames_section(const std::filesystem::path& file, const nlohmann::json& summary,
                           const RunReportOptions& options);

/// Faults and CAN error states from summary.json ("faults", "buses.<bus>.errors"): a
/// timeline and tables; empty when the run had neither.
std::string faults_section(const nlohmann::json& summary);

}  // namespace vecusim::report
