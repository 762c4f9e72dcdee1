// Com over a virtual CAN bus: what a sender's task writes at t_k is packed and sent in that
// instant's arbitration and seen by the receiver's task from its next activation on;
// transmission modes; deadline monitoring; confirmations; the driver layer's selector.
// com_probe sends tx_value = n * tx_step, tx_count = n, tx_flag = (n odd) at its n-th
// activation (n = 1 at t = 0) and copies what it received at the start of each activation.
#include <gtest/gtest.h>

#include <optional>

#include "vecu_test_support.hpp"
#include "vecusim/bus/can_bus_component.hpp"

namespace vecusim::vecu {
namespace {

using testing::at;
using testing::build;
using testing::test_plugin;
using testing::value;

std::string header(const std::string& stop, const std::string& timing = "exact") {
  // ideal_ack: some of these buses carry one vECU alone.
  return "[simulation]\nstop_time = \"" + stop +
         "\"\n\n[[bus]]\nname = \"can0\"\nbitrate = 500000\nideal_ack = true\ntiming = \"" + timing + "\"\n\n";
}

std::string probe(const std::string& name, const std::string& params = "{}", const std::string& can = "") {
  return "[[vecu]]\nname = \"" + name + "\"\nplugin = \"" + test_plugin("com_probe") +
         "\"\ncategory = 2\nparams = " + params + "\n[[vecu.can]]\nbus = \"can0\"\n" + can + "\n";
}

const std::string values_layout =
    "signals = [\n"
    "  { port = \"tx_value\", start_bit = 0, length = 16, factor = 0.5 },\n"
    "  { port = \"tx_count\", start_bit = 16, length = 16 },\n"
    "  { port = \"tx_flag\", start_bit = 32, length = 1 },\n"
    "]\n";

std::string rx_layout(const std::string& substitute = "") {
  return "signals = [\n"
         "  { port = \"rx_value\", start_bit = 0, length = 16, factor = 0.5" +
         substitute +
         " },\n"
         "  { port = \"rx_count\", start_bit = 16, length = 16 },\n"
         "  { port = \"rx_flag\", start_bit = 32, length = 1 },\n"
         "]\n";
}

std::string tx_pdu(const std::string& name, int id, const std::string& mode_and_period, const std::string& signals) {
  return "[[vecu.pdu]]\nname = \"" + name + "\"\nid = " + std::to_string(id) + "\ndirection = \"tx\"\nlength = 8\n" +
         mode_and_period + "\n" + signals + "\n";
}

std::string rx_pdu(int id, const std::string& extra, const std::string& signals) {
  return "[[vecu.pdu]]\nname = \"Values\"\nid = " + std::to_string(id) + "\ndirection = \"rx\"\nlength = 8\n" + extra +
         "\n" + signals + "\n";
}

std::uint64_t frames_of(System& system, std::uint32_t id) {
  auto& can = dynamic_cast<bus::CanBusComponent&>(*system.find("can0"));
  for (const auto& s : can.bus().id_statistics())
    if (s.id.value == id) return s.frames;
  return 0;
}

class PeriodicPdu : public ::testing::TestWithParam<const char*> {};

TEST_P(PeriodicPdu, TheReceiverSeesAtItsNextActivationWhatTheSenderWrote) {
  auto system =
      build(header("20ms", GetParam()) + probe("tx") + tx_pdu("Values", 0x100, "period = \"1ms\"", values_layout) +
            probe("rx") + rx_pdu(0x100, "", rx_layout()));
  // At 9 ms the sender's 10th activation writes 10; the frame goes out at 9 ms and the
  // receiver's activation at 10 ms reads it.
  system->run_until(at(10ms));
  EXPECT_EQ(value<std::int64_t>(*system, "rx.seen_count"), 10);
  EXPECT_EQ(value<double>(*system, "rx.seen_value"), 10.0);
  EXPECT_FALSE(value<bool>(*system, "rx.seen_flag"));
  EXPECT_EQ(value<std::int64_t>(*system, "rx.seen_rx_indications"), 10);  // frames of 0 .. 9 ms
  EXPECT_EQ(value<std::int64_t>(*system, "tx.seen_tx_confirmations"), 10);
  system->run_until(at(11ms));
  EXPECT_EQ(value<std::int64_t>(*system, "rx.seen_count"), 11);
  EXPECT_TRUE(value<bool>(*system, "rx.seen_flag"));
  // Exact timing: the frame of 11 ms is still on the bus at 11 ms; ideal: it was delivered
  // in the arbitration phase of 11 ms.
  EXPECT_EQ(frames_of(*system, 0x100), std::string(GetParam()) == "exact" ? 11u : 12u);
}

INSTANTIATE_TEST_SUITE_P(BusTiming, PeriodicPdu, ::testing::Values("exact", "ideal"));

TEST(Com, ScaledSignalsAreQuantizedToTheirResolution) {
  // n = 8 at 7 ms: 8 * 0.3 = 2.4, raw 2.4 / 0.5 = 4.8 -> 5, received as 2.5.
  auto system =
      build(header("10ms") + probe("tx", "{ tx_step = 0.3 }") +
            tx_pdu("Values", 0x100, "period = \"1ms\"", values_layout) + probe("rx") + rx_pdu(0x100, "", rx_layout()));
  system->run_until(at(8ms));
  EXPECT_EQ(value<double>(*system, "rx.seen_value"), 2.5);
  EXPECT_FALSE(system->signals().find("tx.tx_value").has_value());  // a Com signal, not a kernel signal
}

TEST(Com, OnChangeAndMixedTransmission) {
  const std::string hold = "signals = [ { port = \"tx_hold\", start_bit = 0, length = 16 } ]";
  const std::string count = "signals = [ { port = \"tx_count\", start_bit = 0, length = 16 } ]";
  auto system =
      build(header("11ms") + probe("tx", "{ hold = 7.0 }") + tx_pdu("Hold", 0x101, "tx_mode = \"on-change\"", hold) +
            tx_pdu("Count", 0x102, "tx_mode = \"on-change\"", count) +
            tx_pdu("Mixed", 0x103, "tx_mode = \"mixed\"\nperiod = \"5ms\"", hold));
  system->run_until(at(10500us));
  // tx_hold goes from 0 to 7 at the first activation and then stays: one frame for Hold;
  // Mixed: that change at 0 ms, then its period at 5 and 10 ms (the change at 0 ms and the
  // period's first instance coincide: the main function sends after the task's end did).
  EXPECT_EQ(frames_of(*system, 0x101), 1u);
  EXPECT_EQ(frames_of(*system, 0x102), 11u);  // tx_count changes at every activation, 0 .. 10 ms
  EXPECT_EQ(frames_of(*system, 0x103), 4u);   // on change at 0; periodic at 0, 5, 10
}

TEST(Com, AChangeBelowTheResolutionSendsNothing) {
  // tx_value = n * 0.01 with 1 per bit: raw round(n * 0.01) stays 0 up to n = 49 and is 1
  // from n = 50 (t = 49 ms) to n = 149: exactly one frame in 100 ms.
  const std::string value_signal = "signals = [ { port = \"tx_value\", start_bit = 0, length = 16 } ]";
  auto system = build(header("100ms") + probe("tx", "{ tx_step = 0.01 }") +
                      tx_pdu("Value", 0x100, "tx_mode = \"on-change\"", value_signal));
  system->run_until(at(48ms));
  EXPECT_EQ(frames_of(*system, 0x100), 0u);
  system->run_until(at(100ms));
  EXPECT_EQ(frames_of(*system, 0x100), 1u);
}

TEST(Com, DeadlineMonitoringSubstitutesWhenNothingArrives) {
  // No sender: the deadline of 5 ms passes at 5 ms (the Com main function runs after the
  // application's task at that instant), so the task sees the substitute from 6 ms on.
  auto system =
      build(header("10ms") + probe("rx") + rx_pdu(0x100, "timeout = \"5ms\"", rx_layout(", timeout_value = -1.0")));
  system->run_until(at(5ms));
  EXPECT_EQ(value<double>(*system, "rx.seen_value"), 0.0);
  EXPECT_EQ(value<std::int64_t>(*system, "rx.seen_rx_timeouts"), 0);
  system->run_until(at(6ms));
  EXPECT_EQ(value<double>(*system, "rx.seen_value"), -1.0);
  EXPECT_EQ(value<std::int64_t>(*system, "rx.seen_rx_timeouts"), 1);
  EXPECT_EQ(value<std::int64_t>(*system, "rx.seen_count"), 0);  // no substitute: keeps its value
}

TEST(Com, DeadlineMonitoringRestartsWithEveryReception) {
  // Frames every 10 ms (ending about 0.2 ms after 0, 10, ...); deadline 3 ms, checked every
  // 3 ms: at 6 ms (5.8 ms without a frame) and at 15 ms (4.8 ms), not at 3, 9 or 12 ms.
  auto system = build(header("20ms") + probe("tx") + tx_pdu("Values", 0x100, "period = \"10ms\"", values_layout) +
                      probe("rx") + rx_pdu(0x100, "timeout = \"3ms\"", rx_layout(", timeout_value = -1.0")));
  system->run_until(at(7ms));
  EXPECT_EQ(value<double>(*system, "rx.seen_value"), -1.0);
  system->run_until(at(11ms));
  EXPECT_EQ(value<double>(*system, "rx.seen_value"), 11.0);  // the sender's 11th activation, at 10 ms
  EXPECT_EQ(value<std::int64_t>(*system, "rx.seen_rx_timeouts"), 1);
  system->run_until(at(16ms));
  EXPECT_EQ(value<std::int64_t>(*system, "rx.seen_rx_timeouts"), 2);
}

struct FrameOrder {
  std::vector<std::uint32_t> ids;
  static void on_frame(void* self, const bus::Transmission& t) {
    static_cast<FrameOrder*>(self)->ids.push_back(t.frame.id.value);
  }
};

std::vector<std::uint32_t> first_frames(const std::string& can_keys) {
  const std::string count = "signals = [ { port = \"tx_count\", start_bit = 0, length = 16 } ]";
  const std::string val = "signals = [ { port = \"tx_value\", start_bit = 0, length = 16 } ]";
  auto system = build(header("1ms") + probe("tx", "{}", can_keys) + tx_pdu("Count", 0x100, "period = \"1ms\"", count) +
                      tx_pdu("Value", 0x200, "period = \"1ms\"", val));
  FrameOrder order;
  dynamic_cast<bus::CanBusComponent&>(*system->find("can0")).bus().add_observer({&FrameOrder::on_frame, &order});
  system->run_until(at(999us));
  return order.ids;
}

TEST(Com, TheDriverLayerHandsTheMacWhatItsSelectorAsksFor) {
  EXPECT_EQ(first_frames(""), (std::vector<std::uint32_t>{0x100, 0x200}));  // protocol layer: by priority
  EXPECT_EQ(first_frames("layer = \"driver\"\nselector = \"highest\"\n"), (std::vector<std::uint32_t>{0x100, 0x200}));
  // A driver that hands out its lowest-priority frame first sends it first.
  EXPECT_EQ(first_frames("layer = \"driver\"\nselector = \"lowest\"\n"), (std::vector<std::uint32_t>{0x200, 0x100}));
  EXPECT_EQ(first_frames("layer = \"driver\"\nqueue = \"fifo\"\n"), (std::vector<std::uint32_t>{0x100, 0x200}));
}

TEST(Com, AFullDriverQueueDropsFrames) {
  // One place in the driver's queue: the second PDU of an instant finds it full.
  const std::string count = "signals = [ { port = \"tx_count\", start_bit = 0, length = 16 } ]";
  auto system =
      build(header("4ms") + probe("tx", "{}", "layer = \"driver\"\nqueue_size = 1\n") +
            tx_pdu("Count", 0x100, "period = \"1ms\"", count) + tx_pdu("Count2", 0x200, "period = \"1ms\"", count));
  system->run_until(at(4ms));
  EXPECT_EQ(frames_of(*system, 0x100), 4u);  // 0, 1, 2, 3 ms ended; 4 ms still on the bus
  EXPECT_EQ(frames_of(*system, 0x200), 0u);
  // The first drop is logged (observable), with the count so far.
  const auto& log = testing::vecu(*system, "tx").log();
  ASSERT_FALSE(log.empty());
  EXPECT_EQ(log.front().time, at(0ms));
  EXPECT_EQ(log.front().text, "CAN driver queue on 'can0' is full: frame 0x200 dropped (the first drop)");
}

// A build that fails after its [[vecu]] entries (at an unknown key, say) never reaches
// connect(). The next build must put only its own vECUs on its buses, also when its system
// is made in the place of the failed build's (here in the same storage, so that the
// address is the same).
TEST(Com, ABuildAfterAFailedOneAttachesOnlyItsOwnVecus) {
  const Scenario failed = Scenario::parse(header("10ms") + probe("a"), "failed.toml");
  const Scenario next = Scenario::parse(header("10ms"), "next.toml");
  ModelRegistry models;
  bus::BusSection buses;
  VecuSection vecus;
  std::optional<System> system;
  system.emplace(ScenarioBuilder::read_simulation(failed).system);
  {
    BuildContext ctx{*system, failed, models};
    buses.begin(ctx);
    vecus.begin(ctx);
    for (const ConfigTable& entry : failed.root().tables("bus")) buses.build(entry, ctx);
    for (const ConfigTable& entry : failed.root().tables("vecu")) vecus.build(entry, ctx);
  }
  system.emplace(ScenarioBuilder::read_simulation(next).system);
  BuildContext ctx{*system, next, models};
  buses.begin(ctx);
  vecus.begin(ctx);
  for (const ConfigTable& entry : next.root().tables("bus")) buses.build(entry, ctx);
  vecus.connect(ctx);
  auto* can0 = dynamic_cast<bus::CanBusComponent*>(system->find("can0"));
  ASSERT_NE(can0, nullptr);
  EXPECT_EQ(can0->bus().device_count(), 0u);
}

// The same through one builder: the failed build is refused with its error, the next one
// runs with its own vECU only.
TEST(Com, OneBuilderBuildsAgainAfterAFailedBuild) {
  ScenarioBuilder builder;
  plants::register_basic_models(builder.models());
  bus::register_sections(builder);
  register_sections(builder);
  EXPECT_THROW(builder.build(Scenario::parse(header("10ms") + probe("a") + "[extra]\nx = 1\n", "failed.toml")), Error);
  auto system = builder.build(Scenario::parse(header("10ms") + probe("b"), "next.toml"));
  system->initialize(nullptr);
  system->run_until(at(10ms));
  auto& can0 = dynamic_cast<bus::CanBusComponent&>(*system->find("can0"));
  ASSERT_EQ(can0.bus().device_count(), 1u);
  EXPECT_EQ(can0.bus().device(bus::NodeIndex{0}).name(), "b");
}

}  // namespace
}  // namespace vecusim::vecu
