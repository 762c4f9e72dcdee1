// Traffic generator: release times, jitter bounds, payloads, configuration checks.
#include <gtest/gtest.h>

#include <cstring>
#include <memory>
#include <random>
#include <string>
#include <tuple>
#include <vector>

#include "bus_test_util.hpp"
#include "vecusim/bus/traffic_generator.hpp"
#include "vecusim/bus/traffic_schedule.hpp"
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

// A counter payload shorter than the counter keeps its low bytes, and the frame on the bus
// is PeriodicMessage::frame() of its instance, to the last data byte (the ones past the
// length zero), through every wrap of the counter.
TEST(TrafficGenerator, ACounterPayloadWrapsWithinItsLength) {
  Kernel k;
  CanBus can{BusConfig{}};
  can.bind(k);
  testing::Recorder l;
  can.attach("l", l.options());
  TrafficNodeConfig node;
  node.name = "gen";
  PeriodicMessage m;
  m.id = CanId::standard(0x321);
  m.period = 1ms;
  m.dlc = 1;
  m.payload = PeriodicMessage::Payload::counter;
  PeriodicMessage pattern;  // in between: another message's frame leaves this one's alone
  pattern.id = CanId::standard(0x322);
  pattern.period = 3ms;
  pattern.dlc = 3;
  pattern.pattern = {1, 2, 3, 4};
  node.messages = {m, pattern};
  TrafficGenerator gen(node, false);
  gen.attach(can);
  // Each frame takes the time of its own bits (stuffing depends on the counter's bytes).
  struct Frames {
    std::vector<CanFrame> of_id;
    std::vector<CanFrame> pattern;
    std::uint64_t wrong_length = 0;
    void on(const Transmission& t) {
      (t.frame.id.value == 0x321 ? of_id : pattern).push_back(t.frame);
      const FrameBits bits = frame_bits(t.frame);
      if (!(t.bits == bits) || t.end - t.arbitration_start != frame_duration(bits, {500'000})) ++wrong_length;
    }
  } seen;
  can.add_observer(FrameHandler::member<&Frames::on>(&seen));
  gen.start(k, OwnerId{}, nullptr);
  k.run_until(TimePoint{600ms - Duration{1}});
  ASSERT_EQ(seen.of_id.size(), 600u);
  for (std::uint64_t j = 0; j < seen.of_id.size(); ++j) {
    const CanFrame& f = seen.of_id[j];
    ASSERT_EQ(f.length(), 1);
    ASSERT_EQ(f.data[0], j % 256) << "instance " << j;
    for (std::size_t b = 1; b < f.data.size(); ++b) ASSERT_EQ(f.data[b], 0) << "instance " << j << " byte " << b;
    ASSERT_TRUE(f == m.frame(j)) << "instance " << j;
  }
  EXPECT_EQ(seen.wrong_length, 0u);
  ASSERT_EQ(seen.pattern.size(), 200u);
  for (const CanFrame& f : seen.pattern) {
    ASSERT_EQ(f.length(), 3);
    EXPECT_EQ(f.data[0], 1);
    EXPECT_EQ(f.data[2], 3);
    EXPECT_EQ(f.data[3], 0);  // past the length: the pattern's fourth byte is not sent
  }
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

// Nodes started through a TrafficSchedule release exactly as each started alone: the same
// frames, queued, arbitrated and ended at the same times, with fewer kernel events; every
// release is where the definition puts it. Random sets of nodes with and without offsets,
// and a node with jitter, which runs alone.
TEST(TrafficSchedule, SharedEventsGiveTheFramesOfNodesStartedAlone) {
  std::mt19937 rng(3);
  const int periods_ms[] = {1, 2, 4, 5, 10, 20, 25, 50, 100};
  for (int trial = 0; trial < 30; ++trial) {
    std::vector<TrafficNodeConfig> configs(2 + rng() % 5);
    std::uint32_t next_id = 0x100;
    for (std::size_t n = 0; n < configs.size(); ++n) {
      configs[n].name = "node" + std::to_string(n);
      const int messages = 1 + static_cast<int>(rng() % 4);
      for (int i = 0; i < messages; ++i) {
        PeriodicMessage m;
        m.id = CanId::standard(next_id);
        next_id += 1 + static_cast<std::uint32_t>(rng() % 16);
        m.period = std::chrono::milliseconds(periods_ms[rng() % std::size(periods_ms)]);
        m.offset = trial % 3 == 0 ? Duration{0} : std::chrono::microseconds(rng() % 7'000);
        m.payload = PeriodicMessage::Payload::counter;
        configs[n].messages.push_back(m);
      }
    }
    if (trial % 4 == 1) configs.back().messages[0].jitter = configs.back().messages[0].period / 3;

    struct Frame {
      std::string sender;
      std::uint32_t id;
      std::uint64_t counter;
      std::int64_t queued, start, end;
      bool operator==(const Frame&) const = default;
    };
    auto run = [&](bool shared, std::uint64_t& events, std::size_t& merged) {
      Kernel k(9);
      CanBus can{BusConfig{"b", false, {500'000, 0}, StuffingMode::exact, BusTiming::exact}};
      can.bind(k);
      std::vector<std::unique_ptr<TrafficGenerator>> nodes;
      for (const auto& c : configs) {
        nodes.push_back(std::make_unique<TrafficGenerator>(c, false));
        nodes.back()->attach(can);
      }
      struct Seen {
        CanBus* bus;
        std::vector<Frame> frames;
        void on(const Transmission& t) {
          std::uint64_t counter;
          std::memcpy(&counter, t.frame.data.data(), 8);
          frames.push_back({std::string(bus->device(t.sender).name()), t.frame.id.value, counter,
                            t.queued.time_since_epoch().count(), t.arbitration_start.time_since_epoch().count(),
                            t.end.time_since_epoch().count()});
        }
      } seen{&can, {}};
      can.add_observer(FrameHandler::member<&Seen::on>(&seen));
      std::vector<TrafficSchedule::Node> list;
      for (auto& g : nodes) {
        bool jitter = false;
        for (const auto& m : g->config().messages) jitter = jitter || m.jitter.count() > 0;
        list.push_back({g.get(), OwnerId{}, jitter ? &k.random(g->config().name) : nullptr});
      }
      TrafficSchedule schedule;
      if (shared) {
        schedule.start(k, OwnerId{}, list);
      } else {
        for (const auto& n : list) n.generator->start(k, n.owner, n.jitter);
      }
      k.run_until(TimePoint{400ms});
      events = k.events_dispatched();
      merged = schedule.merged();
      return seen.frames;
    };
    std::uint64_t alone_events = 0, shared_events = 0;
    std::size_t merged = 0, unused = 0;
    const auto alone = run(false, alone_events, unused);
    const auto together = run(true, shared_events, merged);
    ASSERT_EQ(together, alone) << "trial " << trial;
    // A single repeating node has nothing to share its events with and runs alone.
    const std::size_t repeating = configs.size() - (trial % 4 == 1 ? 1 : 0);
    EXPECT_EQ(merged, repeating >= 2 ? repeating : 0) << "trial " << trial;
    // One event per instant at which any node releases: fewer wherever releases coincide,
    // as they all do at t = 0 without offsets.
    EXPECT_LE(shared_events, alone_events) << "trial " << trial;
    if (trial % 3 == 0 && merged > 0) {
      EXPECT_LT(shared_events, alone_events) << "trial " << trial;
    }
    // Where the definition puts each release (nodes without jitter).
    for (const Frame& f : together)
      for (const auto& c : configs)
        for (const auto& m : c.messages)
          if (m.id.value == f.id && m.jitter.count() == 0) {
            ASSERT_EQ(f.queued, m.offset.count() + static_cast<std::int64_t>(f.counter) * m.period.count());
          }
  }
}

// A release that fails in a shared event (a full queue that must not drop) names its node.
TEST(TrafficSchedule, AFailedReleaseNamesItsNode) {
  Kernel k;
  CanBus can{BusConfig{}};
  can.bind(k);
  std::vector<std::unique_ptr<TrafficGenerator>> nodes;
  for (int n = 0; n < 2; ++n) {
    TrafficNodeConfig c;
    c.name = n == 0 ? "quiet" : "flood";
    c.queue = {QueueOrder::priority, 1, OverflowPolicy::error};
    for (int i = 0; i < (n == 0 ? 1 : 3); ++i) {
      PeriodicMessage m;
      m.id = CanId::standard(static_cast<std::uint32_t>(0x100 * (n + 1) + i));
      m.period = 10ms;
      c.messages.push_back(m);
    }
    nodes.push_back(std::make_unique<TrafficGenerator>(c, false));
    nodes.back()->attach(can);
  }
  const TrafficSchedule::Node list[] = {{nodes[0].get(), OwnerId{}, nullptr}, {nodes[1].get(), OwnerId{}, nullptr}};
  TrafficSchedule schedule;
  schedule.start(k, k.add_owner("rest-bus"), list);
  try {
    k.run_until(TimePoint{1s});
    FAIL() << "the full queue did not stop the run";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("traffic node 'flood': transmit queue full"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("rest-bus"), std::string::npos) << e.what();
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
    EXPECT_EQ(std::string(e.what()),
              "traffic node 'gen' on bus 'body': message 0: CAN FD frame on a bus that is not CAN FD");
  }
  EXPECT_EQ(classical.find_device("gen"), nullptr);
  BusConfig fd;
  fd.name = "chassis";
  fd.fd = true;
  fd.ideal_acknowledge = true;  // the generator alone
  CanBus fd_bus{fd};
  fd_bus.bind(k);
  g.attach(fd_bus);
  g.start(k, OwnerId{}, nullptr);
  k.run_until(TimePoint{25ms});
  EXPECT_EQ(fd_bus.frames(), 3u);
}

}  // namespace
}  // namespace vecusim::bus
