// configs/faults/brake_demand_lost.toml: the SiL case study with the friction torque demand
// frame (0x120, every millisecond) lost on the bus from 800 to 850 ms, while the driver brakes
// hard. Expected from the set-up, not from a run:
// - until 800 ms both runs are the same, byte for byte;
// - the brake ECU keeps the last demand it received (Com holds an rx signal's value) until
//   its deadline monitoring (timeout 10 ms, checked in its 1 ms task) substitutes the timeout
//   value 0 N m: 10 ms after the last frame, plus up to one task period and the macro step
//   until the output is sampled, so the first zero is sampled 10 to 12 ms into the window;
//   the requests stay 0 until the first frame after the window (SOF at 850 ms) has reached
//   the brake ECU's next task: the last zero is sampled at 850 to 852 ms;
// - the vehicle then brakes less: the wheel torques and the speed differ from the run without
//   the fault after 800 ms, and compare shows it.
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_process.hpp"

namespace {

using vecusim::test::fresh_dir;
using vecusim::test::read_file;
using vecusim::test::vecusim;

struct Column {
  std::vector<double> t, v;
};

Column column(const std::filesystem::path& csv, const std::string& name) {
  std::istringstream in(read_file(csv));
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  for (std::istringstream h(line); std::getline(h, line, ',');) header.push_back(line);
  std::size_t index = 0;
  while (index < header.size() && header[index] != name) ++index;
  EXPECT_LT(index, header.size()) << name;
  Column c;
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    std::string f;
    for (std::size_t i = 0; std::getline(fields, f, ','); ++i) {
      if (i == 0) c.t.push_back(std::stod(f));
      if (i == index) c.v.push_back(std::stod(f));
    }
  }
  return c;
}

TEST(BrakeDemandLost, DeadlineMonitoringSubstitutesTheTimeoutValueAndTheVehicleFeelsIt) {
  const auto dir = fresh_dir("brake-demand-lost");
  const std::string configs = std::string(VECUSIM_SOURCE_DIR) + "/configs/";
  for (const char* name : {"recuperation_sil", "faults/brake_demand_lost"}) {
    const auto r = vecusim("run " + configs + name + ".toml --stop-time 3s --quiet --out " +
                           (dir / std::filesystem::path(name).filename()).string());
    ASSERT_EQ(r.exit_code, 0) << r.out;
  }
  const auto fault_dir = dir / "brake_demand_lost";
  const auto summary = nlohmann::json::parse(read_file(fault_dir / "summary.json"));
  // 0x120 every millisecond: the frames with their SOF in [800, 850) ms, 50 of them.
  EXPECT_EQ(summary["faults"]["friction demand lost"]["fired"], 50);
  EXPECT_EQ(summary["buses"]["chassis"]["errors"]["lost_deliveries"], 50);
  EXPECT_EQ(summary["buses"]["chassis"]["errors"]["error_frames"], 0);

  const Column clean = column(dir / "recuperation_sil" / "signals.csv", "brakes.brake_torque_request_fl_nm");
  const Column lost = column(fault_dir / "signals.csv", "brakes.brake_torque_request_fl_nm");
  ASSERT_EQ(clean.t.size(), lost.t.size());
  double held = -1;
  double first_zero = -1, last_zero = -1;
  for (std::size_t i = 0; i < lost.t.size(); ++i) {
    const double t = lost.t[i];
    if (t < 0.8) {
      EXPECT_EQ(lost.v[i], clean.v[i]) << "t = " << t;
    }
    if (t > 0.7995 && t < 0.8005) held = lost.v[i];
    if (t > 0.8005 && t < 0.8095) {
      EXPECT_EQ(lost.v[i], held) << "held at t = " << t;
    }
    if (lost.v[i] == 0.0 && t > 0.8 && t < 0.9) {
      if (first_zero < 0) first_zero = t;
      last_zero = t;
    }
  }
  EXPECT_GT(held, 100.0);  // the driver brakes hard: the front wheel's share of the demand
  EXPECT_GE(first_zero, 0.8095);
  EXPECT_LE(first_zero, 0.8125);
  EXPECT_GE(last_zero, 0.8495);
  EXPECT_LE(last_zero, 0.8525);

  const auto r = vecusim("compare " + (dir / "recuperation_sil").string() + " " + fault_dir.string() + " --out " +
                         (dir / "compare").string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const auto comparison = nlohmann::json::parse(read_file(dir / "compare" / "compare.json"));
  const auto& signals = comparison.at("signals");
  EXPECT_GT(signals.at("brakes.brake_torque_request_fl_nm").at("max_abs_diff").get<double>(), 100.0);
  EXPECT_GT(signals.at("ego.brake_torque_fl_nm").at("max_abs_diff").get<double>(), 10.0);
  EXPECT_GT(signals.at("ego.speed_mps").at("max_abs_diff").get<double>(), 0.0);
}

}  // namespace
