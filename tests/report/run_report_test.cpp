#include "vecusim/report/run_report.hpp"

#include <fstream>

#include <gtest/gtest.h>

#include "test_dirs.hpp"
#include "vecusim/recording/mf4.hpp"

namespace vecusim::report {
namespace {

TEST(BusShare, SplitsBusyIntervalsOverWindows) {
  // Windows of 0.1 s over [0, 0.4]: a frame busy [0.05, 0.15) and one [0.3, 0.4).
  const auto share = busy_share({0.05, 0.3}, {0.15, 0.4}, 0.4, 4);
  ASSERT_EQ(share.size(), 4u);
  EXPECT_NEAR(share[0], 0.5, 1e-12);
  EXPECT_NEAR(share[1], 0.5, 1e-12);
  EXPECT_NEAR(share[2], 0.0, 1e-12);
  EXPECT_NEAR(share[3], 1.0, 1e-12);
}

TEST(RunReport, SelfContainedPageWithEverySection) {
  const auto dir = test::fresh_dir("report");
  test::write(dir / "summary.json", R"({"scenario": "demo", "status": "ok", "sim_time_s": 0.01, "trace_hash": "abc"})");
  test::write(dir / "signals.csv", "time_s,v.speed_mps\n0,1\n0.005,2\n0.01,3\n");
  test::write(dir / "can_frames.csv",
              "bus,sender,id,extended,fd,brs,dlc,data,t_queued,t_arb_start,t_end,bits,stuff_bits,attempts\n"
              "can0,a,0x100,0,0,0,8,0011223344556677,0.001,0.001,0.001222,111,2,1\n"
              "can0,b,0x200,0,0,0,1,00,0.001,0.001222,0.0013,47,0,2\n");
  const std::string html = run_report_html(dir);
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(html.find("<h2>Summary</h2>"), std::string::npos);
  EXPECT_NE(html.find("class=\"ok\">ok<"), std::string::npos);
  EXPECT_NE(html.find("v.speed_mps"), std::string::npos);
  EXPECT_NE(html.find("<h2>Bus load over time</h2>"), std::string::npos);
  EXPECT_NE(html.find("can0 id 0x100: 1 frames"), std::string::npos);
  EXPECT_NE(html.find("can0 id 0x200: 1 frames, max 300.0 us"), std::string::npos);
  // Self-contained: no scripts, no links, no external images.
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("<link"), std::string::npos);
  EXPECT_EQ(html.find("src="), std::string::npos);
}

// Faults and CAN error states, from summary.json: a timeline row per fault and per node that
// changed state, at their times over the run, and the figures in tables; error frames count
// in no response time.
TEST(RunReport, ShowsFaultsAndErrorStates) {
  const auto dir = test::fresh_dir("report-faults");
  test::write(dir / "summary.json", R"({"scenario": "f", "status": "ok", "sim_time_s": 0.04,
    "faults": {"corrupt": {"kind": "can-bit-error", "target": "bus can, id 0x300", "fired": 32,
                           "first_s": 0.005, "last_s": 0.015}},
    "buses": {"can": {"errors": {"error_frames": 32, "by_kind": {"bit": 32, "stuff": 0, "crc": 0, "form": 0, "ack": 0},
      "lost_deliveries": 0, "delayed_deliveries": 0,
      "nodes": {"ecu": {"state": "bus-off", "tec": 256, "rec": 0, "max_tec": 256, "max_rec": 0,
                        "error_passive": 1, "first_error_passive_s": 0.01, "bus_off": 1, "first_bus_off_s": 0.02,
                        "recovered": 0, "last_recovered_s": null},
                "peer": {"state": "error-active", "tec": 0, "rec": 32, "max_tec": 0, "max_rec": 32,
                         "error_passive": 0, "first_error_passive_s": null, "bus_off": 0, "first_bus_off_s": null,
                         "recovered": 0, "last_recovered_s": null}}}}}})");
  // One frame and one error frame with its two lines.
  test::write(dir / "can_frames.csv",
              "bus,sender,id,extended,fd,brs,dlc,data,t_queued,t_arb_start,t_end,bits,stuff_bits,attempts,kind,error,"
              "node,bit,tec,rec\n"
              "can,ecu,0x300,0,0,0,1,00,0,0,0.01,47,0,1,frame,,,,,\n"
              "can,ecu,0x300,0,0,0,1,00,0.02,0.02,0.03,20,0,1,error,bit,ecu,19,8,0\n"
              "can,ecu,0x300,0,0,0,1,00,0.02,0.02,0.03,20,0,1,error,stuff,peer,24,0,1\n");
  RunReportOptions options;
  options.load_windows = 4;
  const std::string html = run_report_html(dir, options);
  EXPECT_NE(html.find("<h2>Faults and error states</h2>"), std::string::npos);
  EXPECT_NE(html.find(">fault: corrupt</text>"), std::string::npos);
  EXPECT_NE(html.find(">bus can, node ecu</text>"), std::string::npos);
  EXPECT_EQ(html.find(">bus can, node peer</text>"), std::string::npos);  // it never changed state
  // The bar from 5 to 15 ms of 40: x from 260 + 720 / 8 = 350 to 260 + 720 * 3 / 8 = 530.
  EXPECT_NE(html.find(R"(<rect x="350.0" y="6" width="180.0" height="12")"), std::string::npos);
  // ecu, the second row (22 px each, from y = 4, its middle 8 px down): error-passive at 10 ms
  // (x = 440), bus-off at 20 ms (x = 620).
  EXPECT_NE(html.find(R"(<circle cx="440.0" cy="34" r="5" fill="#e67e22"/>)"), std::string::npos);
  EXPECT_NE(html.find(R"(<circle cx="620.0" cy="34" r="5" fill="#000000"/>)"), std::string::npos);
  EXPECT_NE(html.find("bus can: 32 error frames (bit 32, stuff 0, CRC 0, form 0, ACK 0)"), std::string::npos);
  EXPECT_NE(html.find("<td>ecu</td><td>bus-off</td><td>256 / 0</td>"), std::string::npos);
  // The response-time chart counts the frame only: "1 frames".
  EXPECT_NE(html.find("can id 0x300: 1 frames"), std::string::npos);
}

// A run that recorded its signals as MDF: the report draws them from signals.mf4, each on
// an axis with its unit.
TEST(RunReport, DrawsTheSignalsOfSignalsMf4WithTheirUnits) {
  const auto dir = test::fresh_dir("report-mf4");
  {
    std::ofstream out(dir / "signals.mf4", std::ios::binary);
    mf4::Writer w(out, {{"v.speed_mps", SignalType::real, "m/s"}, {"v.lane", SignalType::integer, ""}});
    for (int i = 0; i < 7; ++i) {
      const std::uint64_t row[] = {to_bits(30.0 + i), to_bits<std::int64_t>(i / 4)};
      w.append(TimePoint(Duration(5'000'000LL * i)), row);
    }
    w.finish();
  }
  const std::string html = run_report_html(dir);
  EXPECT_NE(html.find("7 samples from signals.mf4."), std::string::npos);
  EXPECT_NE(html.find(">m/s</text>"), std::string::npos);
  EXPECT_NE(html.find("v.lane"), std::string::npos);
  RunReportOptions options;
  options.signals = {"v.lane", "v.missing"};
  const std::string some = run_report_html(dir, options);
  EXPECT_EQ(some.find(">m/s</text>"), std::string::npos);
  EXPECT_NE(some.find("v.missing is not in signals.mf4."), std::string::npos);
}

}  // namespace
}  // namespace vecusim::report
