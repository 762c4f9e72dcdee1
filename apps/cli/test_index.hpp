// report.html of `vecusim test`: one self-contained page (inline CSS, no script) over the
// test cases: a table of the scenarios with their verdicts, then per scenario its checks
// with verdicts and messages, and relative links to the run's own report.html, summary.json
// and run.log in its folder (beside the page, as `vecusim test` writes them).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "test_suite.hpp"

namespace vecusim::cli {

/// `index_dir` is the folder the page goes into: the links to each run's files are made
/// relative to it, and only to files that exist.
std::string index_html(const std::vector<TestCaseResult>& results, const std::filesystem::path& index_dir);

}  // namespace vecusim::cli
