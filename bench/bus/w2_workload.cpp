// W2, periodic (see README.md): 64 messages k = 0..63, id 0x080 + 8k, period P[k mod 8]
// with P = [10, 20, 20, 40, 40, 100, 200, 200] ms, offset 0, on node k / 8, payload = the
// instance counter (64-bit little endian); instance j queued at j * P; 500 kbit/s, exact
// stuffing.
#include <algorithm>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "allocation_counter.hpp"
#include "vecusim/bus/can_bus.hpp"
#include "vecusim/bus/traffic_generator.hpp"
#include "vecusim/bus/traffic_schedule.hpp"
#include "workloads.hpp"

namespace vecusim::bus::bench {
namespace {

// Every n-th frame gets a bit flip, at a bit that moves through the frame's corruptible range.
struct EveryNthFrame {
  std::uint64_t n;
  std::uint64_t seen = 0;
  bool on_frame(const Transmission& t, Disturbance& out) {
    if (++seen % n != 0) return false;
    const std::optional<BitRange> range = corruptible_bits(t.frame);
    if (!range) return false;
    out.kind = Disturbance::Kind::bit_flip;
    out.bit = range->first + static_cast<int>((seen / n) % static_cast<std::uint64_t>(range->last - range->first + 1));
    return true;
  }
};

}  // namespace

W2Result run_w2(TimePoint stop, std::uint64_t error_every) {
  static constexpr int periods_ms[8] = {10, 20, 20, 40, 40, 100, 200, 200};
  Kernel kernel;
  CanBus bus(BusConfig{"w2", false, {500'000, 0}, StuffingMode::exact, BusTiming::exact});
  bus.bind(kernel);
  EveryNthFrame errors{error_every};
  if (error_every > 0) bus.medium().set_disturbance(DisturbanceSource::member<&EveryNthFrame::on_frame>(&errors));
  std::vector<std::unique_ptr<TrafficGenerator>> nodes;
  for (int n = 0; n < 8; ++n) {
    TrafficNodeConfig node;
    node.name = "node" + std::to_string(n);
    for (int k = 8 * n; k < 8 * n + 8; ++k) {
      PeriodicMessage m;
      m.id = CanId::standard(static_cast<std::uint32_t>(0x080 + 8 * k));
      m.period = std::chrono::milliseconds(periods_ms[k % 8]);
      m.payload = PeriodicMessage::Payload::counter;
      node.messages.push_back(m);
    }
    nodes.push_back(std::make_unique<TrafficGenerator>(node, false));
    nodes.back()->attach(bus);
  }
  // As a scenario's bus starts its traffic nodes: together, sharing their release events.
  std::vector<TrafficSchedule::Node> list;
  for (auto& n : nodes) list.push_back({n.get(), OwnerId{}, nullptr});
  TrafficSchedule schedule;
  schedule.start(kernel, OwnerId{}, list);
  kernel.run_until(TimePoint{std::chrono::seconds(1)});  // warm-up: identifier tables, queues
  const std::uint64_t before = allocations_so_far();
  kernel.run_until(stop - Duration{1});  // [0, stop)
  W2Result r{bus.frames(), to_seconds(bus.busy_time()) / to_seconds(stop), Duration{0}, allocations_so_far() - before};
  const auto stats = bus.id_statistics();
  for (std::size_t i = 0; i < 8 && i < stats.size(); ++i)
    r.max_response_top8 = std::max(r.max_response_top8, stats[i].max_response);
  return r;
}

}  // namespace vecusim::bus::bench
