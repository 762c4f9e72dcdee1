// Finding the test cases of `vecusim test PATH...`: every scenario file with a top-level
// [[check]] array, looked at with its includes merged (a scenario may take its checks from
// an included file).
//
// A file named on the command line must load (else its located message, bad_scenario); a
// *.toml file found in a folder (recursively, hidden folders left out) is a test case when
// it has checks and a [simulation] table after its includes are merged: a file without one
// is a part that others include. A found file that does not load is a test case when its
// own text declares [[check]] (its load error is then its result) and is left out
// otherwise (it may be any other TOML file). --set overrides are applied after that
// decision: a scenario they do not fit is an error of its own.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace vecusim::cli {

struct TestScenario {
  std::filesystem::path file;
  std::string name;                       ///< [simulation] name, or the file's stem when it does not load
  std::optional<std::string> load_error;  ///< the loader's message for a found file that does not load
};

/// Sorted by path. Throws vecusim::Error: bad_value for a PATH that does not exist or a
/// PATH that yields no scenario with checks, bad_scenario for a named file that does not
/// load or two test cases with the same name (their results would share a folder).
std::vector<TestScenario> collect_test_scenarios(const std::vector<std::filesystem::path>& paths,
                                                 const std::vector<std::string>& overrides);

}  // namespace vecusim::cli
