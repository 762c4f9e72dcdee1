// Steady state allocates nothing per frame: the rest-bus nodes (periodic and on-change
// messages, plant-driven signals) and a trace replay, on a bus, over a second of simulated
// time after a warm-up. The global operator new is counted (this file is its own test
// executable for that reason).
#include <gtest/gtest.h>

#include "allocation_counter.hpp"
#include "support.hpp"
#include "vecusim/trace/reader.hpp"

using vecusim::test::allocations;

namespace vecusim::restbus {
namespace {

using namespace std::chrono_literals;

struct Count {
  std::uint64_t frames = 0;
  void on_frame(const bus::Transmission&) { ++frames; }
};

long allocations_while_running(const std::filesystem::path& scenario, const std::string& bus_name, Count& count) {
  auto system = test::build(scenario);
  auto* bus = dynamic_cast<bus::CanBusComponent*>(system->find(bus_name));
  bus->bus().add_observer(bus::FrameHandler::member<&Count::on_frame>(&count));
  system->initialize(nullptr);
  system->run_until(TimePoint(200ms));  // warm-up: every identifier seen, every buffer at its size
  const std::uint64_t frames_before = count.frames;
  const long before = allocations();
  system->run_until(TimePoint(1200ms));
  const long during = allocations() - before;
  count.frames -= frames_before;
  system->finish();
  return during;
}

TEST(NoAllocation, RestbusNodesAllocateNothingPerFrame) {
  test::TempDir dir("alloc_restbus");
  dir.copy(test::data_dir / "chassis.dbc");
  const auto scenario = dir.write("s.toml", R"([simulation]
stop_time = "2s"
[[bus]]
name = "chassis"
dbc = "chassis.dbc"
nodes = ["ABS", "EPS", "Body"]
[[plant]]
name = "speed"
model = "source"
params = { shape = "sine", offset = 50.0, amplitude = 20.0, frequency_hz = 5.0 }
[[plant]]
name = "warning"
model = "source"
params = { shape = "sine", offset = 1.5, amplitude = 1.5, frequency_hz = 20.0 }
[[connect]]
from = "speed.y"
to = "chassis_restbus.WheelSpeeds.WheelSpeedFL"
[[connect]]
from = "warning.y"
to = "chassis_restbus.AbsEvent.WarnLevel"
)");
  Count count;
  EXPECT_EQ(0, allocations_while_running(scenario, "chassis", count));
  EXPECT_GT(count.frames, 300u);  // it did run: 100 WheelSpeeds frames alone
}

// The trace readers allocate per record (a line and its words); the replay node adds nothing
// to that: over the same number of records it allocates exactly what the reader alone does.
TEST(NoAllocation, ReplayAllocatesNothingBeyondItsReader) {
  test::TempDir dir("alloc_replay");
  std::string log;
  for (int i = 0; i < 20000; ++i)
    log += fmt::format("({}.{:06}) can0 {:03X}#{:016X} R\n", i / 1000, (i % 1000) * 1000, 0x100 + i % 64,
                       static_cast<std::uint64_t>(i) * 0x9E3779B97F4A7C15ull);
  dir.write("long.log", log);
  const auto scenario = dir.write("s.toml", R"([simulation]
stop_time = "2s"
[[bus]]
name = "chassis"
ideal_ack = true
[[bus.replay]]
file = "long.log"
)");
  long reader_alone = 0;
  {
    const auto reader = trace::open_reader(dir / "long.log");
    trace::TraceRecord r;
    for (int i = 0; i < 200; ++i) reader->next(r);
    const long before = allocations();
    for (int i = 0; i < 1000; ++i) reader->next(r);  // the records of 201 .. 1200 ms
    reader_alone = allocations() - before;
  }
  Count count;
  EXPECT_EQ(reader_alone, allocations_while_running(scenario, "chassis", count));
  EXPECT_EQ(1000u, count.frames);  // one frame per millisecond
}

}  // namespace
}  // namespace vecusim::restbus
