// Running many scenarios at once for `vecusim test`: each as a child process of the vecusim
// executable (`vecusim run FILE --out DIR --quiet`), at most `workers` at a time, each
// single-threaded. A run is a process of its own, so that one that crashes or leaks takes
// nothing else with it, and `run` supervises its simulation as always.
//
// Ctrl-C reaches the runs from the terminal: each ends cleanly as "interrupted", no new
// run starts, and run_all() returns once the running ones have ended. A SIGINT or SIGTERM
// sent to this process alone is passed on to the runs, a second one too, which ends them at
// once (as a second one ends `vecusim run`).
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace vecusim::cli {

struct RunJob {
  std::filesystem::path scenario;
  std::filesystem::path out;  ///< the run's result folder; the run's stdout and stderr go to out/run.log
  std::vector<std::string> overrides;
};

struct RunEnd {
  int exit_code = -1;       ///< the run's exit status, or -1 when a signal ended it (see signal)
  int signal = 0;           ///< the signal that ended the process, if one did
  bool started = true;      ///< false: not started (an interrupt came first, or the process could not start)
  std::string start_error;  ///< why it could not start
  double wall_time_s = 0;
  std::string started_at;  ///< ISO 8601 UTC
};

/// Called in this thread as each run ends, in the order they end; `index` is the job's.
using OnRunEnd = std::function<void(std::size_t index, const RunEnd& end)>;

/// Runs every job with `executable` (the vecusim binary), returns the signal that
/// interrupted them (0 if none). Jobs that an interrupt kept from starting are reported too,
/// with started = false.
int run_all(const std::filesystem::path& executable, const std::vector<RunJob>& jobs, unsigned workers,
            const OnRunEnd& on_end);

/// The name of the file in a run's folder that holds what it printed.
inline constexpr const char* run_log_name = "run.log";

/// Now, as ISO 8601 UTC without fractions ("2024-05-01T12:00:00").
std::string utc_timestamp_now();

}  // namespace vecusim::cli
