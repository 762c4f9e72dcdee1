// can-send, the bus module's [[stimulus]] kind: frames on the wire at their times (the frame
// length counted by hand), through arbitration with other traffic, periodic in a window,
// triggered by a condition; the report, the trace hash and the located errors (lines and
// columns counted by hand, 1-based).
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "vecusim/bus/bus_stimuli.hpp"
#include "vecusim/bus/can_bus_component.hpp"
#include "vecusim/bus/scenario_section.hpp"
#include "vecusim/error.hpp"
#include "vecusim/scenario.hpp"
#include "vecusim/signal_stimuli.hpp"
#include "vecusim/stimulus_section.hpp"

namespace vecusim::bus {
namespace {

// Output `on` (boolean): true at the commits at t with t mod every_ms in [from_ms, until_ms)
// (written for the end of each step, as the basic models do).
class Pulse final : public Component {
 public:
  Pulse(std::string name, const ConfigTable& p)
      : Component(std::move(name)),
        from_(time_zero + std::chrono::milliseconds(p.get_or<std::int64_t>("from_ms", 0))),
        until_(time_zero + std::chrono::milliseconds(p.get_or<std::int64_t>("until_ms", 0))),
        every_(std::chrono::milliseconds(p.get_or<std::int64_t>("every_ms", 1'000'000))) {}
  std::string kind() const override { return "pulse"; }
  void configure(ComponentContext& ctx) override {
    on_ = ctx.output<bool>("on");
    ctx.set_stepped();
  }
  void initialize(ComponentContext&) override { on_.write(holds(time_zero)); }
  void step(TimePoint t, Duration h) override { on_.write(holds(t + h)); }

 private:
  bool holds(TimePoint t) const {
    const TimePoint in_period = time_zero + t.time_since_epoch() % every_;
    return in_period >= from_ && in_period < until_;
  }
  TimePoint from_, until_;
  Duration every_;
  Output<bool> on_;
};

std::unique_ptr<System> build(const std::string& text) {
  ScenarioBuilder builder;
  builder.models().add("pulse", "on in [from_ms, until_ms)", [](const std::string& n, const ConfigTable& p) {
    return std::unique_ptr<Component>(std::make_unique<Pulse>(n, p));
  });
  register_sections(builder);
  auto stimuli = std::make_unique<StimulusSection>();
  register_signal_stimulus_kinds(*stimuli);
  register_bus_stimulus_kinds(*stimuli);
  builder.add_section(std::move(stimuli));
  return builder.build(Scenario::parse(text, "s.toml"));
}

std::string error_of(const std::string& text) {
  try {
    build(text);
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), errc::bad_scenario) << e.what();
    return e.what();
  }
  return "no error";
}

// Every frame that ended on the bus "can", with a receiver "tester" attached to acknowledge.
struct Outcome {
  std::unique_ptr<System> system;
  std::vector<Transmission> frames;

  void on_frame(const Transmission& t) { frames.push_back(t); }
  CanBus& bus() const { return dynamic_cast<CanBusComponent&>(*system->find("can")).bus(); }
  const StimulusRecord& record(const std::string& name) const {
    for (const StimulusRecord& r : dynamic_cast<const StimulusReport&>(*system->find("stimuli")).records())
      if (r.name() == name) return r;
    throw std::runtime_error("no stimulus " + name);
  }
  std::vector<TimePoint> starts() const {
    std::vector<TimePoint> out;
    for (const Transmission& t : frames) out.push_back(t.arbitration_start);
    return out;
  }
};

std::unique_ptr<Outcome> run(const std::string& text) {
  auto r = std::make_unique<Outcome>();
  r->system = build(text);
  r->bus().attach("tester", DeviceOptions{});
  r->bus().add_observer(FrameHandler::member<&Outcome::on_frame>(r.get()));
  r->system->initialize();
  r->system->run_until(ScenarioBuilder::read_simulation(Scenario::parse(text, "s.toml")).stop_time);
  r->system->finish();
  return r;
}

// Lines 1-9; the first stimulus starts at line 10, its `name` at 11, `kind` at 12, `bus` at 13,
// and the keys given to send() from line 14 on.
std::string scenario(const std::string& stimuli, const std::string& pulse = "{}", const std::string& node = "") {
  return fmt::format(R"([simulation]
stop_time = "40ms"
[[plant]]
name = "pulse"
model = "pulse"
params = {}
[[bus]]
name = "can"
bitrate = 500_000
)",
                     pulse) +
         node + stimuli;
}

std::string send(const std::string& keys, const std::string& name = "obd") {
  return fmt::format("[[stimulus]]\nname = \"{}\"\nkind = \"can-send\"\nbus = \"can\"\n{}\n", name, keys);
}

TimePoint ms(std::int64_t v) { return time_zero + std::chrono::milliseconds(v); }

