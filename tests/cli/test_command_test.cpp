// vecusim test: scenarios with [[check]] tables as test cases. The parts (reading a run's
// summary, junit.xml, report.html, golden runs, finding the scenarios, the parallel runs)
// are tested on handmade run folders; the command itself on the scenarios of
// tests/cli/test_cases (its README says what each is for).
#include <chrono>
#include <fstream>
#include <regex>
#include <set>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli_process.hpp"
#include "test_collect.hpp"
#include "test_console.hpp"
#include "test_golden.hpp"
#include "test_index.hpp"
#include "test_junit.hpp"
#include "test_runner.hpp"
#include "test_suite.hpp"
#include "vecusim/error.hpp"
#include "vecusim/scenario.hpp"

namespace vecusim::test {
namespace {

using cli::CheckResult;
using cli::TestCaseResult;

const std::filesystem::path cases_dir = std::filesystem::path(VECUSIM_SOURCE_DIR) / "tests/cli/test_cases";
const std::filesystem::path junit_schema = std::filesystem::path(VECUSIM_SOURCE_DIR) / "tests/cli/junit.xsd";

void write(const std::filesystem::path& file, const std::string& text) {
  std::filesystem::create_directories(file.parent_path());
  std::ofstream(file, std::ios::binary) << text;
}

ProcessResult validate_junit(const std::filesystem::path& xml) {
  return run_command(fmt::format("xmllint --noout --schema '{}' '{}'", junit_schema.string(), xml.string()));
}

// The value of an XPath expression over `xml`, as xmllint prints it.
std::string xpath(const std::filesystem::path& xml, const std::string& expression) {
  std::string value = run_command(fmt::format("xmllint --xpath \"{}\" '{}'", expression, xml.string())).out;
  if (!value.empty() && value.back() == '\n') value.pop_back();  // xmllint ends what it prints with one
  return value;
}

nlohmann::json check_json(const std::string& name, const std::string& verdict, const std::string& message = "",
                          std::vector<double> times = {}, std::uint64_t violations = 0) {
  return {{"name", name},
          {"kind", "always"},
          {"verdict", verdict},
          {"message", message},
          {"violations", violations},
          {"first_violation_s", times.empty() ? nlohmann::json(nullptr) : nlohmann::json(times.front())},
          {"violation_times_s", times},
          {"reads", {"x.y"}}};
}

std::string summary_text(const std::vector<nlohmann::json>& checks, const std::string& status = "ok",
                         const std::string& message = "") {
  nlohmann::json s = {{"scenario", "s"}, {"status", status}, {"trace_hash", "abc123"}, {"checks", checks}};
  if (!message.empty()) s["message"] = message;
  return s.dump(2);
}

TestCaseResult from_summary(const std::string& name, const std::string& text) {
  TestCaseResult r;
  r.scenario = name;
  r.file = "configs/" + name + ".toml";
  cli::read_summary(text, r);
  return r;
}

// Three test cases: one passes, one fails, one could not run.
std::vector<TestCaseResult> three_results() {
  std::vector<TestCaseResult> results;
  results.push_back(from_summary("good", summary_text({check_json("a", "pass"), check_json("b", "pass")})));
  results.push_back(from_summary(
      "bad", summary_text({check_json("c", "pass"),
                           check_json("d", "fail", "at 1.5 s: x.y = -3 (2 violations)", {1.5, 2.25}, 2)})));
  TestCaseResult broken;
  broken.scenario = "broken";
  broken.file = "configs/broken.toml";
  broken.run_error = "broken.toml:3:1: error: one\nbroken.toml:4:1: error: two";
  results.push_back(broken);
  for (auto& r : results) {
    r.wall_time_s = 0.5;
    r.started_at = "2024-05-01T12:00:00";
  }
  return results;
}

// ---- summary.json -------------------------------------------------------------------------

TEST(TestSummary, ChecksKeepTheirOrderVerdictsAndMessages) {
  const TestCaseResult r = from_summary(
      "s", summary_text({check_json("first", "pass"), check_json("second", "fail", "at 1.5 s: x.y = -3", {1.5, 2}, 2),
                         check_json("third", "error", "the run ended before 'at'")}));
  ASSERT_EQ(r.checks.size(), 3u);
  EXPECT_EQ(r.checks[0].name, "first");
  EXPECT_EQ(r.checks[0].kind, "always");
  EXPECT_EQ(r.checks[0].verdict, Verdict::pass);
  EXPECT_EQ(r.checks[1].verdict, Verdict::fail);
  EXPECT_EQ(r.checks[1].message, "at 1.5 s: x.y = -3");
  EXPECT_EQ(r.checks[1].details, "violations at 1.5 s, 2 s");
  EXPECT_EQ(r.checks[2].verdict, Verdict::error);
  EXPECT_FALSE(r.run_error);
  EXPECT_EQ(r.trace_hash, "abc123");
  EXPECT_EQ(r.verdict(), Verdict::error);
  const cli::Tally t = cli::tally(r);
  EXPECT_EQ(t.passed, 1u);
  EXPECT_EQ(t.failed, 1u);
  EXPECT_EQ(t.errors, 1u);
}

TEST(TestSummary, ViolationTimesSaySoWhenOnlyTheFirstAreKept) {
  const TestCaseResult r = from_summary("s", summary_text({check_json("c", "fail", "m", {1, 2}, 250)}));
  EXPECT_EQ(r.checks[0].details, "violations at 1 s, 2 s (the first 2 of 250)");
}

TEST(TestSummary, AFailedRunIsAnErrorOfItsOwnBesideItsChecks) {
  const TestCaseResult r =
      from_summary("s", summary_text({check_json("c", "pass")}, "failed", "component failed at t=5ms: boom"));
  ASSERT_TRUE(r.run_error);
  EXPECT_EQ(*r.run_error, "the run failed: component failed at t=5ms: boom");
  EXPECT_EQ(r.checks.size(), 1u);
  EXPECT_EQ(r.verdict(), Verdict::error);
  EXPECT_EQ(cli::tally(r).total(), 2u);
}

TEST(TestSummary, ASummaryThatSaysNothingOfChecksIsAnError) {
  nlohmann::json no_checks = {{"status", "ok"}};
  EXPECT_EQ(*from_summary("s", no_checks.dump()).run_error,
            "the run's summary.json has no \"checks\" (this vecusim does not evaluate [[check]])");
  EXPECT_EQ(*from_summary("s", "{ not json").run_error, "the run's summary.json is not a JSON object");
  const TestCaseResult odd = from_summary("s", summary_text({check_json("c", "maybe")}));
  EXPECT_EQ(odd.checks[0].verdict, Verdict::error);
  EXPECT_EQ(odd.checks[0].message,
            "summary.json gives this check the verdict 'maybe', which is not pass, fail or error");
}

// ---- junit.xml ----------------------------------------------------------------------------

TEST(TestJunit, CountsOutcomesAndOrderAsCiServersReadThem) {
  const auto dir = fresh_dir("junit-counts");
  const auto xml = dir / "junit.xml";
  write(xml, cli::junit_xml(three_results(), {"build-host"}));
  const ProcessResult valid = validate_junit(xml);
  EXPECT_EQ(valid.exit_code, 0) << valid.out;

  EXPECT_EQ(xpath(xml, "string(/testsuites/@name)"), "vecusim");
  EXPECT_EQ(xpath(xml, "string(/testsuites/@tests)"), "5");
  EXPECT_EQ(xpath(xml, "string(/testsuites/@failures)"), "1");
  EXPECT_EQ(xpath(xml, "string(/testsuites/@errors)"), "1");
  EXPECT_EQ(xpath(xml, "string(/testsuites/@time)"), "1.500");
  EXPECT_EQ(xpath(xml, "count(//testsuite)"), "3");
  EXPECT_EQ(xpath(xml, "string(//testsuite[1]/@name)"), "good");
  EXPECT_EQ(xpath(xml, "string(//testsuite[2]/@name)"), "bad");
  EXPECT_EQ(xpath(xml, "string(//testsuite[2]/@tests)"), "2");
  EXPECT_EQ(xpath(xml, "string(//testsuite[2]/@failures)"), "1");
  EXPECT_EQ(xpath(xml, "string(//testsuite[2]/@timestamp)"), "2024-05-01T12:00:00");
  EXPECT_EQ(xpath(xml, "string(//testsuite[2]/@hostname)"), "build-host");
  EXPECT_EQ(xpath(xml, "string(//testsuite[2]/properties/property[@name='scenario_file']/@value)"), "configs/bad.toml");
  EXPECT_EQ(xpath(xml, "string(//testsuite[2]/properties/property[@name='trace_hash']/@value)"), "abc123");
  EXPECT_EQ(xpath(xml, "string(//testsuite[2]/testcase[2]/@name)"), "d");
  EXPECT_EQ(xpath(xml, "string(//testsuite[2]/testcase[2]/@classname)"), "bad");
  EXPECT_EQ(xpath(xml, "string(//testsuite[2]/testcase[2]/failure/@message)"), "at 1.5 s: x.y = -3 (2 violations)");
  EXPECT_EQ(xpath(xml, "string(//testsuite[2]/testcase[2]/failure/@type)"), "always");
  EXPECT_EQ(xpath(xml, "string(//testsuite[2]/testcase[2]/failure)"),
            "at 1.5 s: x.y = -3 (2 violations)\nviolations at 1.5 s, 2.25 s");
  EXPECT_EQ(xpath(xml, "count(//testsuite[1]//failure | //testsuite[1]//error)"), "0");
  // A scenario that could not run: one testcase named after it, with the whole message.
  EXPECT_EQ(xpath(xml, "string(//testsuite[3]/testcase/@name)"), "broken");
  EXPECT_EQ(xpath(xml, "string(//testsuite[3]/testcase/error/@message)"), "broken.toml:3:1: error: one");
  EXPECT_EQ(xpath(xml, "string(//testsuite[3]/testcase/error)"),
            "broken.toml:3:1: error: one\nbroken.toml:4:1: error: two");
}

TEST(TestJunit, TheSchemaRefusesWhatCiServersCannotRead) {
  const auto dir = fresh_dir("junit-schema");
  std::string text = cli::junit_xml(three_results());
  write(dir / "good.xml", text);
  EXPECT_EQ(validate_junit(dir / "good.xml").exit_code, 0);
  // A testsuite without its count, a testcase without its name: both refused.
  write(dir / "no_tests.xml",
        std::regex_replace(text, std::regex("<testsuite name=\"good\" tests=\"2\""), "<testsuite name=\"good\""));
  EXPECT_NE(validate_junit(dir / "no_tests.xml").exit_code, 0);
  write(dir / "no_name.xml", std::regex_replace(text, std::regex("<testcase name=\"a\""), "<testcase"));
  EXPECT_NE(validate_junit(dir / "no_name.xml").exit_code, 0);
}

TEST(TestJunit, ControlCharactersInMessagesStayWellFormed) {
  std::vector<TestCaseResult> results(1);
  results[0].scenario = "s";
  results[0].checks.push_back({"c", "always", Verdict::fail, "colour \x1b[31mred\x1b[0m", "", 0});
  const auto dir = fresh_dir("junit-control");
  write(dir / "junit.xml", cli::junit_xml(results));
  EXPECT_EQ(validate_junit(dir / "junit.xml").exit_code, 0);
  EXPECT_EQ(xpath(dir / "junit.xml", "string(//failure/@message)"), "colour \\x1b[31mred\\x1b[0m");
}

// ---- report.html and the console ----------------------------------------------------------

TEST(TestIndex, ListsEveryScenarioWithItsChecksAndLinksToItsOwnFiles) {
  const auto dir = fresh_dir("index");
  std::vector<TestCaseResult> results = three_results();
  results[0].run_dir = dir / "good";
  results[1].run_dir = dir / "bad";
  results[1].checks[1].message = "x.y < 0 & more";
  write(dir / "good" / "report.html", "");
  write(dir / "good" / "summary.json", "{}");
  write(dir / "bad" / "summary.json", "{}");
  const std::string page = cli::index_html(results, dir);
  EXPECT_NE(page.find("<a href=\"good/report.html\">report.html</a>"), std::string::npos) << page;
  EXPECT_NE(page.find("<a href=\"good/summary.json\">summary.json</a>"), std::string::npos);
  EXPECT_NE(page.find("<a href=\"bad/summary.json\">summary.json</a>"), std::string::npos);
  EXPECT_EQ(page.find("bad/report.html"), std::string::npos) << "no link to a file that is not there";
  EXPECT_NE(page.find("x.y &lt; 0 &amp; more"), std::string::npos);
  EXPECT_NE(page.find("broken.toml:4:1: error: two"), std::string::npos);
  EXPECT_NE(page.find("<span class=\"v fail\">fail</span> bad</h2>"), std::string::npos);
  EXPECT_EQ(page.find("<script"), std::string::npos);
  EXPECT_EQ(page.find("http"), std::string::npos) << "self-contained: nothing from elsewhere";
}

TEST(TestConsole, ALinePerTestCaseWithWhatFailedFirst) {
  const std::vector<TestCaseResult> results = three_results();
  EXPECT_EQ(cli::result_line(results[0]), "PASS   good  (2 checks, 0.50 s)\n");
  EXPECT_EQ(cli::result_line(results[1]),
            "FAIL   bad  (2 checks, 1 failed, 0.50 s): d: at 1.5 s: x.y = -3 (2 violations)\n");
  EXPECT_EQ(cli::result_line(results[2]),
            "ERROR  broken  (0.50 s): broken.toml:3:1: error: one\n"
            "       broken.toml:4:1: error: two\n");
  EXPECT_EQ(cli::results_table(results),
            "scenario   tests  passed  failed   error  verdict\n"
            "good           2       2       0       0  PASS\n"
            "bad            2       1       1       0  FAIL\n"
            "broken         1       0       0       1  ERROR\n"
            "3 scenarios: 1 passed, 1 failed, 1 error\n");
}

// ---- golden runs --------------------------------------------------------------------------

const std::string signals_csv =
    "time_s,a.y,b.y\n"
    "0,0,10\n"
    "0.001,1,10\n"
    "0.002,2,10\n"
    "0.003,3,10\n";

const std::string frames_csv =
    "bus,sender,id,extended,fd,brs,dlc,data,t_queued,t_arb_start,t_end,bits,stuff_bits,attempts\n"
    "can,n,0x120,0,0,0,2,0000,0,0,0.000136,68,5,1\n"
    "can,n,0x120,0,0,0,2,0100,0.001,0.001,0.001136,68,5,1\n";

std::filesystem::path make_run(const std::filesystem::path& dir, const std::string& signals,
                               const std::string& frames = frames_csv) {
  std::filesystem::create_directories(dir);
  if (!signals.empty()) write(dir / "signals.csv", signals);
  if (!frames.empty()) write(dir / "can_frames.csv", frames);
  write(dir / "summary.json", "{}");
  return dir;
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return at == std::string::npos ? text : text.replace(at, from.size(), to);
}

TEST(TestGolden, UpdateMakesTheRunTheGoldenRun) {
  const auto dir = fresh_dir("golden-update");
  const auto run = make_run(dir / "run", signals_csv, "");
  write(dir / "golden" / "can_frames.csv", frames_csv);  // of an older golden run that had frames
  const CheckResult c = cli::update_golden(dir / "golden", run);
  EXPECT_EQ(c.verdict, Verdict::pass) << c.message;
  EXPECT_EQ(c.name, "golden");
  EXPECT_EQ(read_file(dir / "golden" / "signals.csv"), signals_csv);
  EXPECT_FALSE(std::filesystem::exists(dir / "golden" / "can_frames.csv"));
  EXPECT_FALSE(std::filesystem::exists(dir / "golden" / "summary.json"));
  EXPECT_EQ(c.message,
            fmt::format("golden run updated in {}: signals.csv (removed: can_frames.csv)", (dir / "golden").string()));
  EXPECT_EQ(cli::compare_golden(dir / "golden", run, {}).verdict, Verdict::pass);
}

TEST(TestGolden, UpdateOfARunWithoutRecordingsIsAnError) {
  const auto dir = fresh_dir("golden-nothing");
  const CheckResult c = cli::update_golden(dir / "golden", make_run(dir / "run", "", ""));
  EXPECT_EQ(c.verdict, Verdict::error);
}

TEST(TestGolden, TheSameRunPasses) {
  const auto dir = fresh_dir("golden-same");
  const CheckResult c =
      cli::compare_golden(make_run(dir / "golden", signals_csv), make_run(dir / "run", signals_csv), {});
  EXPECT_EQ(c.verdict, Verdict::pass) << c.message << c.details;
  EXPECT_EQ(c.kind, "golden");
  EXPECT_EQ(c.message, "the same as the golden run: 4 samples of 2 signals, 2 frames");
}

TEST(TestGolden, AChangedValueFailsWithItsFirstDifference) {
  const auto dir = fresh_dir("golden-changed");
  const auto golden = make_run(dir / "golden", signals_csv);
  const auto run =
      make_run(dir / "run", replaced(replaced(signals_csv, "0.002,2,", "0.002,2.5,"), "0.003,3,", "0.003,3.5,"));
  const CheckResult c = cli::compare_golden(golden, run, {});
  EXPECT_EQ(c.verdict, Verdict::fail);
  EXPECT_EQ(c.message, "a.y: at 0.002 s: golden 2, run 2.5 (differs by 0.5, tolerance 0); 2 of 4 samples differ");
  EXPECT_EQ(c.details, "") << "one difference: the message says it all";
}

TEST(TestGolden, TolerancesForEverySignalAndForOne) {
  const auto dir = fresh_dir("golden-tolerance");
  const auto golden = make_run(dir / "golden", signals_csv);
  const auto run = make_run(
      dir / "run", replaced(replaced(signals_csv, "0.001,1,10", "0.001,1.001,10"), "0.003,3,10", "0.003,3,10.2"));
  cli::GoldenSettings settings;
  settings.tolerance = 0.01;
  const CheckResult within_for_a = cli::compare_golden(golden, run, settings);
  EXPECT_EQ(within_for_a.verdict, Verdict::fail);
  EXPECT_EQ(within_for_a.message,
            "b.y: at 0.003 s: golden 10, run 10.2 (differs by 0.1999999999999993, tolerance 0.01); 1 of 4 samples "
            "differ");
  settings.signal_tolerances["b.y"] = 0.5;
  EXPECT_EQ(cli::compare_golden(golden, run, settings).verdict, Verdict::pass);
}

TEST(TestGolden, TheEarliestDifferenceIsTheMessageAndEverySignalHasItsLine) {
  const auto dir = fresh_dir("golden-earliest");
  const auto golden = make_run(dir / "golden", signals_csv);
  const auto run =
      make_run(dir / "run", replaced(replaced(signals_csv, "0.003,3,10", "0.003,4,10"), "0.001,1,10", "0.001,1,11"));
  const CheckResult c = cli::compare_golden(golden, run, {});
  EXPECT_EQ(c.message,
            "b.y: at 0.001 s: golden 10, run 11 (differs by 1, tolerance 0); 1 of 4 samples differ (and 1 more "
            "differences)");
  EXPECT_EQ(c.details,
            "a.y: at 0.003 s: golden 3, run 4 (differs by 1, tolerance 0); 1 of 4 samples differ\n"
            "b.y: at 0.001 s: golden 10, run 11 (differs by 1, tolerance 0); 1 of 4 samples differ");
}

TEST(TestGolden, OtherSignalsOrSamplesFail) {
  const auto dir = fresh_dir("golden-shape");
  const auto golden = make_run(dir / "golden", signals_csv);
  const CheckResult renamed =
      cli::compare_golden(golden, make_run(dir / "renamed", replaced(signals_csv, "b.y", "c.y")), {});
  EXPECT_EQ(renamed.verdict, Verdict::fail);
  EXPECT_EQ(renamed.details,
            "b.y: in the golden run, not recorded by this run\nc.y: recorded by this run, not in the golden run");
  const CheckResult shorter =
      cli::compare_golden(golden, make_run(dir / "shorter", replaced(signals_csv, "0.003,3,10\n", "")), {});
  EXPECT_EQ(shorter.message, "the golden run has 4 samples, this run 3");
  const CheckResult shifted =
      cli::compare_golden(golden, make_run(dir / "shifted", replaced(signals_csv, "0.002,", "0.0025,")), {});
  EXPECT_EQ(shifted.message,
            "the sample times differ from sample 3 on: 0.002 s in the golden run, 0.0025 s in this run");
  const CheckResult none = cli::compare_golden(golden, make_run(dir / "none", ""), {});
  EXPECT_EQ(none.message, "the golden run recorded signals (signals.csv), this run none");
}

TEST(TestGolden, FramesExactlyWithinATimeToleranceOrNotAtAll) {
  const auto dir = fresh_dir("golden-frames");
  const auto golden = make_run(dir / "golden", signals_csv);
  const auto late = make_run(dir / "late", signals_csv, replaced(frames_csv, "0.001136", "0.001140"));
  const CheckResult exact = cli::compare_golden(golden, late, {});
  EXPECT_EQ(exact.verdict, Verdict::fail);
  EXPECT_EQ(exact.message,
            "can_frames.csv: frame 2 (line 3): t_end is 0.001136 in the golden run, 0.001140 in this run; 1 of 2 "
            "frames differ");
  cli::GoldenSettings settings;
  settings.frame_time_tolerance = std::chrono::microseconds(10);
  EXPECT_EQ(cli::compare_golden(golden, late, settings).verdict, Verdict::pass);
  settings.frame_time_tolerance = std::chrono::microseconds(2);
  EXPECT_EQ(cli::compare_golden(golden, late, settings).message,
            "can_frames.csv: frame 2 (line 3): t_end is 0.001136 in the golden run, 0.001140 in this run (tolerance "
            "2us); 1 of 2 frames differ");

  const auto other_data = make_run(dir / "data", signals_csv, replaced(frames_csv, ",0100,", ",0101,"));
  settings.frame_time_tolerance = std::chrono::milliseconds(1);
  EXPECT_EQ(cli::compare_golden(golden, other_data, settings).message,
            "can_frames.csv: frame 2 (line 3): data is 0100 in the golden run, 0101 in this run; 1 of 2 frames differ");
  settings.compare_frames = false;
  EXPECT_EQ(cli::compare_golden(golden, other_data, settings).verdict, Verdict::pass);

  const auto fewer = make_run(dir / "fewer", signals_csv,
                              replaced(frames_csv, "can,n,0x120,0,0,0,2,0100,0.001,0.001,0.001136,68,5,1\n", ""));
  EXPECT_EQ(cli::compare_golden(golden, fewer, {}).message, "can_frames.csv: the golden run has 2 frames, this run 1");
}

TEST(TestGolden, WithoutAGoldenRunOrWithAToleranceForNothingItIsAnError) {
  const auto dir = fresh_dir("golden-error");
  const auto run = make_run(dir / "run", signals_csv);
  const CheckResult missing = cli::compare_golden(dir / "nothing", run, {});
  EXPECT_EQ(missing.verdict, Verdict::error);
  EXPECT_EQ(missing.message,
            fmt::format("no golden run in {} (--update-golden writes one)", (dir / "nothing").string()));
  cli::GoldenSettings settings;
  settings.signal_tolerances["a.z"] = 1;
  const CheckResult typo = cli::compare_golden(make_run(dir / "golden", signals_csv), run, settings);
  EXPECT_EQ(typo.verdict, Verdict::error);
  EXPECT_EQ(typo.message,
            "[golden.signals] gives a tolerance for 'a.z', which neither run recorded; did you mean 'a.y'?");
}

TEST(TestGoldenSettings, ReadFromTheScenario) {
  const Scenario none = Scenario::parse("[simulation]\nstop_time = \"1s\"\n", "s.toml");
  const cli::GoldenSettings defaults = cli::read_golden_settings(none);
  EXPECT_EQ(defaults.tolerance, 0.0);
  EXPECT_TRUE(defaults.compare_frames);
  EXPECT_EQ(defaults.frame_time_tolerance, Duration::zero());

  const Scenario s = Scenario::parse(
      "[golden]\ntolerance = 1e-9\nframe_time_tolerance = \"10us\"\n[golden.signals]\n\"ego.speed_mps\" = 0.01\n",
      "s.toml");
  const cli::GoldenSettings g = cli::read_golden_settings(s);
  EXPECT_EQ(g.tolerance, 1e-9);
  EXPECT_EQ(g.tolerance_of("ego.speed_mps"), 0.01);
  EXPECT_EQ(g.tolerance_of("other"), 1e-9);
  EXPECT_EQ(g.frame_time_tolerance, std::chrono::microseconds(10));
  EXPECT_FALSE(cli::read_golden_settings(Scenario::parse("[golden]\nframes = \"ignore\"\n", "s.toml")).compare_frames);
}

TEST(TestGoldenSettings, MistakesAreLocated) {
  const auto error_of = [](const std::string& text) {
    try {
      cli::read_golden_settings(Scenario::parse(text, "s.toml"));
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error_of("[golden]\ntolerence = 1\n"),
            "s.toml:2:1: error: [golden]: unknown key 'tolerence'; did you mean 'tolerance'?");
  EXPECT_EQ(error_of("[golden]\ntolerance = -1\n"),
            "s.toml:2:13: error: [golden]: 'tolerance' must be a number not below 0");
  EXPECT_EQ(error_of("[golden]\nframes = \"exactly\"\n"),
            error_of("[golden]\nframes = \"exactly\"\n"));  // located by ConfigTable::choice
  EXPECT_NE(error_of("[golden]\nframes = \"exactly\"\n").find("s.toml:2:"), std::string::npos);
  EXPECT_NE(error_of("[golden]\nframes = \"exact\"\nframe_time_tolerance = \"1us\"\n").find("exclude each other"),
            std::string::npos);
  EXPECT_NE(error_of("[golden.signals]\nego.speed_mps = 0.01\n").find("write a signal's name in quotes"),
            std::string::npos);
  EXPECT_NE(error_of("[golden.signals]\n\"a.y\" = \"x\"\n").find("s.toml:2:"), std::string::npos);
}

// ---- finding the scenarios ----------------------------------------------------------------

std::vector<std::string> names_of(const std::vector<cli::TestScenario>& scenarios) {
  std::vector<std::string> names;
  for (const auto& s : scenarios) names.push_back(s.name);
  return names;
}

TEST(TestCollect, ScenariosWithChecksSortedByPathWithoutTheirParts) {
  const auto found = cli::collect_test_scenarios({cases_dir / "suite"}, {});
  EXPECT_EQ(names_of(found), (std::vector<std::string>{"chain_failing", "chain_passing", "chain_shared"}));
  EXPECT_EQ(found[0].file, cases_dir / "suite" / "failing.toml");
  for (const auto& s : found) EXPECT_FALSE(s.load_error) << s.name;
}

TEST(TestCollect, AFoundFileThatDoesNotLoadIsATestCaseWhenItDeclaresChecks) {
  const auto dir = fresh_dir("collect-broken");
  write(dir / "a_broken.toml", "[[check]]\nname = \"x\"\n[simulation\n");
  write(dir / "b_other.toml", "this is not = = TOML\n");
  write(dir / ".hidden" / "c.toml", "[[check]]\nname = \"x\"\n[simulation\n");
  write(dir / "d_missing_include.toml", "include = [\"nowhere.toml\"]\n");
  const auto found = cli::collect_test_scenarios({dir}, {});
  ASSERT_EQ(names_of(found), (std::vector<std::string>{"a_broken"}));
  ASSERT_TRUE(found[0].load_error);
  EXPECT_NE(found[0].load_error->find("a_broken.toml:3:"), std::string::npos) << *found[0].load_error;
}

TEST(TestCollect, OverridesThatDoNotFitAScenarioMakeItAnError) {
  const auto found = cli::collect_test_scenarios({cases_dir / "suite"}, {"plant.nothing.params.k=1"});
  ASSERT_EQ(found.size(), 3u);
  for (const auto& s : found) EXPECT_TRUE(s.load_error) << s.name;
}

TEST(TestCollect, BadPathsAreRefused) {
  const auto error_of = [](const std::vector<std::filesystem::path>& paths) {
    try {
      cli::collect_test_scenarios(paths, {});
    } catch (const Error& e) {
      return fmt::format("{}: {}", e.code() == errc::bad_scenario ? "bad_scenario" : "bad_value", e.what());
    }
    return std::string("no error");
  };
  const auto dir = fresh_dir("collect-bad");
  EXPECT_EQ(error_of({dir / "missing"}),
            fmt::format("bad_value: error: {}: no such file or folder", (dir / "missing").string()));
  EXPECT_EQ(error_of({dir}), fmt::format("bad_value: error: no scenario with [[check]] tables in {}", dir.string()));
  EXPECT_EQ(error_of({cases_dir / "suite" / "chain_base.toml"}),
            fmt::format("bad_value: error: no scenario with [[check]] tables in {}",
                        (cases_dir / "suite" / "chain_base.toml").string()));
  EXPECT_NE(error_of({cases_dir / "invalid" / "bad_syntax.toml"})
                .find("bad_scenario: " + (cases_dir / "invalid" / "bad_syntax.toml").string() + ":3:"),
            std::string::npos);
  write(dir / "a" / "x.toml", "[simulation]\nname = \"same\"\n[[check]]\nname = \"c\"\n");
  write(dir / "b" / "x.toml", "[simulation]\nname = \"same\"\n[[check]]\nname = \"c\"\n");
  EXPECT_EQ(error_of({dir}), fmt::format("bad_scenario: error: {} and {} are both named 'same': their results would "
                                         "share a folder; give one another [simulation] name",
                                         (dir / "a" / "x.toml").string(), (dir / "b" / "x.toml").string()));
}

// ---- parallel runs ------------------------------------------------------------------------

TEST(TestRunner, RunsEveryJobAtMostNAtATimeEachWithItsLog) {
  const auto dir = fresh_dir("runner");
  // A stand-in for vecusim: `fake run FILE --out DIR --quiet`; notes when it runs, says
  // something, and exits with the number in FILE's name.
  const auto fake = dir / "fake";
  write(fake,
        "#!/bin/sh\n"
        "echo \"start $(date +%s%N)\" >> \"$4/times\"\n"
        "echo \"args: $*\"\n"
        "sleep 0.2\n"
        "echo \"end $(date +%s%N)\" >> \"$4/times\"\n"
        "exit $(basename \"$2\" .toml)\n");
  std::filesystem::permissions(fake, std::filesystem::perms::owner_all);
  std::vector<cli::RunJob> jobs;
  for (int code : {0, 1, 2, 0})
    jobs.push_back({fmt::format("{}.toml", code), dir / "out" / std::to_string(jobs.size()), {"a=1"}});
  write(dir / "out" / "1" / "summary.json", "{} of an earlier run");

  std::vector<int> codes(jobs.size(), -99);
  std::size_t ended = 0;
  const int interrupted = cli::run_all(fake, jobs, 2, [&](std::size_t i, const cli::RunEnd& end) {
    EXPECT_TRUE(end.started);
    EXPECT_GT(end.wall_time_s, 0.15);
    codes[i] = end.exit_code;
    ++ended;
  });
  EXPECT_EQ(interrupted, 0);
  EXPECT_EQ(ended, 4u);
  EXPECT_EQ(codes, (std::vector<int>{0, 1, 2, 0}));
  EXPECT_FALSE(std::filesystem::exists(dir / "out" / "1" / "summary.json")) << "an earlier run's summary is not read";
  EXPECT_EQ(read_file(dir / "out" / "3" / cli::run_log_name),
            fmt::format("args: run 0.toml --out {} --quiet --set a=1\n", (dir / "out" / "3").string()));

  // Never more than two at a time: at every start, count the runs that started and have not ended.
  std::vector<std::pair<long long, int>> events;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    std::ifstream in(jobs[i].out / "times");
    std::string what;
    long long at = 0;
    while (in >> what >> at) events.emplace_back(at, what == "start" ? 1 : -1);
  }
  std::sort(events.begin(), events.end());
  int running = 0, most = 0;
  for (const auto& [at, step] : events) most = std::max(most, running += step);
  EXPECT_EQ(most, 2);
}

TEST(TestRunner, AnExecutableThatCannotStartIsReported) {
  const auto dir = fresh_dir("runner-missing");
  std::vector<cli::RunJob> jobs = {{"x.toml", dir / "out", {}}};
  std::vector<cli::RunEnd> ends;
  cli::run_all(dir / "no-such-program", jobs, 1, [&](std::size_t, const cli::RunEnd& end) { ends.push_back(end); });
  ASSERT_EQ(ends.size(), 1u);
  EXPECT_FALSE(ends[0].started);
  EXPECT_EQ(ends[0].start_error,
            fmt::format("cannot start {}: No such file or directory", (dir / "no-such-program").string()));
}

// ---- the command --------------------------------------------------------------------------

ProcessResult vecusim_in(const std::filesystem::path& cwd, const std::string& args) {
  return run_command(fmt::format("cd '{}' && {} {}", cwd.string(), vecusim_exe(), args));
}

TEST(TestCommand, UsageErrorsExitWith2AndSayWhy) {
  const auto dir = fresh_dir("command-usage");
  const auto out = (dir / "out").string();
  const auto suite = (cases_dir / "suite").string();
  auto r = vecusim(fmt::format("test {} -j 0 --out {}", suite, out));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.out, "error: -j is '0': give the number of runs at a time, 1 to 1024\n");
  r = vecusim(fmt::format("test {} -j many --out {}", suite, out));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.out, "error: -j is 'many': give the number of runs at a time, 1 to 1024\n");
  r = vecusim(fmt::format("test {} --out {} --update-golden", suite, out));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.out, "error: --update-golden needs --golden DIR: the folder of the golden runs\n");
  r = vecusim(fmt::format("test {}/missing --out {}", dir.string(), out));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.out, fmt::format("error: {}/missing: no such file or folder\n", dir.string()));
  r = vecusim(fmt::format("test {} --out {}", dir.string(), out));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.out, fmt::format("error: no scenario with [[check]] tables in {}\n", dir.string()));
  r = vecusim(fmt::format("test --out {}", out));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(out)) << "nothing is written";
}

