// Rest-bus simulation from a DBC: which messages the simulated nodes send, when, and with
// which payload. Expected values come from the DBC text (tests/restbus/data/chassis.dbc)
// and are worked out by hand in the comments: cycle times, start values, bit positions.
#include <gtest/gtest.h>

#include "support.hpp"
#include "vecusim/restbus/restbus_component.hpp"

namespace vecusim::restbus {
namespace {

using test::hex;
using namespace std::chrono_literals;

std::string scenario(const std::string& bus_extra, const std::string& rest = "") {
  return fmt::format(R"([simulation]
stop_time = "100ms"
macro_step = "1ms"

[[bus]]
name = "chassis"
bitrate = 500_000
ideal_ack = true
dbc = "chassis.dbc"
{}
{}
)",
                     bus_extra, rest);
}

TimePoint at(Duration d) { return TimePoint(d); }

std::vector<Duration> queued_times(const std::vector<bus::Transmission>& ts) {
  std::vector<Duration> out;
  for (const auto& t : ts) out.push_back(t.queued.time_since_epoch());
  return out;
}

class Restbus : public ::testing::Test {
 protected:
  Restbus() : dir_("restbus") { dir_.copy(test::data_dir / "chassis.dbc"); }
  std::unique_ptr<test::Run> run(const std::string& text, Duration stop = 100ms) {
    return test::run(dir_.write("s.toml", text), "chassis", at(stop));
  }
  test::TempDir dir_;
};

TEST_F(Restbus, SendsEveryMessageOfTheNodesAtTheDbcCycleTimes) {
  const auto r = run(scenario(R"(nodes = ["ABS", "EPS"])"));
  // WheelSpeeds 0x100: GenMsgCycleTime 10 -> queued at 0, 10, ..., 90 ms (100 ms ends after the stop).
  std::vector<Duration> every10;
  for (int k = 0; k < 10; ++k) every10.push_back(k * 10ms);
  EXPECT_EQ(every10, queued_times(r->recorder.with_id(0x100)));
  // AbsStatus 0x200: 20 ms.
  EXPECT_EQ((std::vector<Duration>{0ms, 20ms, 40ms, 60ms, 80ms}), queued_times(r->recorder.with_id(0x200)));
  // SteeringAngle 0x180: 20 ms, GenMsgStartDelayTime 5 ms.
  EXPECT_EQ((std::vector<Duration>{5ms, 25ms, 45ms, 65ms, 85ms}), queued_times(r->recorder.with_id(0x180)));
  // EpsTorque, BO_ 2566844926 = 0x98FEF1FE: the extended id 0x18FEF1FE, 50 ms.
  const auto torque = r->recorder.with_id(0x18FEF1FE);
  EXPECT_EQ((std::vector<Duration>{0ms, 50ms}), queued_times(torque));
  for (const auto& t : torque) EXPECT_TRUE(t.frame.id.extended);
  // BodyShared 0x500: sent by Body and (BO_TX_BU_) ABS; Body is not simulated, so ABS sends it, 100 ms.
  EXPECT_EQ((std::vector<Duration>{0ms}), queued_times(r->recorder.with_id(0x500)));
  // AbsEvent (OnChange, nothing changes), AbsDiag (no cycle time) and GatewayInfo (node not simulated): none.
  EXPECT_TRUE(r->recorder.with_id(0x300).empty());
  EXPECT_TRUE(r->recorder.with_id(0x301).empty());
  EXPECT_TRUE(r->recorder.with_id(0x400).empty());
  EXPECT_EQ(10u + 5 + 5 + 2 + 1, r->recorder.frames.size());
}

TEST_F(Restbus, SendersAreTheSimulatedNodes) {
  const auto r = run(scenario(R"(nodes = ["ABS", "EPS", "Body"])"));
  auto* bus = dynamic_cast<bus::CanBusComponent*>(r->system->find("chassis"));
  auto sender = [&](std::uint32_t id) { return bus->bus().device(r->recorder.with_id(id).at(0).sender).name(); };
  EXPECT_EQ("ABS", sender(0x100));
  EXPECT_EQ("EPS", sender(0x180));
  // BodyShared: Body is the first of its senders (BO_ 1280 ... Body, then BO_TX_BU_ Body,ABS).
  EXPECT_EQ("Body", sender(0x500));
  EXPECT_EQ(1u, r->recorder.with_id(0x500).size());
}

TEST_F(Restbus, PayloadsCarryTheDbcStartValues) {
  const auto r = run(scenario(R"(nodes = ["ABS", "EPS"])"));
  // WheelSpeedFL start raw 1000 = 0x03E8 at bits 0..15 (Intel): E8 03; AbsMode 5 at bits 40..43: byte 5 = 05.
  EXPECT_EQ("E8 03 00 00 00 05 00 00", hex(r->recorder.with_id(0x100).at(0).frame));
  // AbsStatus, 4 bytes: Temperature start raw 600 = 0x0258, Motorola from bit 15: byte 1 = 02, byte 2 = 58.
  const auto status = r->recorder.with_id(0x200).at(0).frame;
  EXPECT_EQ(4, status.dlc);
  EXPECT_EQ("00 02 58 00", hex(status));
  EXPECT_EQ("00 00 00 00 00 00 00 00", hex(r->recorder.with_id(0x180).at(0).frame));
  EXPECT_EQ("00", hex(r->recorder.with_id(0x500).at(0).frame));
}

TEST_F(Restbus, ScenarioValuesOverrideStartValues) {
  const auto r = run(scenario(R"(nodes = ["ABS", "EPS"])", R"(
[bus.restbus.values]
WheelSpeeds = { WheelSpeedFR = 12.34, AbsMode = "Active" }
EpsTorque.Torque = 1.5
)"));
  // WheelSpeedFR 12.34 / 0.01 = 1234 = 0x04D2 at bits 16..31: D2 04; AbsMode "Active" = 9.
  EXPECT_EQ("E8 03 D2 04 00 09 00 00", hex(r->recorder.with_id(0x100).at(0).frame));
  // Torque (1.5 + 20) / 0.01 = 2150 = 0x866 in 12 bits from bit 0: 66, then 8 in the low nibble of byte 1.
  EXPECT_EQ("66 08 00 00 00 00 00 00", hex(r->recorder.with_id(0x18FEF1FE).at(1).frame));
}

TEST_F(Restbus, ScenarioValueOfAnEventMessageSendsItOnceAtTheStart) {
  const auto r = run(scenario(R"(nodes = ["ABS"])", R"(
[bus.restbus.values]
AbsEvent = { WarnLevel = 2 }
)"));
  const auto events = r->recorder.with_id(0x300);
  ASSERT_EQ(1u, events.size());
  EXPECT_EQ(0ms, events[0].queued.time_since_epoch());
  EXPECT_EQ("02 00", hex(events[0].frame));
}

TEST_F(Restbus, PlantSignalDrivesAPeriodicSignal) {
  const auto r = run(scenario(R"(nodes = ["ABS"])", R"(
[[plant]]
name = "speed"
model = "source"
params = { shape = "step", initial = 0.0, final = 50.0, at = "30ms" }

[[connect]]
from = "speed.y"
to = "chassis_restbus.WheelSpeeds.WheelSpeedFL"
)"));
  // A connected input follows the plant from t = 0 (the start value no longer counts): 0 km/h
  // before 30 ms, then 50 km/h = raw 5000 = 0x1388.
  const auto frames = r->recorder.with_id(0x100);
  ASSERT_EQ(10u, frames.size());
  for (const auto& t : frames)
    EXPECT_EQ(t.queued < at(30ms) ? "00 00 00 00 00 05 00 00" : "88 13 00 00 00 05 00 00", hex(t.frame))
        << format(t.queued);
}

TEST_F(Restbus, PlantSignalChangeSendsAnEventMessage) {
  const auto r = run(scenario(R"(nodes = ["ABS"])", R"(
[[plant]]
name = "warning"
model = "source"
params = { shape = "step", initial = 0.0, final = 2.0, at = "35ms" }

[[connect]]
from = "warning.y"
to = "chassis_restbus.AbsEvent.WarnLevel"
)"));
  // The value becomes visible at the macro step of 35 ms; one frame, then nothing changes.
  const auto events = r->recorder.with_id(0x300);
  ASSERT_EQ(1u, events.size());
  EXPECT_EQ(35ms, events[0].queued.time_since_epoch());
  EXPECT_EQ("02 00", hex(events[0].frame));
}

TEST_F(Restbus, PeriodGivenToAnEventMessageAddsPeriodicFrames) {
  const auto r = run(scenario(R"(nodes = ["ABS"])", R"(
[bus.restbus.messages.AbsEvent]
period = "50ms"

[[plant]]
name = "warning"
model = "source"
params = { shape = "step", initial = 0.0, final = 1.0, at = "35ms" }

[[connect]]
from = "warning.y"
to = "chassis_restbus.AbsEvent.WarnLevel"
)"));
  EXPECT_EQ((std::vector<Duration>{0ms, 35ms, 50ms}), queued_times(r->recorder.with_id(0x300)));
  EXPECT_EQ("00 00", hex(r->recorder.with_id(0x300)[0].frame));
  EXPECT_EQ("01 00", hex(r->recorder.with_id(0x300)[2].frame));
}

TEST_F(Restbus, ExcludedAndSwitchedOffMessagesAreNotSent) {
  const auto r = run(scenario(R"(nodes = ["ABS", "EPS"])", R"(
[bus.restbus]
exclude = ["AbsStatus"]
[bus.restbus.messages.SteeringAngle]
send = "off"
[bus.restbus.messages.AbsDiag]
period = "25ms"
offset = "1ms"
)"));
  EXPECT_TRUE(r->recorder.with_id(0x200).empty());
  EXPECT_TRUE(r->recorder.with_id(0x180).empty());
  EXPECT_EQ((std::vector<Duration>{1ms, 26ms, 51ms, 76ms}), queued_times(r->recorder.with_id(0x301)));
  const auto& not_sent = r->summary.at("restbus").at("chassis").at("not_sent");
  std::vector<std::string> names;
  for (const auto& n : not_sent) names.push_back(n.at("name").get<std::string>());
  EXPECT_EQ((std::vector<std::string>{"AbsStatus", "SteeringAngle"}), names);  // file order
}

TEST_F(Restbus, SummaryListsMessagesAndWhyOthersAreNotSent) {
  const auto r = run(scenario(R"(nodes = ["ABS"])"));
  const auto& j = r->summary.at("restbus").at("chassis");
  EXPECT_EQ("chassis.dbc", j.at("dbc"));
  EXPECT_EQ(std::vector<std::string>{"ABS"}, j.at("nodes").get<std::vector<std::string>>());
  const auto& m = j.at("messages");
  ASSERT_EQ(4u, m.size());  // WheelSpeeds, AbsStatus, AbsEvent, BodyShared (file order)
  EXPECT_EQ("WheelSpeeds", m[0].at("name"));
  EXPECT_EQ("0x100", m[0].at("id"));
  EXPECT_EQ("periodic", m[0].at("mode"));
  EXPECT_DOUBLE_EQ(0.010, m[0].at("period_s").get<double>());
  // Queued: 0, 10, ..., 100 ms (the one at the stop time is queued, but ends after it).
  EXPECT_EQ(11, m[0].at("frames").get<int>());
  EXPECT_EQ("on-change", m[2].at("mode"));
  ASSERT_EQ(1u, j.at("not_sent").size());
  EXPECT_EQ("AbsDiag", j.at("not_sent")[0].at("name"));
  EXPECT_EQ("no GenMsgCycleTime", j.at("not_sent")[0].at("reason"));
}

TEST_F(Restbus, OutOfRangePlantValuesAreClampedAndCounted) {
  const auto r = run(scenario(R"(nodes = ["ABS"])", R"(
[[plant]]
name = "speed"
model = "source"
params = { shape = "constant", value = 700.0 }

[[connect]]
from = "speed.y"
to = "chassis_restbus.WheelSpeeds.WheelSpeedFL"
)"));
  // 700 km/h is above the range [0, 655.35]: clamped to 655.35 = raw 65535 = FF FF.
  EXPECT_EQ("FF FF 00 00 00 05 00 00", hex(r->recorder.with_id(0x100).at(0).frame));
  EXPECT_EQ(11, r->summary.at("restbus").at("chassis").at("messages")[0].at("clamped").get<int>());  // 0 .. 100 ms
}

TEST_F(Restbus, PortsAreNamedComponentMessageSignal) {
  const auto system = test::build(dir_.write("s.toml", scenario(R"(nodes = ["EPS"])")));
  const SignalStore& s = system->signals();
  ASSERT_TRUE(s.find("chassis_restbus.SteeringAngle.Angle"));
  const PortInfo& angle = s.info(*s.find("chassis_restbus.SteeringAngle.Angle"));
  EXPECT_EQ(PortDirection::input, angle.direction);
  EXPECT_EQ(SignalType::real, angle.type);
  EXPECT_EQ("deg", angle.unit);
  // The start value as the initial value: Torque raw 0 is -20 Nm.
  EXPECT_EQ(-20.0, from_bits<double>(s.info(*s.find("chassis_restbus.EpsTorque.Torque")).initial));
  EXPECT_FALSE(s.find("chassis_restbus.WheelSpeeds.WheelSpeedFL"));  // ABS is not simulated
}

// Davis et al. by hand for two messages of 8 bytes at 500 kbit/s: C = 34 + 64 + 13 +
// floor(97 / 4) = 135 bits = 270 us each. 0x100 (10 ms): blocked by 0x200, R = 270 + 270 = 540 us.
// 0x200 (20 ms): w = 270 us (one 0x100), R = 540 us.
TEST_F(Restbus, DbcCycleTimesGoIntoTheSchedulabilityAnalysis) {
  dir_.write("two.dbc", R"(VERSION ""
BU_: A B
BO_ 256 Fast: 8 A
 SG_ X : 0|8@1+ (1,0) [0|0] "" B
BO_ 512 Slow: 8 A
 SG_ Y : 0|8@1+ (1,0) [0|0] "" B
BA_DEF_ BO_ "GenMsgCycleTime" INT 0 65535;
BA_DEF_DEF_ "GenMsgCycleTime" 0;
BA_ "GenMsgCycleTime" BO_ 256 10;
BA_ "GenMsgCycleTime" BO_ 512 20;
)");
  const auto r = run(R"([simulation]
stop_time = "100ms"
[[bus]]
name = "chassis"
ideal_ack = true
dbc = "two.dbc"
nodes = ["A"]
)");
  auto* bus = dynamic_cast<bus::CanBusComponent*>(r->system->find("chassis"));
  const auto periodic = bus->periodic_messages();
  ASSERT_EQ(2u, periodic.size());
  EXPECT_EQ("A", periodic[0].sender);
  EXPECT_EQ(10ms, periodic[0].message.period);
  EXPECT_EQ(20ms, periodic[1].message.period);
  const auto& ids = r->summary.at("buses").at("chassis").at("ids");
  ASSERT_EQ(2u, ids.size());
  for (const auto& id : ids) {
    EXPECT_NEAR(540e-6, id.at("rta").at("wcrt_s").get<double>(), 1e-12) << id.dump();
    EXPECT_EQ("A", id.at("rta").at("sender"));
  }
  EXPECT_DOUBLE_EQ(0.010, ids[0].at("rta").at("period_s").get<double>());
  EXPECT_DOUBLE_EQ(0.020, ids[1].at("rta").at("period_s").get<double>());
}

TEST_F(Restbus, CanFdMessagesBecomeFdFramesPaddedToAnFdLength) {
  dir_.write("fd.dbc", R"(VERSION ""
BU_: A B
BO_ 291 Long: 10 A
 SG_ X : 72|8@1+ (1,0) [0|0] "" B
BO_ 292 Short: 8 A
 SG_ Y : 0|8@1+ (1,0) [0|0] "" B
BA_DEF_ BO_ "GenMsgCycleTime" INT 0 65535;
BA_DEF_ BO_ "VFrameFormat" ENUM "StandardCAN","ExtendedCAN","StandardCAN_FD","ExtendedCAN_FD";
BA_DEF_ BO_ "CANFD_BRS" ENUM "0","1";
BA_DEF_ SG_ "GenSigStartValue" INT 0 255;
BA_DEF_DEF_ "GenMsgCycleTime" 10;
BA_DEF_DEF_ "VFrameFormat" "StandardCAN";
BA_DEF_DEF_ "CANFD_BRS" "1";
BA_DEF_DEF_ "GenSigStartValue" 0;
BA_ "VFrameFormat" BO_ 292 2;
BA_ "CANFD_BRS" BO_ 292 0;
BA_ "GenSigStartValue" SG_ 291 X 171;
)");
  const auto r = run(R"([simulation]
stop_time = "5ms"
[[bus]]
name = "chassis"
ideal_ack = true
kind = "can-fd"
data_bitrate = 2_000_000
dbc = "fd.dbc"
nodes = ["A"]
)",
                     5ms);
  // Long: 10 bytes, padded to 12 (DLC 9); X = 171 = 0xAB in byte 9; BRS by the default "1".
  const auto lng = r->recorder.with_id(0x123).at(0).frame;
  EXPECT_TRUE(lng.fd);
  EXPECT_TRUE(lng.brs);
  EXPECT_EQ(9, lng.dlc);
  EXPECT_EQ("00 00 00 00 00 00 00 00 00 AB 00 00", hex(lng));
  // Short: StandardCAN_FD with CANFD_BRS 0: an FD frame of 8 bytes without BRS.
  const auto shrt = r->recorder.with_id(0x124).at(0).frame;
  EXPECT_TRUE(shrt.fd);
  EXPECT_FALSE(shrt.brs);
  EXPECT_EQ(8, shrt.dlc);
}

TEST_F(Restbus, SameRunTwiceGivesTheSameFrames) {
  const std::string text = scenario(R"(nodes = ["ABS", "EPS"])", R"(
[[plant]]
name = "speed"
model = "source"
params = { shape = "sine", offset = 50.0, amplitude = 20.0, frequency_hz = 10.0 }
[[connect]]
from = "speed.y"
to = "chassis_restbus.WheelSpeeds.WheelSpeedFR"
)");
  const auto a = run(text);
  const auto b = run(text);
  ASSERT_EQ(a->recorder.frames.size(), b->recorder.frames.size());
  for (std::size_t i = 0; i < a->recorder.frames.size(); ++i) {
    EXPECT_EQ(a->recorder.frames[i].frame, b->recorder.frames[i].frame) << i;
    EXPECT_EQ(a->recorder.frames[i].end, b->recorder.frames[i].end) << i;
  }
  EXPECT_EQ(a->system->kernel().trace().hex(), b->system->kernel().trace().hex());
}

}  // namespace
}  // namespace vecusim::restbus