TEST(CanSend, AFrameStartsAtItsTimeOnAnIdleBus) {
  const auto r = run(scenario(send("id = 0x7DF\ndata = \"02 01 0D\"\nat = \"10ms\"")));
  ASSERT_EQ(r->frames.size(), 1u);
  const Transmission& t = r->frames[0];
  EXPECT_EQ(t.frame.id, CanId::standard(0x7DF));
  EXPECT_EQ(t.frame.dlc, 3);
  EXPECT_EQ(t.frame.data[0], 0x02);
  EXPECT_EQ(t.frame.data[1], 0x01);
  EXPECT_EQ(t.frame.data[2], 0x0D);
  EXPECT_EQ(r->bus().device(t.sender).name(), "stimulus/obd");
  EXPECT_EQ(t.queued, ms(10));
  EXPECT_EQ(t.arbitration_start, ms(10));
  // By hand: SOF, 11 identifier bits, RTR, IDE, r0, DLC (4), 24 data bits and CRC-15 (0x3CD)
  // are 58 bits,
  //   0 11111011111 000 0011 00000010 00000001 00001101 000001111001101
  // which take 7 stuff bits (after the runs of five in the identifier, in the DLC and data
  // and in the CRC), then 13 bits of tail: 78 bits, 156 us at 500 kbit/s.
  EXPECT_EQ(t.bits.stuff, 7);
  EXPECT_EQ(t.bits.total, 78);
  EXPECT_EQ(t.end, ms(10) + std::chrono::microseconds(156));
  EXPECT_EQ(r->record("obd").count(), 1u);
  EXPECT_EQ(r->record("obd").first(), ms(10));
  EXPECT_EQ(r->record("obd").target(), "bus can, id 0x7DF, from stimulus/obd");
}

TEST(CanSend, AFrameGoesThroughArbitrationAsAnyFrame) {
  // A traffic node queues 0x100 at 0, 10, 20 and 30 ms: at 10 ms it wins, and the
  // stimulus's frame starts when it ends.
  const std::string node = R"(  [[bus.node]]
  name = "ecu"
    [[bus.node.message]]
    id = 0x100
    period = "10ms"
    data = "00"
)";
  const auto r = run(scenario(send("id = 0x7DF\ndata = \"02 01 0D\"\nat = \"10ms\""), "{}", node));
  ASSERT_EQ(r->frames.size(), 5u);
  EXPECT_EQ(r->frames[1].frame.id, CanId::standard(0x100));
  EXPECT_EQ(r->frames[1].arbitration_start, ms(10));
  const Transmission& t = r->frames[2];
  EXPECT_EQ(t.frame.id, CanId::standard(0x7DF));
  EXPECT_EQ(t.queued, ms(10));
  EXPECT_EQ(t.arbitration_start, r->frames[1].end);
  EXPECT_EQ(t.attempts, 2u);
}

TEST(CanSend, APeriodSendsInItsWindow) {
  const auto r =
      run(scenario(send("id = 0x1234567\nextended = true\ndlc = 2\nperiod = \"5ms\"\nfrom = \"10ms\"\nuntil = "
                        "\"30ms\"")));
  EXPECT_EQ(r->starts(), (std::vector<TimePoint>{ms(10), ms(15), ms(20), ms(25)}));
  for (const Transmission& t : r->frames) {
    EXPECT_EQ(t.frame.id, CanId::extended_id(0x1234567));
    EXPECT_EQ(t.frame.dlc, 2);
    EXPECT_EQ(t.queued, t.arbitration_start);
  }
  EXPECT_EQ(r->record("obd").count(), 4u);
  EXPECT_EQ(r->record("obd").last(), ms(25));
}

TEST(CanSend, WhenSendsOnceAtTheTriggerOrEveryPeriodWhileItHolds) {
  // pulse.on holds at the commits at 3, 4 and 5 ms: the trigger is at 3 ms, the first frame at
  // 4 ms; a periodic one stops one macro step after the condition ends (at 6 ms): 4, 5, 6 ms.
  const std::string pulse = "{ from_ms = 3, until_ms = 6 }";
  EXPECT_EQ(run(scenario(send("id = 0x10\nwhen = \"pulse.on\""), pulse))->starts(), (std::vector<TimePoint>{ms(4)}));
  EXPECT_EQ(run(scenario(send("id = 0x10\nwhen = \"pulse.on\"\nperiod = \"1ms\""), pulse))->starts(),
            (std::vector<TimePoint>{ms(4), ms(5), ms(6)}));
  EXPECT_EQ(run(scenario(send("id = 0x10\nwhen = \"pulse.on\"\nperiod = \"2ms\""), pulse))->starts(),
            (std::vector<TimePoint>{ms(4), ms(6)}));
  // On at 3-5, 13-15, 23-25 and 33-35 ms: once, or with repeat each time it becomes true.
  const std::string every = "{ from_ms = 3, until_ms = 6, every_ms = 10 }";
  EXPECT_EQ(run(scenario(send("id = 0x10\nwhen = \"pulse.on\""), every))->starts(), (std::vector<TimePoint>{ms(4)}));
  const auto r = run(scenario(send("id = 0x10\nwhen = \"pulse.on\"\nrepeat = true"), every));
  EXPECT_EQ(r->starts(), (std::vector<TimePoint>{ms(4), ms(14), ms(24), ms(34)}));
  EXPECT_EQ(r->record("obd").count(), 4u);
}

