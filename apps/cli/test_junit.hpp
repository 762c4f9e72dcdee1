// junit.xml of `vecusim test`, in the JUnit XML shape that Jenkins, GitLab and most CI
// servers read:
//
//   <testsuites name="vecusim" tests failures errors time>
//     <testsuite name="<scenario>" tests failures errors skipped time timestamp hostname>
//       <properties> scenario_file, trace_hash </properties>
//       <testcase name="<check>" classname="<scenario>" time>
//         <failure message="<first line>" type="<kind>">details</failure>   (or <error>)
//       </testcase> ...
//
// One testsuite per scenario, in the order given (sorted by path), one testcase per check in
// the order of its summary.json, then "golden"; a run that did not complete adds a
// testcase named after the scenario with an <error>. The time attributes are wall-clock
// seconds and timestamp the wall-clock start: they differ from run to run, the rest does not.
// A check is evaluated during its run and takes no time of its own (time="0"); its suite's
// time is the run's.
#pragma once

#include <string>
#include <vector>

#include "test_suite.hpp"

namespace vecusim::cli {

struct JunitOptions {
  std::string hostname;  ///< empty: no hostname attribute
};

std::string junit_xml(const std::vector<TestCaseResult>& results, const JunitOptions& options = {});

}  // namespace vecusim::cli
