// The [[bus]] section: building buses and traffic nodes from TOML, strict key checking,
// errors with locations, results (summary, can_frames.csv, trace hash).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <vector>

#include <nlohmann/json.hpp>

#include "vecusim/bus/can_bus_component.hpp"
#include "vecusim/bus/scenario_section.hpp"
#include "vecusim/error.hpp"
#include "vecusim/scenario.hpp"
#include "frame_log.hpp"

namespace vecusim::bus {
namespace {

const char* two_nodes = R"(
[simulation]
stop_time = "100ms"
seed = 3

[[bus]]
name = "body"
bitrate = 500_000

  [[bus.node]]
  name = "door"
    [[bus.node.message]]
    id = 0x000
    period = "10ms"
    data = "00 00 00 00 00 00 00 00"

  [[bus.node]]
  name = "light"
    [[bus.node.message]]
    name = "lamp_status"
    id = 0x555
    period = "20ms"
    offset = "1ms"
    jitter = "100us"
    data = "5555555555555555"
    [[bus.node.message]]
    id = 0x1234567
    extended = true
    period = "50ms"
    counter = true
)";

std::unique_ptr<System> build(std::string_view text, const std::vector<std::string>& overrides = {}) {
  ScenarioBuilder builder;
  register_sections(builder);
  return builder.build(Scenario::parse(text, "test.toml", overrides));
}

// The [simulation] table goes last, so that line numbers in messages are those of `text`.
std::string error_of(const std::string& text) {
  try {
    build(text + "[simulation]\nstop_time = \"1s\"\n");
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(BusScenario, TwoNodesRunAndReport) {
  const auto dir = std::filesystem::temp_directory_path() / "vecusim_bus_scenario_test";
  std::filesystem::remove_all(dir);
  auto system = build(two_nodes);
  auto* can = dynamic_cast<CanBusComponent*>(system->find("body"));
  ASSERT_NE(can, nullptr);
  EXPECT_EQ(can->kind(), "can bus");
  {
    ResultFiles results(dir);
    system->initialize(&results);
    system->run_until(TimePoint{100ms});
    system->finish();
    results.commit();
  }
  // 0x000 at 0, 10, ..., 100 ms (11, the last one ends after 100 ms: 10 complete), 0x555 at
  // 1 + jitter, 21, ..., 81 (5), the extended one at 0 and 50 ms (2).
  EXPECT_EQ(can->bus().frames(), 10u + 5u + 2u);
  nlohmann::json summary;
  system->report(summary);
  const auto& bus = summary["buses"]["body"];
  EXPECT_EQ(bus["frames"], 17);
  ASSERT_EQ(bus["ids"].size(), 3u);
  EXPECT_EQ(bus["ids"][0]["id"], "0x000");
  // 0x000 with zeros: 127 bits = 254 us, never blocked at 0 ms? At 0 the extended frame
  // (base id 0x048) competes and loses, so 0x000 always goes first: 254 us every time.
  EXPECT_DOUBLE_EQ(bus["ids"][0]["response_max_s"].get<double>(), 254e-6);
  EXPECT_DOUBLE_EQ(bus["ids"][0]["response_min_s"].get<double>(), 254e-6);
  EXPECT_EQ(bus["ids"][0]["rta"]["schedulable"], true);
  EXPECT_EQ(bus["deadline_misses"].size(), 0u);
  // Load = busy / 100 ms; busy = 10 * 254 us + 5 * 224 us (0x555 frame: 112 bits) + 2 * C(ext).
  const double busy = bus["busy_s"].get<double>();
  EXPECT_NEAR(bus["load"].get<double>(), busy / 0.1, 1e-12);
  EXPECT_GT(busy, 10 * 254e-6 + 5 * 224e-6);

  const std::string csv = slurp(dir / "can_frames.csv");
  std::istringstream lines(csv);
  std::string line;
  std::getline(lines, line);
  EXPECT_EQ(
      line,
      "bus,sender,id,extended,fd,brs,dlc,data,t_queued,t_arb_start,t_end,bits,stuff_bits,attempts,kind,error,node,"
      "bit,tec,rec");
  std::getline(lines, line);
  EXPECT_EQ(line, "body,door,0x0,0,0,0,8,0000000000000000,0,0,0.000254,127,16,1,frame,,,,,");
  int count = 1;
  while (std::getline(lines, line)) ++count;
  EXPECT_EQ(count, 17);
  EXPECT_NE(csv.find("body,light,0x555,0,0,0,8,5555555555555555,"), std::string::npos);
  EXPECT_NE(csv.find(",112,1,"), std::string::npos);  // 0x555 / 0x55: 112 bits, 1 stuff bit
  std::filesystem::remove_all(dir);
  EXPECT_NE(can->summary_text().find("bus 'body' (can, 500 kbit/s, exact): 17 frames"), std::string::npos);
}

TEST(BusScenario, SameScenarioGivesTheSameTraceHashAndSeedChangesJitter) {
  auto run = [](const std::vector<std::string>& overrides) {
    auto system = build(two_nodes, overrides);
    system->initialize(nullptr);
    system->run_until(TimePoint{100ms});
    system->finish();
    return system->kernel().trace().hex();
  };
  EXPECT_EQ(run({}), run({}));
  EXPECT_NE(run({}), run({"simulation.seed=4"}));
}

TEST(BusScenario, UnknownKeysAreErrorsWithSuggestion) {
  EXPECT_EQ(error_of("[[bus]]\nname = \"b\"\nbitrat = 500_000\n"),
            "test.toml:3:1: error: [[bus]] 'b': unknown key 'bitrat'; did you mean 'bitrate'?");
  EXPECT_EQ(error_of("[[bus]]\nname = \"b\"\n[[bus.node]]\nname = \"n\"\nqueue_sise = 3\n"),
            "test.toml:5:1: error: [[bus.node]] 'n' of bus 'b': unknown key 'queue_sise'; did you mean 'queue_size'?");
  EXPECT_EQ(
      error_of("[[bus]]\nname = \"b\"\n[[bus.node]]\nname = \"n\"\n[[bus.node.message]]\nid = 1\nperiod = \"1ms\"\n"
               "perod = \"2ms\"\n"),
      "test.toml:8:1: error: [[bus.node.message]] #1 of node 'n': unknown key 'perod'; did you mean 'period'?");
}

TEST(BusScenario, InvalidFramesAndValuesAreRefusedWithTheirLocation) {
  const std::string head =
      "[[bus]]\nname = \"b\"\n[[bus.node]]\nname = \"n\"\n[[bus.node.message]]\nperiod = \"1ms\"\n";
  EXPECT_EQ(error_of(head + "id = 0x800\n"),
            "test.toml:7:6: error: [[bus.node.message]] #1 of node 'n': 'id' 0x800 does not fit 11 bits (set extended "
            "= true for a 29-bit id)");
  EXPECT_EQ(
      error_of(head + "id = 1\nfd = true\n"),
      "test.toml:8:6: error: [[bus.node.message]] #1 of node 'n': 'fd' CAN FD frames need a bus of kind \"can-fd\"");
  EXPECT_EQ(error_of(head + "id = 1\ndlc = 4\ndata = \"0102\"\n"),
            "test.toml:9:8: error: [[bus.node.message]] #1 of node 'n': 'data' has 2 bytes, but DLC 4 carries 4");
  EXPECT_EQ(
      error_of("[[bus]]\nname = \"b\"\nkind = \"can-fd\"\n[[bus.node]]\nname = \"n\"\n[[bus.node.message]]\n"
               "period = \"1ms\"\nid = 1\nfd = true\ndata = \"00000000000000000000\"\n"),
      "test.toml:10:8: error: [[bus.node.message]] #1 of node 'n': 'data' has 10 bytes, which no CAN FD DLC announces");
  EXPECT_EQ(error_of(head + "id = 1\njitter = \"2ms\"\n"),
            "test.toml:8:10: error: [[bus.node.message]] #1 of node 'n': 'jitter' must be between 0 and the period");
  EXPECT_EQ(error_of("[[bus]]\nname = \"b\"\ndata_bitrate = 2_000_000\n"),
            "test.toml:3:16: error: [[bus]] 'b': 'data_bitrate' needs kind = \"can-fd\"");
  EXPECT_EQ(error_of("[[bus]]\nname = \"b\"\ntiming = \"idel\"\n"),
            "test.toml:3:10: error: [[bus]] 'b': 'timing' is 'idel', which is not one of 'exact', 'ideal'; did you "
            "mean 'ideal'?");
}

TEST(BusScenario, FdBusWithIdealTiming) {
  auto system = build(R"(
[[bus]]
name = "fd"
kind = "can-fd"
bitrate = 500_000
data_bitrate = 2_000_000
timing = "ideal"
  [[bus.node]]
  name = "n"
    [[bus.node.message]]
    id = 0x10
    fd = true
    brs = true
    dlc = 15
    period = "1ms"
    counter = true
[simulation]
stop_time = "10ms"
)");
  system->initialize(nullptr);
  system->run_until(TimePoint{10ms});
  system->finish();
  auto* can = dynamic_cast<CanBusComponent*>(system->find("fd"));
  ASSERT_NE(can, nullptr);
  EXPECT_EQ(can->kind(), "can-fd bus");
  EXPECT_EQ(can->bus().frames(), 11u);  // 0, 1, ..., 10 ms, each delivered at once
  EXPECT_EQ(can->bus().busy_time(), Duration{0});
  EXPECT_EQ(can->bus().id_statistics()[0].max_response, Duration{0});
}

TEST(BusScenario, ReadBusesWithoutBuilding) {
  const auto buses = read_buses(Scenario::parse(two_nodes, "test.toml"));
  ASSERT_EQ(buses.size(), 1u);
  EXPECT_EQ(buses[0].nodes.size(), 2u);
  EXPECT_EQ(buses[0].nodes[1].messages[0].name, "lamp_status");
  EXPECT_EQ(buses[0].nodes[1].messages[0].jitter, 100us);
}

}  // namespace
}  // namespace vecusim::bus

namespace vecusim::bus {
namespace {

std::unique_ptr<System> build_file(const std::string& name, const std::vector<std::string>& overrides = {}) {
  ScenarioBuilder builder;
  register_sections(builder);
  return builder.build(Scenario::load(std::string(VECUSIM_SOURCE_DIR) + "/configs/bus/" + name, overrides));
}

std::uint64_t run_frames(System& system, TimePoint until) {
  system.initialize(nullptr);
  system.run_until(until);
  system.finish();
  return dynamic_cast<CanBusComponent&>(*system.components().front()).bus().frames();
}

TEST(BusExamples, TwoNodes) {
  auto system = build_file("two_nodes.toml");
  // door_status every 10 ms (100), door_counter every 100 ms (10), lamp_status at 1 ms + k 20 ms (50).
  EXPECT_EQ(run_frames(*system, TimePoint{1s}), 160u);
}

TEST(BusExamples, W2PeriodicFirstTwoSeconds) {
  auto system = build_file("w2_periodic.toml", {"simulation.stop_time=2s"});
  // 8 nodes, each with the 8 periods: 2 s / P summed = 200 + 100 + 100 + 50 + 50 + 20 + 10 + 10
  // = 540 per node. Releases at 2 s itself are not finished by 2 s; the backlog of 1.99 s is.
  EXPECT_EQ(run_frames(*system, TimePoint{2s}), 8u * 540u);
}

TEST(BusExamples, HighLoadIsSchedulableAndWithinItsBounds) {
  auto system = build_file("high_load_125k.toml", {"simulation.stop_time=2s"});
  run_frames(*system, TimePoint{2s});
  auto& can = dynamic_cast<CanBusComponent&>(*system->components().front());
  const auto rta = can.schedulability();
  ASSERT_EQ(rta.size(), 18u);
  const auto messages = can.periodic_messages();
  for (std::size_t k = 0; k < rta.size(); ++k) {
    EXPECT_TRUE(rta[k].schedulable) << messages[k].message.id.value;
    for (const IdStatistics& s : can.bus().id_statistics())
      if (s.id == messages[k].message.id) {
        EXPECT_LE(s.max_response, rta[k].response);
      }
  }
}

}  // namespace
}  // namespace vecusim::bus

namespace vecusim::bus {
namespace {

// Two buses with one node each (acknowledged ideally): a sends 0x10 every 10 ms, b
// (125 kbit/s) 0x20 every 5 ms.
const char* two_buses = R"(
[[bus]]
name = "a"
ideal_ack = true
  [[bus.node]]
  name = "n"
    [[bus.node.message]]
    id = 0x10
    period = "10ms"
[[bus]]
name = "b"
bitrate = 125_000
ideal_ack = true
  [[bus.node]]
  name = "m"
    [[bus.node.message]]
    id = 0x20
    period = "5ms"
[simulation]
stop_time = "100ms"
)";

// What a vECU section does after the bus section: find the bus by name, attach a device.
TEST(BusScenario, AnotherComponentFindsTheBusAndAttaches) {
  auto system = build(two_buses);

  auto* a = dynamic_cast<CanBusComponent*>(system->find("a"));
  auto* b = dynamic_cast<CanBusComponent*>(system->find("b"));
  ASSERT_NE(a, nullptr);
  ASSERT_NE(b, nullptr);
  // A gateway: every frame of bus a is forwarded to bus b with id + 0x100.
  struct Gateway {
    NetworkInterface* out = nullptr;
    int seen = 0;
    void on_receive(const Transmission& t) {
      ++seen;
      CanFrame f = t.frame;
      f.id.value += 0x100;
      out->add(f);
    }
  } gw;
  DeviceOptions in;
  in.on_receive = FrameHandler::member<&Gateway::on_receive>(&gw);
  a->attach("gateway", in);
  gw.out = &b->attach("gateway", DeviceOptions{});
  const auto dir = std::filesystem::temp_directory_path() / "vecusim_bus_two_buses";
  std::filesystem::remove_all(dir);
  {
    ResultFiles results(dir);
    system->initialize(&results);
    system->run_until(TimePoint{100ms});
    system->finish();
    results.commit();
  }
  EXPECT_EQ(gw.seen, 10);  // 0, 10, ..., 90 ms
  const auto stats = b->bus().id_statistics();
  ASSERT_EQ(stats.size(), 2u);
  EXPECT_EQ(stats[1].id.value, 0x110u);
  EXPECT_EQ(stats[1].frames, 10u);
  // One can_frames.csv with the lines of both buses, in the order the frames ended.
  const std::string csv = slurp(dir / "can_frames.csv");
  EXPECT_NE(csv.find("\na,n,0x10,"), std::string::npos);
  EXPECT_NE(csv.find("\nb,gateway,0x110,"), std::string::npos);
  EXPECT_NE(csv.find("\nb,m,0x20,"), std::string::npos);
  EXPECT_LT(csv.find("\na,n,0x10,"), csv.find("\nb,gateway,0x110,"));
  std::filesystem::remove_all(dir);
}

std::size_t count_of(const std::string& text, const std::string& part) {
  std::size_t n = 0;
  for (std::size_t at = text.find(part); at != std::string::npos; at = text.find(part, at + 1)) ++n;
  return n;
}

// Runs `system` for 100 ms with its results in `dir`; its can_frames.csv.
std::string frames_of_100ms(System& system, const std::filesystem::path& dir) {
  std::filesystem::remove_all(dir);
  {
    ResultFiles results(dir);
    system.initialize(&results);
    system.run_until(TimePoint{100ms});
    system.finish();
    results.commit();
  }
  std::string csv = slurp(dir / "can_frames.csv");
  std::filesystem::remove_all(dir);
  return csv;
}

// Frames at 0, 10, ..., 90 ms on bus a and 0, 5, ..., 95 ms on bus b.
void expect_both_buses(const std::string& csv, int build) {
  EXPECT_EQ(count_of(csv, "\na,n,0x10,"), 10u) << "build " << build;
  EXPECT_EQ(count_of(csv, "\nb,m,0x20,"), 20u) << "build " << build;
}

// A builder builds as often as asked (an FMU rebuilds its scenario at every reset), and a
// System may be made in the very place of the one before. The second bus of a build must
// share the frame log of this build's first bus, never that of a bus already destroyed.
// Here each system is made in the storage of the last one, so that its address is the same.
TEST(BusScenario, ABuildInThePlaceOfTheLastSystemSharesNothingWithIt) {
  const Scenario scenario = Scenario::parse(two_buses, "test.toml");
  const SystemOptions options = ScenarioBuilder::read_simulation(scenario).system;
  ModelRegistry models;
  BusSection section;
  std::optional<System> system;
  const auto dir = std::filesystem::temp_directory_path() / "vecusim_bus_rebuilt_in_place";
  for (int build = 0; build < 3; ++build) {
    system.emplace(options);
    BuildContext ctx{*system, scenario, models};
    section.begin(ctx);
    for (const ConfigTable& entry : scenario.root().tables("bus")) section.build(entry, ctx);
    expect_both_buses(frames_of_100ms(*system, dir), build);
  }
}

// The same through the builder, one system after another as an FMU makes them.
TEST(BusScenario, BuildingAgainGivesTheSameFramesEachTime) {
  ScenarioBuilder builder;
  register_sections(builder);
  const Scenario scenario = Scenario::parse(two_buses, "test.toml");
  const auto dir = std::filesystem::temp_directory_path() / "vecusim_bus_rebuilt";
  std::unique_ptr<System> system;
  for (int build = 0; build < 3; ++build) {
    system.reset();
    system = builder.build(scenario);
    expect_both_buses(frames_of_100ms(*system, dir), build);
  }
}

}  // namespace
}  // namespace vecusim::bus

