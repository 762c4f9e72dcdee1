// The Checks section of report.html and the marks failing checks leave on the charts of the
// signals they read, from a run folder written by hand.
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "test_dirs.hpp"
#include "vecusim/report/run_report.hpp"
#include "vecusim/report/svg_chart.hpp"

namespace vecusim::report {
namespace {

int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (auto p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

// The <figure> of the signal chart whose title is `signal`, or "" when there is none.
std::string figure_of(const std::string& html, const std::string& signal) {
  const auto title = html.find(fmt::format("font-weight=\"bold\">{}</text>", signal));
  if (title == std::string::npos) return {};
  const auto begin = html.rfind("<figure>", title);
  return html.substr(begin, html.find("</figure>", title) - begin);
}

// Two signals over [0, 0.02] s; "b.torque_nm" is read by a check that fails three times,
// "v.speed_mps" by one that passes.
std::filesystem::path run_with_checks() {
  const auto dir = test::fresh_dir("report-checks");
  test::write(dir / "summary.json", R"json({"scenario": "checks", "status": "ok", "sim_time_s": 0.02, "verdict": "fail",
    "checks": [
      {"name": "speed positive", "kind": "always", "verdict": "pass", "message": "", "violations": 0,
       "first_violation_s": null, "violation_times_s": [], "reads": ["v.speed_mps"]},
      {"name": "torque <&> \"limit\"", "kind": "always", "verdict": "fail",
       "message": "at 0.005 s: does not hold (b.torque_nm = 5 < 7)", "violations": 3, "first_violation_s": 0.005,
       "violation_times_s": [0.005, 0.01, 0.015], "reads": ["b.torque_nm", "chassis 0x120"]}]})json");
  test::write(dir / "signals.csv", "time_s,v.speed_mps,b.torque_nm\n0,1,0\n0.005,2,5\n0.01,3,6\n0.015,4,5\n0.02,5,8\n");
  return dir;
}

TEST(ChecksSection, ShowsTheVerdictAndARowPerCheckBeforeThePlots) {
  const std::string html = run_report_html(run_with_checks());
  const auto section = html.find("<h2 id=\"checks\">Checks</h2>");
  ASSERT_NE(section, std::string::npos);
  EXPECT_LT(html.find("<h2>Summary</h2>"), section);
  EXPECT_LT(section, html.find("<h2>Signals</h2>"));
  // The verdict as a word (it prints in greyscale), then the counts.
  EXPECT_NE(html.find(">FAIL</span> 2 checks: 1 pass, 1 fail, 0 error.</p>"), std::string::npos);
  EXPECT_NE(html.find("<tr id=\"check-1\"><td style=\"color:#1a7f37;font-weight:bold\">PASS</td>"
                      "<td>speed positive</td><td>always</td><td></td><td class=\"num\">0</td>"
                      "<td class=\"num\">-</td></tr>"),
            std::string::npos);
  EXPECT_NE(html.find("<tr id=\"check-2\"><td style=\"color:#c62828;font-weight:bold\">FAIL</td>"
                      "<td>torque &lt;&amp;&gt; &quot;limit&quot;</td><td>always</td>"
                      "<td>at 0.005 s: does not hold (b.torque_nm = 5 &lt; 7)</td><td class=\"num\">3</td>"
                      "<td class=\"num\">0.005</td></tr>"),
            std::string::npos);
  // User text never reaches the page unescaped, in the table or in a tooltip.
  EXPECT_EQ(html.find("<&>"), std::string::npos);
}

TEST(ChecksSection, MarksEachViolationOnTheChartsOfTheSignalsTheCheckReads) {
  const std::string html = run_report_html(run_with_checks());
  const std::string torque = figure_of(html, "b.torque_nm");
  const std::string speed = figure_of(html, "v.speed_mps");
  ASSERT_FALSE(torque.empty());
  ASSERT_FALSE(speed.empty());
  EXPECT_EQ(count(torque, "class=\"marker\""), 3);
  EXPECT_EQ(count(speed, "class=\"marker\""), 0);  // its check passed
  EXPECT_EQ(count(html, "class=\"marker\""), 3);
  // The signal chart is 760 px wide with 64 px left and 16 px right of the plot: t maps to
  // 64 + t / 0.02 * 680 over the time axis [0, 0.02] s.
  for (const double t : {0.005, 0.01, 0.015}) {
    const double x = 64 + t / 0.02 * 680;
    EXPECT_NE(torque.find(fmt::format("<g class=\"marker\" data-t=\"{}\"><title>torque &lt;&amp;&gt; "
                                      "&quot;limit&quot;: violation at {} s</title><line x1=\"{:.1f}\" y1=\"28\" "
                                      "x2=\"{:.1f}\" y2=\"160\" stroke=\"#000000\"",
                                      t, t, x, x)),
              std::string::npos)
        << t;
  }
  EXPECT_NE(torque.find("<figcaption class=\"note\">Dashed lines: violations of <a href=\"#check-2\">torque "
                        "&lt;&amp;&gt; &quot;limit&quot;</a> (3 violations).</figcaption>"),
            std::string::npos);
  EXPECT_EQ(speed.find("<figcaption"), std::string::npos);
}

TEST(ChecksSection, SaysHowManyViolationsWentUnmarked) {
  const auto dir = test::fresh_dir("report-checks-many");
  test::write(dir / "summary.json", R"({"status": "ok", "verdict": "fail", "checks": [
    {"name": "n", "kind": "never", "verdict": "fail", "message": "m", "violations": 250, "first_violation_s": 0.5,
     "violation_times_s": [0.5, 0.75], "reads": ["x"]}]})");
  test::write(dir / "signals.csv", "time_s,x\n0,0\n1,1\n");
  const std::string html = run_report_html(dir);
  EXPECT_EQ(count(html, "class=\"marker\""), 2);
  EXPECT_NE(html.find("(the first 2 of 250 violations)"), std::string::npos);
}