TEST(TestCommand, ANamedScenarioThatIsNotValidExitsWith2WithItsLocatedErrors) {
  const auto dir = fresh_dir("command-invalid");
  auto r = vecusim_in(cases_dir, fmt::format("test invalid/bad_syntax.toml --out {}", (dir / "out").string()));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(r.out.starts_with("invalid/bad_syntax.toml:3:")) << r.out;
  r = vecusim_in(cases_dir, fmt::format("test invalid/unknown_signal.toml --out {}", (dir / "out").string()));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(r.out.starts_with("invalid/unknown_signal.toml:")) << r.out;
  EXPECT_FALSE(std::filesystem::exists(dir / "out")) << "nothing is written";
}

TEST(TestCommand, ScenariosFoundThatCannotRunAreErrors) {
  const auto dir = fresh_dir("command-errors");
  const auto out = dir / "out";
  const auto r = vecusim_in(cases_dir, fmt::format("test invalid -j 2 --out {}", out.string()));
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_NE(r.out.find("ERROR  bad_syntax  (0.00 s): invalid/bad_syntax.toml:3:"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("ERROR  unknown_signal  ("), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(": invalid/unknown_signal.toml:"), std::string::npos) << "the run's located message: " << r.out;
  EXPECT_NE(r.out.find("2 scenarios: 0 passed, 0 failed, 2 error\n"), std::string::npos) << r.out;
  const auto xml = out / "junit.xml";
  EXPECT_EQ(validate_junit(xml).exit_code, 0) << read_file(xml);
  EXPECT_EQ(xpath(xml, "string(/testsuites/@tests)"), "2");
  EXPECT_EQ(xpath(xml, "string(/testsuites/@errors)"), "2");
  EXPECT_EQ(xpath(xml, "string(//testsuite[1]/testcase/@name)"), "bad_syntax");
  EXPECT_EQ(xpath(xml, "string(//testsuite[2]/testcase/@name)"), "unknown_signal");
  EXPECT_TRUE(std::filesystem::exists(out / "report.html"));
  EXPECT_TRUE(std::filesystem::exists(out / "unknown_signal" / cli::run_log_name));
}

TEST(TestCommand, AllChecksPassingExitsWith0) {
  const auto out = fresh_dir("command-pass") / "out";
  const auto r = vecusim_in(cases_dir, fmt::format("test suite/passing.toml --out {}", out.string()));
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_TRUE(std::regex_search(r.out, std::regex(R"(^PASS   chain_passing  \(3 checks, [0-9.]+ s\)\n)"))) << r.out;
  const auto xml = out / "junit.xml";
  EXPECT_EQ(validate_junit(xml).exit_code, 0);
  EXPECT_EQ(xpath(xml, "string(/testsuites/@tests)"), "3");
  EXPECT_EQ(xpath(xml, "string(/testsuites/@failures)"), "0");
  EXPECT_EQ(xpath(xml, "string(/testsuites/@errors)"), "0");
  EXPECT_TRUE(std::filesystem::exists(out / "chain_passing" / "report.html"));
  EXPECT_NE(read_file(out / "report.html").find("href=\"chain_passing/report.html\""), std::string::npos);
}

TEST(TestCommand, AFailingCheckExitsWith1AndIsAFailureInJunit) {
  const auto out = fresh_dir("command-fail") / "out";
  const auto r = vecusim_in(cases_dir, fmt::format("test suite --out {}", out.string()));
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_NE(r.out.find("FAIL   chain_failing  (2 checks, 1 failed, "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("s): second stays below 5: at 0.007 s: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("3 scenarios: 2 passed, 1 failed, 0 error\n"), std::string::npos) << r.out;
  const auto xml = out / "junit.xml";
  EXPECT_EQ(validate_junit(xml).exit_code, 0);
  EXPECT_EQ(xpath(xml, "string(/testsuites/@tests)"), "6");
  EXPECT_EQ(xpath(xml, "string(/testsuites/@failures)"), "1");
  EXPECT_EQ(xpath(xml, "string(/testsuites/@errors)"), "0");
  EXPECT_EQ(xpath(xml, "string(//testsuite[@name='chain_failing']/testcase[failure]/@name)"), "second stays below 5");
  EXPECT_EQ(xpath(xml, "string(//testsuite[@name='chain_shared']/testcase/@name)"), "second never above 6");
}

// junit.xml without what differs from run to run: the wall-clock times and the start.
std::string without_times(const std::string& xml) {
  return std::regex_replace(xml, std::regex(R"( (time|timestamp)="[^"]*")"), "");
}

TEST(TestCommand, OneOrTwoRunsAtATimeGiveTheSameResults) {
  const auto dir = fresh_dir("command-parallel");
  const auto one = vecusim_in(cases_dir, fmt::format("test suite -j 1 --out {}", (dir / "one").string()));
  const auto two = vecusim_in(cases_dir, fmt::format("test suite -j 2 --out {}", (dir / "two").string()));
  EXPECT_EQ(one.exit_code, 1) << one.out;
  EXPECT_EQ(two.exit_code, 1) << two.out;
  const std::string junit_one = read_file(dir / "one" / "junit.xml");
  EXPECT_EQ(without_times(junit_one), without_times(read_file(dir / "two" / "junit.xml")));
  EXPECT_NE(junit_one.find("trace_hash"), std::string::npos);
  for (const char* name : {"chain_failing", "chain_passing", "chain_shared"}) {
    const auto a = nlohmann::json::parse(read_file(dir / "one" / name / "summary.json"));
    const auto b = nlohmann::json::parse(read_file(dir / "two" / name / "summary.json"));
    EXPECT_EQ(a["verdict"], b["verdict"]) << name;
    EXPECT_EQ(a["checks"], b["checks"]) << name;
    EXPECT_EQ(a["trace_hash"], b["trace_hash"]) << name;
  }
}

TEST(TestCommand, GoldenRunsUpdatedThenComparedAndAChangeIsReported) {
  const auto dir = fresh_dir("command-golden");
  const auto golden = dir / "golden";
  const std::string base =
      fmt::format("test suite/passing.toml --out {} --golden {}", (dir / "out").string(), golden.string());
  auto r = vecusim_in(cases_dir, base + " --update-golden");
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_TRUE(r.out.starts_with("PASS   chain_passing  (4 checks, ")) << r.out;
  const auto stored = golden / "chain_passing" / "signals.csv";
  ASSERT_TRUE(std::filesystem::exists(stored));

  r = vecusim_in(cases_dir, base);
  EXPECT_EQ(r.exit_code, 0) << r.out;
  const auto xml = dir / "out" / "junit.xml";
  EXPECT_EQ(xpath(xml, "count(//testcase[@name='golden'])"), "1");
  EXPECT_EQ(xpath(xml, "count(//testcase[@name='golden']/failure)"), "0");

  // first.y is 2 from 6 ms on (the step at 5 ms, one macro step of Jacobi delay).
  const std::string text = read_file(stored);
  const std::regex row_at_10ms(R"(\n0\.01,([^,\n]*),2,)");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(text, m, row_at_10ms)) << text;
  write(stored, std::regex_replace(text, row_at_10ms, "\n0.01,$1,2.5,"));
  r = vecusim_in(cases_dir, base);
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_NE(r.out.find("FAIL   chain_passing  (4 checks, 1 failed, "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("golden: first.y: at 0.01 s: golden 2.5, run 2 (differs by 0.5, tolerance 0); 1 of 21 samples "
                       "differ"),
            std::string::npos)
      << r.out;
  EXPECT_EQ(validate_junit(xml).exit_code, 0);
  EXPECT_EQ(xpath(xml, "string(//testcase[@name='golden']/failure/@type)"), "golden");
  EXPECT_NE(xpath(xml, "string(//testcase[@name='golden']/failure/@message)").find("first.y: at 0.01 s"),
            std::string::npos);
}

// [golden] is checked with the scenario and read by `vecusim test`.
TEST(TestCommand, TheScenariosGoldenTolerancesDecide) {
  const std::string tolerant = (cases_dir / "golden" / "tolerant.toml").string();
  ASSERT_EQ(vecusim("check " + tolerant).exit_code, 0);
  const auto dir = fresh_dir("command-golden-tolerance");
  const auto golden = dir / "golden";
  const std::string base =
      fmt::format("test {} --out {} --golden {}", tolerant, (dir / "out").string(), golden.string());
  ASSERT_EQ(vecusim(base + " --update-golden").exit_code, 0);
  const auto stored = golden / "chain_tolerant" / "signals.csv";
  const std::string text = read_file(stored);
  ASSERT_NE(text.find("\n0.01,1,2,6\n"), std::string::npos) << text;

  write(stored, replaced(text, "\n0.01,1,2,6\n", "\n0.01,1,2.4,6\n"));  // first.y within its 0.5
  auto r = vecusim(base);
  EXPECT_EQ(r.exit_code, 0) << r.out;

  write(stored, replaced(text, "\n0.01,1,2,6\n", "\n0.01,1,2,6.4\n"));  // second.y beyond 1e-9
  r = vecusim(base);
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_NE(r.out.find("golden: second.y: at 0.01 s: golden 6.4, run 6 (differs by 0.4"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("tolerance 1e-09); 1 of 21 samples differ"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace vecusim::test