namespace vecusim::bus {
namespace {

TEST(BusExamples, W1RoundsGoByIdentifierAndStopAfterTheirFrames) {
  auto system = build_file("w1_rounds_8.toml", {"bus.w1.stop_after_frames=8000"});
  system->initialize(nullptr);
  EXPECT_EQ(system->run_until(TimePoint{1h}), Kernel::RunResult::stopped);
  system->finish();
  auto& can = dynamic_cast<CanBusComponent&>(*system->components().front());
  EXPECT_EQ(can.bus().frames(), 8000u);
  // 1000 rounds; in each, every node once, in identifier order: node i's frame waits for
  // the i frames with lower identifiers of its round, so its queueing delay is their time.
  const auto stats = can.bus().id_statistics();
  ASSERT_EQ(stats.size(), 8u);
  for (const IdStatistics& s : stats) EXPECT_EQ(s.frames, 1000u) << s.id.value;
  EXPECT_EQ(stats[0].max_queueing, Duration{0});
  for (std::size_t i = 1; i < stats.size(); ++i) EXPECT_GT(stats[i].max_queueing, stats[i - 1].max_queueing);
  EXPECT_TRUE(can.periodic_messages().empty());  // rounds have no periods to analyse
}

TEST(BusScenario, RoundsModeKeys) {
  const std::string head = "[[bus]]\nname = \"b\"\n[[bus.node]]\nname = \"n\"\nmode = \"rounds\"\n";
  EXPECT_EQ(error_of(head + "[[bus.node.message]]\nid = 1\n"),
            "test.toml:3:1: error: [[bus.node]] 'n' of bus 'b': missing key 'round_frames'");
  EXPECT_EQ(error_of(head + "round_frames = 2\n[[bus.node.message]]\nid = 1\nperiod = \"1ms\"\n"),
            "test.toml:9:10: error: [[bus.node.message]] #1 of node 'n': 'period' is not used by a node with mode = "
            "\"rounds\"");
  EXPECT_EQ(error_of("[[bus]]\nname = \"b\"\n[[bus.node]]\nname = \"n\"\nround_frames = 2\n"),
            "test.toml:5:16: error: [[bus.node]] 'n' of bus 'b': 'round_frames' needs mode = \"rounds\"");
}

}  // namespace
}  // namespace vecusim::bus