TEST(CanSend, TheSameScenarioGivesTheSameHashAndAStimulusChangesIt) {
  const std::string with = scenario(send("id = 0x7DF\ndata = \"02 01 0D\"\nperiod = \"7ms\""));
  const std::string other = scenario(send("id = 0x7DF\ndata = \"02 01 0E\"\nperiod = \"7ms\""));
  const auto hash = [](const std::string& text) { return run(text)->system->kernel().trace().hex(); };
  EXPECT_EQ(hash(with), hash(with));
  EXPECT_NE(hash(with), hash(scenario("")));
  EXPECT_NE(hash(with), hash(other));
}

TEST(CanSend, TheReportCountsTheFrames) {
  const auto r = run(scenario(send("id = 0x7DF\nperiod = \"10ms\"")));
  nlohmann::json summary;
  r->system->report(summary);
  const nlohmann::json& s = summary.at("stimuli").at("obd");
  EXPECT_EQ(s.at("kind"), "can-send");
  EXPECT_EQ(s.at("target"), "bus can, id 0x7DF, from stimulus/obd");
  EXPECT_EQ(s.at("applied"), 5);  // 0, 10, 20, 30 and 40 ms
  EXPECT_DOUBLE_EQ(s.at("first_s").get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(s.at("last_s").get<double>(), 0.04);
}

TEST(CanSend, ItsKeysHaveLocatedErrors) {
  EXPECT_EQ(
      error_of(scenario("[[stimulus]]\nname = \"obd\"\nkind = \"can-send\"\nbus = \"cann\"\nid = 1\nat = \"1ms\"\n")),
      "s.toml:13:7: error: [[stimulus]] 'obd': 'bus' 'cann' is not a CAN bus of the scenario; did you mean "
      "'can'?");
  EXPECT_EQ(error_of(scenario(send("id = 0x800\nat = \"1ms\""))),
            "s.toml:14:6: error: [[stimulus]] 'obd': 'id' 0x800 does not fit 11 bits (set extended = true for a 29-bit "
            "id)");
  EXPECT_EQ(error_of(scenario(send("id = 1\ndata = \"01 2\"\nat = \"1ms\""))),
            "s.toml:15:8: error: [[stimulus]] 'obd': 'data' has an odd number of hex digits");
  EXPECT_EQ(error_of(scenario(send("id = 1\ndata = \"0x01\"\nat = \"1ms\""))),
            "s.toml:15:8: error: [[stimulus]] 'obd': 'data' is not hexadecimal bytes: 'x' is not a hex digit");
  EXPECT_EQ(error_of(scenario(send("id = 1\ndata = \"01 02\"\ndlc = 3\nat = \"1ms\""))),
            "s.toml:15:8: error: [[stimulus]] 'obd': 'data' has 2 bytes, but DLC 3 carries 3");
  EXPECT_EQ(error_of(scenario(send("id = 1\nfd = true\nat = \"1ms\""))),
            "s.toml:15:6: error: [[stimulus]] 'obd': 'fd' CAN FD frames need a bus of kind \"can-fd\"");
  EXPECT_EQ(error_of(scenario(send("id = 1"))),
            "s.toml:10:1: error: [[stimulus]] 'obd': a can-send needs 'at' (one frame), 'period' (one every period "
            "from 'from' to 'until') or 'when'");
  EXPECT_EQ(error_of(scenario(send("id = 1\nat = \"1ms\"\nperiod = \"1ms\""))),
            "s.toml:16:10: error: [[stimulus]] 'obd': 'period' and 'at' exclude each other: 'at' sends one frame, "
            "'period' one every period");
  EXPECT_EQ(error_of(scenario(send("id = 1\nperiod = \"0ms\""))),
            "s.toml:15:10: error: [[stimulus]] 'obd': 'period' must be above 0");
  EXPECT_EQ(error_of(scenario(send("id = 1\nat = \"1ms\"\nsender = \"x\""))),
            "s.toml:16:1: error: [[stimulus]] 'obd': unknown key 'sender'");
  EXPECT_EQ(error_of(scenario(send("id = 1\nwhen = \"pulse.of\""))),
            "s.toml:15:9: error: [[stimulus]] 'obd': 'when' no signal 'pulse.of'; did you mean 'pulse.on'?");
}

}  // namespace
}  // namespace vecusim::bus