TEST(ChecksSection, IsLeftOutWhenTheRunHasNoChecks) {
  const auto dir = test::fresh_dir("report-no-checks");
  test::write(dir / "summary.json", R"({"scenario": "demo", "status": "ok", "sim_time_s": 0.01})");
  test::write(dir / "signals.csv", "time_s,v.speed_mps\n0,1\n0.005,2\n0.01,3\n");
  const std::string html = run_report_html(dir);
  EXPECT_EQ(html.find("Checks</h2>"), std::string::npos);
  EXPECT_EQ(html.find("class=\"marker\""), std::string::npos);
  EXPECT_EQ(html.find("<figcaption"), std::string::npos);
}

TEST(ChecksSection, ShowsAnErrorVerdictAndOddEntriesWithoutThrowing) {
  const auto dir = test::fresh_dir("report-checks-odd");
  test::write(dir / "summary.json", R"({"status": "failed", "checks": [
    {"name": "late", "kind": "at", "verdict": "error", "message": "the run never reached 5 s"},
    42]})");
  const std::string html = run_report_html(dir);
  EXPECT_NE(html.find(">ERROR</span> 2 checks: 0 pass, 0 fail, 2 error.</p>"), std::string::npos);
  EXPECT_NE(html.find("<tr id=\"check-2\"><td style=\"color:#8a4b00;font-weight:bold\">ERROR</td><td>check #2</td>"),
            std::string::npos);
}

// Markers are the only addition: a chart without them is what it was, one outside the x
// range is not drawn, and a label is escaped.
TEST(LineChartMarkers, DrawOnlyInsideTheRangeAndLeaveAChartWithoutThemAsItWas) {
  const ReducedSeries s{"y", {{0.0, 0.0, {0, 0, 1, 1}}, {1.0, 1.0, {1, 1, 1, 1}}}};
  const ValueRange x{0, 1}, y{0, 1};
  const ChartStyle style{"t", "time [s]", "", 760, 200};
  const std::string plain = line_chart(std::span(&s, 1), x, y, style);
  const std::vector<Marker> none;
  EXPECT_EQ(line_chart(std::span(&s, 1), x, y, style, none), plain);
  const std::vector<Marker> markers{{0.5, "a<b"}, {1.5, "after"}, {-0.1, "before"}};
  const std::string marked = line_chart(std::span(&s, 1), x, y, style, markers);
  EXPECT_EQ(count(marked, "class=\"marker\""), 1);
  EXPECT_NE(marked.find("<g class=\"marker\" data-t=\"0.5\"><title>a&lt;b</title><line x1=\"404.0\""),
            std::string::npos);
}

}  // namespace
}  // namespace vecusim::report
