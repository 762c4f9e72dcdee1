// Traffic generator: release times, jitter bounds, payloads, configuration checks.
#include <gtest/gtest.h>

#include <random>
#include <string>
#include <tuple>
#include <vector>

#include "bus_test_util.hpp"
#include "vecusim/bus/traffic_generator.hpp"
#include "vecusim/error.hpp"

namespace vecusim::bus {
namespace {

TEST(TrafficGenerator, ReleasesAtOffsetPlusMultiplesOfThePeriodWithJitterInItsWindow) {
  Kernel k(11);
  CanBus can{BusConfig{}};
  can.bind(k);
  testing::Recorder l;
  can.attach("l", l.options());
  TrafficNodeConfig node;
  node.name = "gen";
  PeriodicMessage a;
  a.id = CanId::standard(0x100);
  a.period = 10ms;
  a.offset = 3ms;
  a.payload = PeriodicMessage::Payload::counter;
  PeriodicMessage b;
  b.id = CanId::standard(0x200);
  b.period = 5ms;
  b.jitter = 1ms;
  b.dlc = 2;
  b.pattern[0] = 0xAB;
  b.pattern[1] = 0xCD;
  node.messages = {a, b};
  TrafficGenerator gen(node, false);
  gen.attach(can);
  struct Queued {
    std::vector<std::pair<std::uint32_t, TimePoint>> frames;
    void on(const Transmission& t) { frames.emplace_back(t.frame.id.value, t.queued); }
  } q;
  can.add_observer(FrameHandler::member<&Queued::on>(&q));
  gen.start(k, OwnerId{}, &k.random("gen/jitter"));
  k.run_until(TimePoint{1s - Duration{1}});
  int na = 0, nb = 0;
  Duration max_jitter{0};
  for (const auto& [id, t] : q.frames) {
    if (id == 0x100) {
      EXPECT_EQ(t, TimePoint{3ms + na * 10ms});
      ++na;
    } else {
      const Duration nominal = nb * 5ms;
      const Duration j = t.time_since_epoch() - nominal;
      EXPECT_GE(j, Duration{0});
      EXPECT_LE(j, 1ms);
      max_jitter = std::max(max_jitter, j);
      ++nb;
    }
  }
  EXPECT_EQ(na, 100);
  EXPECT_EQ(nb, 200);
  EXPECT_GT(max_jitter, 900us);  // 200 uniform draws in [0, 1 ms]: the largest is near 1 ms
  EXPECT_EQ(gen.released(), 300u);
  // The counter payload is the instance number, little endian.
  const auto f = a.frame(0x0102);
  EXPECT_EQ(f.data[0], 0x02);
  EXPECT_EQ(f.data[1], 0x01);
  EXPECT_EQ(f.data[2], 0x00);
  EXPECT_EQ(b.frame(7).data[1], 0xCD);
  EXPECT_EQ(b.frame(7).length(), 2);
}

TEST(TrafficGenerator, SameInstantReleasesAreOneEventInMessageOrder) {
  Kernel k;
  CanBus can{BusConfig{}};
  can.bind(k);
  TrafficNodeConfig node;
  node.name = "gen";
  for (std::uint32_t id : {0x300u, 0x100u, 0x200u}) {
    PeriodicMessage m;
    m.id = CanId::standard(id);
    m.period = 10ms;
    node.messages.push_back(m);
  }
  TrafficGenerator gen(node, false);
  gen.attach(can);
  testing::Recorder l;
  can.attach("l", l.options());
  gen.start(k, OwnerId{}, nullptr);
  const auto before = k.events_dispatched();
  k.run_until(TimePoint{5ms});
  // One release event, one arbitration, three frame ends.
  EXPECT_EQ(k.events_dispatched() - before, 5u);
  EXPECT_EQ(l.received_ids(), (std::vector<std::uint32_t>{0x100, 0x200, 0x300}));
}

// Jitter-free sets replay one hyperperiod (from the largest offset on); what they queue
// must be, release by release, what the definition gives: message k's instance j at
// offset_k + j * period_k, same-instant releases in message order. A FIFO queue on an
// ideal bus delivers in the order of queueing, so the frames seen are that order.
TEST(TrafficGenerator, JitterFreeReleasesFollowTheDefinitionOverManyHyperperiods) {
  std::mt19937 rng(7);
  const int periods_ms[] = {1, 2, 3, 4, 5, 6, 8, 10, 12, 15, 20};
  for (int trial = 0; trial < 60; ++trial) {
    Kernel k;
    CanBus can{BusConfig{"b", false, {1'000'000, 0}, StuffingMode::exact, BusTiming::ideal}};
    can.bind(k);
    TrafficNodeConfig node;
    node.name = "gen";
    node.queue.order = QueueOrder::fifo;
    const int n = 1 + static_cast<int>(rng() % 6);
    for (int i = 0; i < n; ++i) {
      PeriodicMessage m;
      m.id = CanId::standard(0x100 + static_cast<std::uint32_t>(i));
      m.period = std::chrono::milliseconds(periods_ms[rng() % std::size(periods_ms)]);
      m.offset = trial % 2 == 0 ? Duration{0} : std::chrono::milliseconds(rng() % 30);
      m.payload = PeriodicMessage::Payload::counter;
      node.messages.push_back(m);
    }
    TrafficGenerator gen(node, false);
    gen.attach(can);
    struct Seen {
      std::vector<std::tuple<std::int64_t, std::uint32_t, std::uint8_t>> frames;
      void on(const Transmission& t) {
        frames.emplace_back(t.queued.time_since_epoch().count(), t.frame.id.value, t.frame.data[0]);
      }
    } seen;
    can.add_observer(FrameHandler::member<&Seen::on>(&seen));
    gen.start(k, OwnerId{}, nullptr);
    k.run_until(TimePoint{600ms});

    std::vector<std::tuple<std::int64_t, std::uint32_t, std::uint8_t>> expected;
    std::vector<std::uint64_t> instance(node.messages.size(), 0);
    for (std::int64_t t = 0; t <= 600'000'000; t += 1'000'000)
      for (std::size_t i = 0; i < node.messages.size(); ++i) {
        const PeriodicMessage& m = node.messages[i];
        if (t >= m.offset.count() && (t - m.offset.count()) % m.period.count() == 0)
          expected.emplace_back(t, m.id.value, static_cast<std::uint8_t>(instance[i]++));
      }
    ASSERT_EQ(seen.frames, expected) << "trial " << trial;
  }
}

TEST(TrafficGenerator, ConfigurationChecks) {
  TrafficNodeConfig node;
  node.name = "gen";
  PeriodicMessage m;
  m.id = CanId::standard(0x100);
  m.period = 10ms;
  node.messages = {m};
  EXPECT_FALSE(validate(node, false).has_value());
  node.messages[0].jitter = 11ms;
  EXPECT_EQ(validate(node, false), "message 0: the jitter must be between 0 and the period");
  node.messages[0].jitter = Duration{0};
  node.messages[0].fd = true;
  EXPECT_EQ(validate(node, false), "message 0: CAN FD frame on a bus that is not CAN FD");
  node.messages[0].fd = false;
  node.messages.push_back(m);
  EXPECT_EQ(validate(node, false), "message 1: identifier 0x100 is sent by another message of this node");
  node.messages.pop_back();
  node.messages[0].period = Duration{0};
  EXPECT_THROW(TrafficGenerator(node, false), Error);
  node.messages[0].period = 1ms;
  node.messages[0].jitter = 1us;
  TrafficGenerator g(node, false);
  Kernel k;
  CanBus can{BusConfig{}};
  can.bind(k);
  g.attach(can);
  EXPECT_THROW(g.start(k, OwnerId{}, nullptr), Error);  // jitter needs a random stream
}

// The generator queues its frames without add()'s per-frame checks, so the bus it attaches
// to checks them once: an FD message made for an FD bus cannot reach a classical one.
TEST(TrafficGenerator, AttachingChecksTheMessagesAgainstThatBus) {
  TrafficNodeConfig node;
  node.name = "gen";
  PeriodicMessage m;
  m.id = CanId::standard(0x100);
  m.period = 10ms;
  m.fd = true;
  m.dlc = 9;
  node.messages = {m};
  TrafficGenerator g(node, true);
  Kernel k;
  BusConfig body;
  body.name = "body";
  CanBus classical{body};
  classical.bind(k);
  try {
    g.attach(classical);
    FAIL() << "attached FD traffic to a classical bus";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "traffic node 'gen' on bus 'body': message 0: CAN FD frame on a bus that is not CAN FD");
  }
  EXPECT_EQ(classical.find_device("gen"), nullptr);
  BusConfig fd;
  fd.name = "chassis";
  fd.fd = true;
  CanBus fd_bus{fd};
  fd_bus.bind(k);
  g.attach(fd_bus);
  g.start(k, OwnerId{}, nullptr);
  k.run_until(TimePoint{25ms});
  EXPECT_EQ(fd_bus.frames(), 3u);
}

}  // namespace
}  // namespace vecusim::bus
