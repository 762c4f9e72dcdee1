// What `vecusim test` prints: a line per test case as it ends, a table of all at the end.
#pragma once

#include <string>
#include <vector>

#include "test_suite.hpp"

namespace vecusim::cli {

/// "PASS   name  (3 checks, 0.12 s)", or FAIL / ERROR with the first failing check's name
/// and message (or why the run did not complete); the further lines of a message that has
/// several (a scenario's load errors) follow, indented. Ends with a line feed.
std::string result_line(const TestCaseResult& result);

/// The table of every test case (scenario; its tests, as junit.xml counts them, passed,
/// failed and in error; verdict) and a line with the totals.
std::string results_table(const std::vector<TestCaseResult>& results);

}  // namespace vecusim::cli
