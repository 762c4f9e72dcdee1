// W1, saturated in rounds (see README.md for the exact definition): N nodes, node i sends id
// 0x100 + i with its own frame counter as 64-bit little-endian payload; every node counts
// the frames it sees end (its confirmation and every reception) and queues its next frame
// when the count reaches N. Receivers add data[0] of every frame to a checksum.
// 500 kbit/s, exact stuffing.
#include <cstdio>
#include <cstring>
#include <vector>

#include "allocation_counter.hpp"
#include "vecusim/bus/can_bus.hpp"
#include "workloads.hpp"

namespace vecusim::bus::bench {
namespace {

struct W1Node {
  NetworkInterface* nic = nullptr;
  std::uint32_t id = 0;
  std::uint32_t nodes = 0;
  std::uint32_t seen = 0;
  std::uint64_t counter = 0;
  std::uint64_t checksum = 0;
  CanFrame frame;

  void queue_next() {
    std::memcpy(frame.data.data(), &counter, 8);  // little endian on this target
    ++counter;
    nic->add(frame);
  }
  void saw_one() {
    if (++seen == nodes) {
      seen = 0;
      queue_next();
    }
  }
  void on_receive(const Transmission& t) {
    checksum += t.frame.data[0];
    saw_one();
  }
  void on_confirm(const Transmission&) { saw_one(); }
};

// Stops the kernel once enough frames ended (an observer, called for every frame).
struct StopAfter {
  Kernel* kernel;
  CanBus* bus;
  std::uint64_t frames;
  void on_frame(const Transmission&) {
    if (bus->frames() >= frames) kernel->stop();
  }
};

}  // namespace

W1Result run_w1(std::uint32_t n, std::uint64_t frames) {
  Kernel kernel;
  CanBus bus(BusConfig{"w1", false, {500'000, 0}, StuffingMode::exact, BusTiming::exact});
  bus.bind(kernel);
  std::vector<W1Node> nodes(n);
  for (std::uint32_t i = 0; i < n; ++i) {
    W1Node& node = nodes[i];
    node.id = 0x100 + i;
    node.nodes = n;
    node.frame.id = CanId::standard(node.id);
    node.frame.dlc = 8;
    DeviceOptions o;
    o.on_receive = FrameHandler::member<&W1Node::on_receive>(&node);
    o.on_confirm = FrameHandler::member<&W1Node::on_confirm>(&node);
    o.queue.capacity = 4;
    char name[16];
    std::snprintf(name, sizeof name, "node%u", i);
    node.nic = &bus.attach(name, o);
  }
  StopAfter stop{&kernel, &bus, frames};
  bus.add_observer(FrameHandler::member<&StopAfter::on_frame>(&stop));
  for (auto& node : nodes) node.queue_next();
  // Warm-up: the first round fills the identifier tables.
  kernel.run_until(TimePoint{std::chrono::milliseconds(10)});
  const std::uint64_t before = allocations_so_far();
  kernel.run_until(TimePoint{std::chrono::hours(24)});
  W1Result r{bus.frames(), kernel.now(), 0, allocations_so_far() - before};
  for (const auto& node : nodes) r.checksum += node.checksum;
  return r;
}

std::uint64_t allocations_so_far() noexcept { return static_cast<std::uint64_t>(vecusim::test::allocations()); }

}  // namespace vecusim::bus::bench