namespace vecusim::bus {
namespace {

// can_frames.csv rows with every field that is not the default (an extended identifier,
// the FD and BRS flags, a DLC of 9 (12 bytes), times with decimals, fixed stuff bits, a
// lost arbitration), then an FD frame without BRS; written out by hand from the header.
TEST(FrameLog, ARowHasEveryFieldInTheHeadersOrder) {
  BusConfig config;
  config.name = "pt";
  config.fd = true;
  CanBus bus{config};
  DeviceOptions fd;
  fd.fd = true;
  bus.attach("ecu", fd);
  FrameLogFile file;
  FrameLog log(file, bus);
  Transmission t;
  t.frame.id = CanId::extended_id(0x18DAF110);
  t.frame.fd = true;
  t.frame.brs = true;
  t.frame.dlc = 9;
  for (std::uint8_t i = 0; i < 12; ++i) t.frame.data[i] = static_cast<std::uint8_t>(i * 17);
  t.sender = NodeIndex{0};
  t.queued = TimePoint{std::chrono::microseconds(1500)};
  t.arbitration_start = TimePoint{std::chrono::microseconds(1750)};
  t.end = TimePoint{std::chrono::nanoseconds(1'982'125)};
  t.bits = {189, 11, 6, 120};
  t.attempts = 2;
  log.on_frame(t);
  t.frame = CanFrame::make(CanId::standard(0x7), std::vector<std::uint8_t>{0xAB}, true, false);
  t.bits = {56, 3, 0, 0};
  t.attempts = 1;
  log.on_frame(t);
  EXPECT_EQ(fmt::to_string(file.buffer()),
            "pt,ecu,0x18DAF110,1,1,1,9,00112233445566778899AABB,0.0015,0.00175,0.001982125,189,17,2,frame,,,,,\n"
            "pt,ecu,0x7,0,1,0,1,AB,0.0015,0.00175,0.001982125,56,3,1,frame,,,,,\n");
}

// An error frame: a line per node that took part, the first detector first, written out by
// hand from the header.
TEST(FrameLog, AnErrorFrameHasALinePerNodeThatTookPart) {
  CanBus bus{BusConfig{}};
  bus.attach("a", DeviceOptions{});
  bus.attach("b", DeviceOptions{});
  bus.attach("c", DeviceOptions{});
  FrameLogFile file;
  FrameLog log(file, bus);
  BusError e;
  e.frame.frame = CanFrame::make(CanId::standard(0x120), std::vector<std::uint8_t>{0x01, 0x02});
  e.frame.sender = NodeIndex{0};
  e.frame.queued = TimePoint{std::chrono::microseconds(1000)};
  e.frame.arbitration_start = TimePoint{std::chrono::microseconds(1002)};
  e.frame.end = TimePoint{std::chrono::microseconds(1100)};
  e.frame.bits = {80, 3, 0, 0};
  e.frame.attempts = 1;
  e.bit = 30;
  e.first_detector = NodeIndex{1};
  std::vector<NodeErrorView> nodes(3);
  nodes[0] = {NodeIndex{0}, NodeRole::transmitter, true, ErrorKind::bit, 33, 8, 0, ErrorState::active};
  nodes[1] = {NodeIndex{1}, NodeRole::receiver, true, ErrorKind::stuff, 30, 0, 9, ErrorState::active};
  nodes[2] = {NodeIndex{2}, NodeRole::receiver, false, ErrorKind::bit, 0, 0, 0, ErrorState::bus_off};
  e.nodes = nodes;
  log.on_error(e);
  EXPECT_EQ(fmt::to_string(file.buffer()),
            "can,a,0x120,0,0,0,2,0102,0.001,0.001002,0.0011,31,3,1,error,stuff,b,30,0,9\n"
            "can,a,0x120,0,0,0,2,0102,0.001,0.001002,0.0011,31,3,1,error,bit,a,33,8,0\n");
}

}  // namespace
}  // namespace vecusim::bus
