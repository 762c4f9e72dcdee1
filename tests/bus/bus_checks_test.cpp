// The bus's [[check]] kinds (can-response, can-deadline, can-drops, can-error-state,
// bus-load) on scenarios whose frames are counted by hand, with the located errors of their
// keys. Every expected value is worked out in the comments from ISO 11898-1 and the scenario,
// not read from a run:
//  - 500 kbit/s: one bit is 2 us. A frame's time runs from its SOF to the end of its
//    intermission (bus/README.md, "Bits on the wire"): stuffed bits + 13 (CRC delimiter, ACK
//    slot, ACK delimiter, 7 EOF, 3 intermission).
//  - std 0x000, DLC 0: SOF, 11 identifier bits, RTR, IDE, r0 and the DLC are 19 dominant bits;
//    the CRC-15 of all-zero bits is 0 (initial value 0, linear), 15 more: 34 dominant bits in
//    a row take a stuff bit after every 5th (5, 10, .., 30: 6), 40 stuffed bits, 53 bits in
//    all, 106 us. On the wire (from SOF = bit 0): bits 0-4 dominant, 5 stuff, 6-10, 11 stuff,
//    12-16, 17 stuff, ...
//  - std 0x555, 8 x 55: the identifier 101 0101 0101, RTR IDE r0 = 000, DLC 1000 and the data
//    alternate; the CRC-15 is 0x1B04 = 001 1011 0000 0100: one run of five (the 0s after
//    1011), 1 stuff bit; 34 + 64 + 1 + 13 = 112 bits, 224 us.
#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "vecusim/bus/bus_checks.hpp"
#include "vecusim/bus/bus_faults.hpp"
#include "vecusim/bus/can_bus_component.hpp"
#include "vecusim/bus/scenario_section.hpp"
#include "check_run.hpp"
#include "vecusim/check_section.hpp"
#include "vecusim/error.hpp"
#include "vecusim/fault_section.hpp"
#include "vecusim/scenario.hpp"

namespace vecusim::bus {
namespace {

using namespace std::chrono_literals;

constexpr Duration bit = 2us;                  // 500 kbit/s
constexpr Duration zero_frame = 53 * bit;      // std 0x000, DLC 0: 106 us
constexpr Duration pattern_frame = 112 * bit;  // std 0x555, 8 x 55: 224 us

TimePoint at(Duration d) { return time_zero + d; }

// The bus module's sections, its fault kinds and its check kinds: what the checks need.
std::unique_ptr<System> build(const std::string& text) {
  ScenarioBuilder builder;
  register_sections(builder);
  auto faults = std::make_unique<FaultSection>();
  register_bus_fault_kinds(*faults);
  builder.add_section(std::move(faults));
  auto checks = std::make_unique<CheckSection>();
  register_bus_check_kinds(*checks);
  builder.add_section(std::move(checks));
  return builder.build(Scenario::parse(text, "test.toml"));
}

std::string error_of(const std::string& text) {
  return check_test::error_of([&] { build(text); });
}

// A scenario run to its stop time, with its check records and summary.
class Checked : public check_test::CheckedRun {
 public:
  /// `before` sees the system before it initializes (to add an observer).
  explicit Checked(const std::string& text, const std::function<void(System&)>& before = {})
      : CheckedRun(build(text), ScenarioBuilder::read_simulation(Scenario::parse(text, "test.toml")).stop_time,
                   before) {}
  CanBusComponent& bus(const std::string& name) const { return dynamic_cast<CanBusComponent&>(*system().find(name)); }
};

using check_test::check;

// The 1-based line of the first line of `text` that starts with `line`.
int line_of(const std::string& text, const std::string& line) {
  int n = 1;
  for (std::size_t pos = 0; pos < text.size(); ++n) {
    if (text.compare(pos, line.size(), line) == 0) return n;
    const std::size_t next = text.find('\n', pos);
    if (next == std::string::npos) break;
    pos = next + 1;
  }
  return -1;
}

// "test.toml:<line of `line`>:<column>: error: [[check]] 'x': <message>".
std::string located(const std::string& text, const std::string& line, int column, const std::string& message) {
  return fmt::format("test.toml:{}:{}: error: [[check]] 'x': {}", line_of(text, line), column, message);
}

std::vector<TimePoint> times(const CheckRecord& r) { return r.violation_times(); }

// ---- can-response -------------------------------------------------------------------------

// One node sends 0x555 (8 x 55) every 10 ms on an otherwise idle bus; ideal_ack stands in
// for the receivers that would acknowledge it. 100 ms: the frames queued at 0, 10, .., 90 ms
// end at k * 10 ms + 224 us; the one queued at 100 ms ends after the run.
std::string one_sender(const std::string& checks) {
  return R"([simulation]
stop_time = "100ms"

[[bus]]
name = "body"
bitrate = 500_000
ideal_ack = true

  [[bus.node]]
  name = "door"
    [[bus.node.message]]
    id = 0x555
    period = "10ms"
    data = "55 55 55 55 55 55 55 55"

)" + checks;
}

TEST(CanResponse, AFrameAloneTakesItsBitsTimesTheBitTime) {
  const Checked run(one_sender(check("exact", "can-response", "bus = \"body\"\nid = 0x555\nmax = \"224us\"") +
                               check("above", "can-response", "bus = \"body\"\nid = 0x555\nmax = \"224.001us\"") +
                               check("below", "can-response", "bus = \"body\"\nid = 0x555\nmax = \"223.999us\"")));
  ASSERT_EQ(pattern_frame, 224us);
  const CheckRecord& exact = run.record("exact");
  EXPECT_EQ(exact.verdict(), Verdict::pass);  // "at most max"
  EXPECT_EQ(exact.message(), "10 frames, max response 224us (0x555 at 0.000224 s)");
  EXPECT_EQ(run.record("above").verdict(), Verdict::pass);
  const CheckRecord& below = run.record("below");
  EXPECT_EQ(below.verdict(), Verdict::fail);
  EXPECT_EQ(below.violations(), 10u);  // every frame, each at its end
  std::vector<TimePoint> ends;
  for (int k = 0; k < 10; ++k) ends.push_back(at(k * 10ms + pattern_frame));
  EXPECT_EQ(times(below), ends);
  EXPECT_EQ(below.message(),
            "at 0.000224 s: frame 0x555 took 224us from queued (0 s) to its end, longer than 223.999us "
            "(10 violations); 10 frames, max response 224us (0x555 at 0.000224 s)");
  EXPECT_EQ(below.reads(), std::vector<std::string>{"body 0x555"});
}

TEST(CanResponse, LooksOnlyAtFramesThatEndInItsWindow) {
  // [15 ms, 45 ms): the frames that end at 20.224, 30.224 and 40.224 ms.
  const Checked run(
      one_sender(check("window", "can-response",
                       "bus = \"body\"\nid = 0x555\nmax = \"200us\"\nfrom = \"15ms\"\nuntil = \"45ms\"") +
                 check("nothing", "can-response", "bus = \"body\"\nid = 0x123\nmax = \"1ms\"\nfrom = \"5ms\"") +
                 check("extended", "can-response", "bus = \"body\"\nid = 0x555\nextended = true\nmax = \"1ms\"")));
  EXPECT_EQ(times(run.record("window")),
            (std::vector<TimePoint>{at(20ms + pattern_frame), at(30ms + pattern_frame), at(40ms + pattern_frame)}));
  // No frame of 0x123 at all: a failure at the start of the window, not a pass.
  const CheckRecord& nothing = run.record("nothing");
  EXPECT_EQ(nothing.verdict(), Verdict::fail);
  EXPECT_EQ(times(nothing), std::vector<TimePoint>{at(5ms)});
  EXPECT_EQ(nothing.message(), "at 0.005 s: no frame of 0x123 ended in the window");
  // The 29-bit identifier 0x555 is another identifier than the 11-bit one the node sends.
  EXPECT_EQ(run.record("extended").message(), "at 0 s: no frame of 0x00000555 ended in the window");
}

// Two nodes (they acknowledge each other): "low" sends 0x555 (8 x 55), "high" 0x000 (DLC 0),
// both every 10 ms from 0, so both are queued at the same instants. 0x000 wins every
// arbitration and ends 106 us later; 0x555 starts then and ends at 106 + 224 = 330 us: its
// response time is one frame of 0x000 longer than alone.
std::string two_senders(const std::string& checks, const std::string& low_deadline = "") {
  return R"([simulation]
stop_time = "100ms"

[[bus]]
name = "body"
bitrate = 500_000

  [[bus.node]]
  name = "low"
    [[bus.node.message]]
    id = 0x555
    period = "10ms"
    data = "55 55 55 55 55 55 55 55"
)" + low_deadline +
         R"(
  [[bus.node]]
  name = "high"
    [[bus.node.message]]
    id = 0x000
    period = "10ms"
    dlc = 0

)" + checks;
}

TEST(CanResponse, AHigherPriorityFrameQueuedAtTheSameInstantDelaysItByOneFrame) {
  const Checked run(two_senders(check("low in time", "can-response", "bus = \"body\"\nid = 0x555\nmax = \"330us\"") +
                                check("low late", "can-response", "bus = \"body\"\nid = 0x555\nmax = \"329.999us\"") +
                                check("high", "can-response", "bus = \"body\"\nid = 0x000\nmax = \"106us\"")));
  ASSERT_EQ(zero_frame + pattern_frame, 330us);
  EXPECT_EQ(run.record("low in time").verdict(), Verdict::pass);
  EXPECT_EQ(run.record("low in time").message(), "10 frames, max response 330us (0x555 at 0.00033 s)");
  const CheckRecord& late = run.record("low late");
  EXPECT_EQ(late.violations(), 10u);
  EXPECT_EQ(late.first_violation(), at(330us));
  EXPECT_EQ(times(late)[9], at(90ms + 330us));
  EXPECT_EQ(run.record("high").verdict(), Verdict::pass);
  EXPECT_EQ(run.record("high").message(), "10 frames, max response 106us (0x000 at 0.000106 s)");
}

// ---- can-deadline -------------------------------------------------------------------------

TEST(CanDeadline, AFrameEndingAfterItsDeclaredDeadlineFails) {
  // 0x555 takes 330 us (above), beyond a deadline of 300 us; 0x000 takes 106 us of its 10 ms.
  const Checked run(two_senders(check("all", "can-deadline", "bus = \"body\"") +
                                    check("high", "can-deadline", "bus = \"body\"\nid = 0x000") +
                                    check("low", "can-deadline", "bus = \"body\"\nid = 0x555"),
                                "    deadline = \"300us\"\n"));
  const CheckRecord& all = run.record("all");
  EXPECT_EQ(all.verdict(), Verdict::fail);
  EXPECT_EQ(all.violations(), 10u);
  EXPECT_EQ(all.first_violation(), at(330us));
  EXPECT_EQ(all.message(),
            "at 0.00033 s: frame 0x555 took 330us from queued (0 s) to its end, beyond its deadline of 300us "
            "(10 violations); 20 frames, max response 330us (0x555 at 0.00033 s)");
  EXPECT_EQ(all.reads(), std::vector<std::string>{"body"});
  EXPECT_EQ(run.record("high").verdict(), Verdict::pass);
  EXPECT_EQ(run.record("high").reads(), std::vector<std::string>{"body 0x000"});
  EXPECT_EQ(run.record("low").violations(), 10u);
}

TEST(CanDeadline, TheDefaultDeadlineIsThePeriod) {
  const Checked run(two_senders(check("all", "can-deadline", "bus = \"body\"")));
  EXPECT_EQ(run.record("all").verdict(), Verdict::pass);
  EXPECT_EQ(run.record("all").message(), "20 frames, max response 330us (0x555 at 0.00033 s)");
}

TEST(CanDeadline, ABusWithoutDeclaredPeriodicMessagesIsALocatedError) {
  // A node without messages (a vECU's frames would be as unknown): nothing has a deadline.
  const std::string quiet = R"([simulation]
stop_time = "10ms"
[[bus]]
name = "quiet"
  [[bus.node]]
  name = "listener"
)" + check("x", "can-deadline", "bus = \"quiet\"");
  EXPECT_EQ(error_of(quiet),
            located(quiet, "bus = \"quiet\"", 7,
                    "'bus' no node of bus 'quiet' declares a periodic message with a deadline; for a vECU's "
                    "frames, use kind = \"can-response\" with `max`"));
  // An identifier that no node declares.
  const std::string other = two_senders(check("x", "can-deadline", "bus = \"body\"\nid = 0x123"));
  EXPECT_EQ(error_of(other), located(other, "id = 0x123", 6,
                                     "'id' no node of bus 'body' declares this identifier as a periodic message "
                                     "with a deadline; for a vECU's frames, use kind = \"can-response\" with `max`"));
}

// ---- can-drops ----------------------------------------------------------------------------

// "burst" releases 0x100 and 0x101 (DLC 0) together every 10 ms from 2.5 ms, in that order,
// into a queue of `size`: with size 1 the queue holds 0x100 when 0x101 comes (the bus
// arbitrates only after every release of the instant), and drop-newest drops 0x101: one drop
// at 2.5, 12.5, .., 92.5 ms, seen at the next macro step, 3, 13, .., 93 ms.
std::string burst(int size, const std::string& checks) {
  return fmt::format(R"([simulation]
stop_time = "100ms"

[[bus]]
name = "body"
ideal_ack = true

  [[bus.node]]
  name = "burst"
  queue_size = {}
  overflow = "drop-newest"
    [[bus.node.message]]
    id = 0x100
    period = "10ms"
    offset = "2.5ms"
    dlc = 0
    [[bus.node.message]]
    id = 0x101
    period = "10ms"
    offset = "2.5ms"
    dlc = 0

)",
                     size) +
         checks;
}

TEST(CanDrops, AFullQueueFailsAtEachDrop) {
  const Checked run(burst(1, check("any", "can-drops", "bus = \"body\"") +
                                 check("dropped id", "can-drops", "bus = \"body\"\nid = 0x101") +
                                 check("kept id", "can-drops", "bus = \"body\"\nid = 0x100") +
                                 check("later", "can-drops", "bus = \"body\"\nfrom = \"50ms\"") +
                                 check("earlier", "can-drops", "bus = \"body\"\nuntil = \"30ms\"")));
  ASSERT_EQ(run.bus("body").bus().dropped(), 10u);
  // The second frame of each instant (2.5 ms + k x 10 ms) finds the queue of one full.
  std::vector<TimePoint> drops;
  for (int k = 0; k < 10; ++k) drops.push_back(at(2500us + k * 10ms));
  const CheckRecord& any = run.record("any");
  EXPECT_EQ(any.verdict(), Verdict::fail);
  EXPECT_EQ(times(any), drops);
  EXPECT_EQ(any.message(), "at 0.0025 s: a frame 0x101 was dropped by a full transmit queue (10 violations)");
  const CheckRecord& id = run.record("dropped id");
  EXPECT_EQ(times(id), drops);
  EXPECT_EQ(run.record("kept id").verdict(), Verdict::pass);
  // From 50 ms: the drops at 52.5 .. 92.5 ms; the five before the window are not counted.
  EXPECT_EQ(times(run.record("later")), std::vector<TimePoint>(drops.begin() + 5, drops.end()));
  // Until 30 ms: the drops at 2.5, 12.5 and 22.5 ms.
  EXPECT_EQ(times(run.record("earlier")), std::vector<TimePoint>(drops.begin(), drops.begin() + 3));
}

TEST(CanDrops, NoDropNoViolation) {
  // A queue of two holds both frames of an instant.
  const Checked run(burst(2, check("any", "can-drops", "bus = \"body\"")));
  EXPECT_EQ(run.bus("body").bus().dropped(), 0u);
  EXPECT_EQ(run.record("any").verdict(), Verdict::pass);
  EXPECT_EQ(run.record("any").message(), "no frame dropped");
}

// ---- can-error-state ----------------------------------------------------------------------

// "tx" sends 0x000 (DLC 0) once (period 10 ms, a 5 ms run); "rx" only listens. The fault
// flips bit 17 of tx's frames: the stuff bit after bits 12-16, five dominant bits, so it is
// seen dominant. tx detects a bit error there and every receiver a stuff error (six dominant
// bits): all flags run from bit 18 to 23 (6 bits), then the delimiter (8) and the
// intermission (3): each attempt ends 18 + 17 = 35 bits after its SOF, and tx retransmits at
// once. TEC + 8 per error (rule c), rx's REC + 1 (rule a):
//  - the 16th error makes TEC 128: error-passive at the end of the 16th error frame,
//    16 x 35 = 560 bits = 1120 us;
//  - error-passive, tx suspends transmission for 8 bits after each error frame; rx's active
//    flag still starts at bit 18 (its own stuff error), so an attempt is 8 + 35 = 43 bits;
//  - the 32nd error makes TEC 256: bus-off at 560 + 16 x 43 = 1248 bits = 2496 us. Its
//    recovery (127 x 11 more bits, 5.29 ms) is after the run.
constexpr Duration passive_at = 560 * bit;
constexpr Duration bus_off_at = 1248 * bit;

std::string flipped(const std::string& fault_keys, const std::string& checks, const std::string& stop = "5ms") {
  return R"([simulation]
stop_time = ")" +
         stop + R"("

[[bus]]
name = "can"
bitrate = 500_000

  [[bus.node]]
  name = "tx"
    [[bus.node.message]]
    id = 0x000
    period = "10ms"
    dlc = 0

  [[bus.node]]
  name = "rx"

[[fault]]
name = "flip"
kind = "can-bit-error"
bus = "can"
sender = "tx"
bit = 17
)" + fault_keys +
         "\n" + checks;
}

TEST(CanErrorState, ReportsErrorPassiveAndBusOffAtTheEndOfTheirErrorFrames) {
  const Checked run(
      flipped("", check("none", "can-error-state", "bus = \"can\"") +
                      check("passive allowed", "can-error-state", "bus = \"can\"\nallow = \"error-passive\"") +
                      check("listener", "can-error-state", "bus = \"can\"\nnode = \"rx\"") +
                      check("sender", "can-error-state", "bus = \"can\"\nnode = \"tx\"") +
                      check("late", "can-error-state", "bus = \"can\"\nfrom = \"1.5ms\"") +
                      check("early", "can-error-state", "bus = \"can\"\nuntil = \"1120us\"")));
  ASSERT_EQ(passive_at, 1120us);
  ASSERT_EQ(bus_off_at, 2496us);
  const CheckRecord& none = run.record("none");
  EXPECT_EQ(none.verdict(), Verdict::fail);
  EXPECT_EQ(times(none), (std::vector<TimePoint>{at(passive_at), at(bus_off_at)}));
  EXPECT_EQ(none.message(), "at 0.00112 s: node 'tx' became error-passive (2 violations)");
  EXPECT_EQ(none.reads(), std::vector<std::string>{"can"});
  const CheckRecord& allowed = run.record("passive allowed");
  EXPECT_EQ(times(allowed), std::vector<TimePoint>{at(bus_off_at)});
  EXPECT_EQ(allowed.message(), "at 0.002496 s: node 'tx' went bus-off");
  // rx counted 32 receive errors: error-active all along.
  EXPECT_EQ(run.record("listener").verdict(), Verdict::pass);
  EXPECT_EQ(run.record("listener").message(), "every node stayed error-active");
  EXPECT_EQ(run.record("listener").reads(), std::vector<std::string>{"can rx"});
  EXPECT_EQ(times(run.record("sender")), times(none));
  EXPECT_EQ(times(run.record("late")), std::vector<TimePoint>{at(bus_off_at)});
  // The window [0, 1120 us) ends just before the change.
  EXPECT_EQ(run.record("early").verdict(), Verdict::pass);
}

TEST(CanErrorState, AllowErrorPassivePassesANodeThatStaysErrorPassive) {
  // count = 20: 16 errors to error-passive (1120 us), 4 more of 43 bits (the 20th error frame
  // ends at 560 + 4 x 43 = 732 bits), then 8 bits of suspend transmission and the 21st attempt
  // goes through: 740 + 53 = 793 bits = 1586 us, TEC 160 - 1 = 159, still error-passive.
  const Checked run(flipped(
      "count = 20", check("none", "can-error-state", "bus = \"can\"") +
                        check("passive allowed", "can-error-state", "bus = \"can\"\nallow = \"error-passive\"") +
                        check("in time", "can-response", "bus = \"can\"\nid = 0x000\nmax = \"1586us\"") +
                        check("late", "can-response", "bus = \"can\"\nid = 0x000\nmax = \"1585.999us\"")));
  EXPECT_EQ(times(run.record("none")), std::vector<TimePoint>{at(passive_at)});
  EXPECT_EQ(run.record("passive allowed").verdict(), Verdict::pass);
  EXPECT_EQ(run.record("passive allowed").message(), "no node went bus-off");
  EXPECT_EQ(run.record("in time").verdict(), Verdict::pass);
  EXPECT_EQ(run.record("in time").message(), "1 frame, max response 1.586ms (0x000 at 0.001586 s)");
  EXPECT_EQ(times(run.record("late")), std::vector<TimePoint>{at(793 * bit)});
}

// tx's error states as the medium reports them, error frame by error frame.
struct StateChanges {
  std::vector<std::pair<TimePoint, ErrorState>> changes;
  ErrorState last = ErrorState::active;
  void on_error(const BusError& e) {
    const ErrorState now = e.nodes[0].state;  // tx is node 0, the first attached
    if (now != last) changes.emplace_back(e.frame.end, now);
    last = now;
  }
};

// A window that begins after the first changes sees the later ones. Here tx recovers from bus-off 127 x 11 bits after
// 2496 us, at 2496 + 2794 = 5290 us, as error-active with TEC 0, and its frame (still the
// first, waiting) starts at once and is flipped again: error-passive at 5290 + 1120 = 6410 us,
// bus-off at 5290 + 2496 = 7786 us. A check from 6 ms on fails twice.
TEST(CanErrorState, SeesTheChangesAfterTheFirstOnes) {
  StateChanges seen;
  const Checked run(flipped("", check("later", "can-error-state", "bus = \"can\"\nfrom = \"6ms\""), "9ms"),
                    [&seen](System& system) {
                      dynamic_cast<CanBusComponent&>(*system.find("can"))
                          .bus()
                          .medium()
                          .add_error_observer(ErrorHandler::member<&StateChanges::on_error>(&seen));
                    });
  constexpr Duration recovered = bus_off_at + 127 * 11 * bit;
  ASSERT_EQ(recovered, 5290us);
  // The states after each error frame, where they change: the recovery has no error frame of
  // its own, so the first after it (35 bits after 5290 us, TEC 8) shows tx error-active again.
  EXPECT_EQ(seen.changes,
            (std::vector<std::pair<TimePoint, ErrorState>>{{at(passive_at), ErrorState::passive},
                                                           {at(bus_off_at), ErrorState::bus_off},
                                                           {at(recovered + 35 * bit), ErrorState::active},
                                                           {at(recovered + passive_at), ErrorState::passive},
                                                           {at(recovered + bus_off_at), ErrorState::bus_off}}));
  const CheckRecord& later = run.record("later");
  EXPECT_EQ(later.verdict(), Verdict::fail);
  EXPECT_EQ(times(later), (std::vector<TimePoint>{at(recovered + passive_at), at(recovered + bus_off_at)}));
}

// ---- bus-load -----------------------------------------------------------------------------

// "a" sends 0x000 (DLC 0, 106 us) every 1 ms from 0; "b" sends 0x555 (8 x 55, 224 us) every
// 20 ms from 12 ms. At 12 ms both are queued: 0x000 runs 12.000-12.106 ms, 0x555
// 12.106-12.330 ms. In 30 ms, the frames of a queued at 0 .. 29 ms end in the run (the one of
// 30 ms ends after it), and b's of 12 ms:
//  - the whole run: (30 x 106 + 224) us / 30 ms = 3404 / 30000 = 11.347 %;
//  - by 10 ms: [0, 10) 1060 us (10.60 %), [10, 20) 1060 + 224 = 1284 us (12.84 %), [20, 30)
//    10.60 %;
//  - by 7 ms, whole windows only: [0, 7), [7, 14) (7 x 106 + 224 = 966 us, 13.80 %), [14, 21),
//    [21, 28); [28, 30) is not judged;
//  - by 12.2 ms, 0x555 straddles 12.2 ms: 94 us of it in [0, 12.2) with a's 13 frames of 0 ..
//    12 ms (1378 + 94 = 1472 us, 12.066 %), 130 us in [12.2, 24.4) with a's 12 frames of
//    13 .. 24 ms (1272 + 130 = 1402 us, 11.492 %).
std::string loaded(const std::string& checks, const std::string& stop = "30ms") {
  return R"([simulation]
stop_time = ")" +
         stop + R"("

[[bus]]
name = "body"
bitrate = 500_000

  [[bus.node]]
  name = "a"
    [[bus.node.message]]
    id = 0x000
    period = "1ms"
    dlc = 0

  [[bus.node]]
  name = "b"
    [[bus.node.message]]
    id = 0x555
    period = "20ms"
    offset = "12ms"
    data = "55 55 55 55 55 55 55 55"

)" + checks;
}

TEST(BusLoad, OverTheWholeRunIsTheFramesTimeOverTheRunsTime) {
  const Checked run(loaded(check("above", "bus-load", "bus = \"body\"\nmax = 0.1135") +
                           check("below", "bus-load", "bus = \"body\"\nmax = 0.1134")));
  EXPECT_EQ(run.record("above").verdict(), Verdict::pass);
  EXPECT_EQ(run.record("above").message(), "load 11.35 %");
  const CheckRecord& below = run.record("below");
  EXPECT_EQ(times(below), std::vector<TimePoint>{at(0ms)});
  EXPECT_EQ(below.message(), "at 0 s: load 11.35 % from 0 s for 30ms, above 11.34 %; load 11.35 %");
  EXPECT_EQ(below.reads(), std::vector<std::string>{"body"});
}

TEST(BusLoad, FromAndUntilBoundTheWindow) {
  // [10, 20): 1284 us in 10 ms; [0, 10): 1060 us; [20 ms, end of run at 30 ms]: 1060 us.
  const Checked run(
      loaded(check("middle", "bus-load", "bus = \"body\"\nmax = 0.128\nfrom = \"10ms\"\nuntil = \"20ms\"") +
             check("middle ok", "bus-load", "bus = \"body\"\nmax = 0.1285\nfrom = \"10ms\"\nuntil = \"20ms\"") +
             check("first", "bus-load", "bus = \"body\"\nmax = 0.1\nuntil = \"10ms\"") +
             check("last", "bus-load", "bus = \"body\"\nmax = 0.1\nfrom = \"20ms\"")));
  const CheckRecord& middle = run.record("middle");
  EXPECT_EQ(times(middle), std::vector<TimePoint>{at(10ms)});
  EXPECT_EQ(middle.message(), "at 0.01 s: load 12.84 % from 0.01 s for 10ms, above 12.80 %; load 12.84 %");
  EXPECT_EQ(run.record("middle ok").verdict(), Verdict::pass);
  EXPECT_EQ(run.record("first").message(), "at 0 s: load 10.60 % from 0 s for 10ms, above 10.00 %; load 10.60 %");
  EXPECT_EQ(run.record("last").message(), "at 0.02 s: load 10.60 % from 0.02 s for 10ms, above 10.00 %; load 10.60 %");
}

TEST(BusLoad, AWindowJudgesEveryWholeWindowOfTheRun) {
  const Checked run(loaded(check("10ms", "bus-load", "bus = \"body\"\nmax = 0.12\nwindow = \"10ms\"") +
                           check("10ms all", "bus-load", "bus = \"body\"\nmax = 0.1\nwindow = \"10ms\"") +
                           check("7ms", "bus-load", "bus = \"body\"\nmax = 0.1\nwindow = \"7ms\"") +
                           check("12.2ms", "bus-load", "bus = \"body\"\nmax = 0.115\nwindow = \"12.2ms\"") +
                           check("12.2ms all", "bus-load", "bus = \"body\"\nmax = 0.1149\nwindow = \"12.2ms\"")));
  const CheckRecord& ten = run.record("10ms");
  EXPECT_EQ(times(ten), std::vector<TimePoint>{at(10ms)});
  EXPECT_EQ(ten.message(),
            "at 0.01 s: load 12.84 % from 0.01 s for 10ms, above 12.00 %; max load 12.84 % (the 10ms from 0.01 s)");
  EXPECT_EQ(times(run.record("10ms all")), (std::vector<TimePoint>{at(0ms), at(10ms), at(20ms)}));
  EXPECT_EQ(times(run.record("7ms")), (std::vector<TimePoint>{at(0ms), at(7ms), at(14ms), at(21ms)}));
  EXPECT_EQ(run.record("7ms").message(),
            "at 0 s: load 10.60 % from 0 s for 7ms, above 10.00 % (4 violations); max load 13.80 % (the 7ms from "
            "0.007 s)");
  // The straddling frame is split at 12.2 ms: [0, 12.2) is the fuller one.
  const CheckRecord& split = run.record("12.2ms");
  EXPECT_EQ(times(split), std::vector<TimePoint>{at(0ms)});
  EXPECT_EQ(split.message(),
            "at 0 s: load 12.07 % from 0 s for 12.2ms, above 11.50 %; max load 12.07 % (the 12.2ms from 0 s)");
  EXPECT_EQ(times(run.record("12.2ms all")), (std::vector<TimePoint>{at(0ms), at(12200us)}));
}

TEST(BusLoad, AFrameThatStraddlesUntilCountsUpToIt) {
  // Until 10.05 ms: a's frame of 10 ms (10.000-10.106 ms) has 50 us in the window, as a frame
  // that straddles `from` has its part after it. [0, 10.05): 10 x 106 + 50 = 1110 us, 11.04 %.
  // By 5.025 ms: a's frame of 5 ms puts 25 us into the first window and 81 us into the
  // second: 5 x 106 + 25 = 555 us and 81 + 4 x 106 + 50 = 555 us, 11.04 % each.
  const Checked run(
      loaded(check("whole", "bus-load", "bus = \"body\"\nmax = 0.11\nuntil = \"10.05ms\"") +
             check("windows", "bus-load", "bus = \"body\"\nmax = 0.11\nwindow = \"5.025ms\"\nuntil = \"10.05ms\"")));
  EXPECT_EQ(run.record("whole").message(), "at 0 s: load 11.04 % from 0 s for 10.05ms, above 11.00 %; load 11.04 %");
  EXPECT_EQ(times(run.record("windows")), (std::vector<TimePoint>{at(0ms), at(5025us)}));
}

TEST(BusLoad, AWindowLongerThanTheRunCannotBeJudged) {
  // No whole window of 50 ms fits into 30 ms: the check says it could not judge, rather than
  // passing with a load of 0 that it never measured.
  const Checked run(loaded(check("long", "bus-load", "bus = \"body\"\nmax = 0.1\nwindow = \"50ms\"") +
                           check("late", "bus-load", "bus = \"body\"\nmax = 0.1\nfrom = \"40ms\"")));
  const CheckRecord& long_window = run.record("long");
  EXPECT_EQ(long_window.verdict(), Verdict::error);
  EXPECT_EQ(long_window.message(), "no whole window of 50ms fits between 0 s and 0.03 s");
  EXPECT_EQ(run.record("late").verdict(), Verdict::error);
  EXPECT_EQ(run.record("late").message(), "the run ended before the check's window began");
  EXPECT_EQ(run.report().verdict(), Verdict::error);
}

// ---- summary.json ---------------------------------------------------------------------------

TEST(BusChecks, SummaryListsTheVerdictsTimesAndReads) {
  const Checked run(two_senders(check("low late", "can-response", "bus = \"body\"\nid = 0x555\nmax = \"300us\"") +
                                check("load", "bus-load", "bus = \"body\"\nmax = 0.5")));
  const nlohmann::json& s = run.summary();
  EXPECT_EQ(s["verdict"], "fail");
  ASSERT_EQ(s["checks"].size(), 2u);
  const nlohmann::json& late = s["checks"][0];
  EXPECT_EQ(late["name"], "low late");
  EXPECT_EQ(late["kind"], "can-response");
  EXPECT_EQ(late["verdict"], "fail");
  EXPECT_EQ(late["violations"], 10);
  EXPECT_DOUBLE_EQ(late["first_violation_s"].get<double>(), 0.00033);
  ASSERT_EQ(late["violation_times_s"].size(), 10u);
  EXPECT_DOUBLE_EQ(late["violation_times_s"][9].get<double>(), 0.09033);
  EXPECT_EQ(late["reads"], nlohmann::json::array({"body 0x555"}));
  // 10 x (106 + 224) us in 100 ms.
  EXPECT_EQ(s["checks"][1]["verdict"], "pass");
  EXPECT_EQ(s["checks"][1]["message"], "load 3.30 %");
}

// ---- located errors -------------------------------------------------------------------------

struct BadKeys {
  const char* name;  // of the test case
  const char* keys;  // of the [[check]] 'x', after its name and kind
  const char* line;  // the start of the line the error points at ("" = the [[check]] header)
  int column;
  const char* message;
};

class BusCheckErrors : public ::testing::TestWithParam<BadKeys> {};

TEST_P(BusCheckErrors, NameTheKeyAndItsPlace) {
  const BadKeys& p = GetParam();
  const std::string text = loaded("[[check]]\nname = \"x\"\n" + std::string(p.keys) + "\n");
  const std::string line = *p.line != 0 ? p.line : "[[check]]";
  EXPECT_EQ(error_of(text), located(text, line, p.column, p.message)) << text;
}

INSTANTIATE_TEST_SUITE_P(
    Keys, BusCheckErrors,
    ::testing::Values(BadKeys{"UnknownBus", "kind = \"can-response\"\nbus = \"bdy\"\nid = 1\nmax = \"1ms\"",
                              "bus = ", 7, "'bus' 'bdy' is not a CAN bus of the scenario; did you mean 'body'?"},
                      BadKeys{"MissingBus", "kind = \"bus-load\"\nmax = 0.5", "", 1, "missing key 'bus'"},
                      BadKeys{"ResponseWithoutId", "kind = \"can-response\"\nbus = \"body\"\nmax = \"1ms\"", "", 1,
                              "needs 'id', the identifier whose frames it times"},
                      BadKeys{"ResponseWithoutMax", "kind = \"can-response\"\nbus = \"body\"\nid = 0x555", "", 1,
                              "missing key 'max'"},
                      BadKeys{"ResponseMaxZero", "kind = \"can-response\"\nbus = \"body\"\nid = 0x555\nmax = \"0s\"",
                              "max = ", 7, "'max' must be positive"},
                      BadKeys{"IdTooLarge", "kind = \"can-response\"\nbus = \"body\"\nid = 0x800\nmax = \"1ms\"",
                              "id = ", 6, "'id' 0x800 does not fit 11 bits"},
                      BadKeys{"DropsIdTooLarge",
                              "kind = \"can-drops\"\nbus = \"body\"\nid = 0x20000000\nextended = true", "id = ", 6,
                              "'id' 0x20000000 does not fit 29 bits"},
                      BadKeys{"LoadAboveOne", "kind = \"bus-load\"\nbus = \"body\"\nmax = 1.5", "max = ", 7,
                              "'max' must be a load from 0 to 1 (0.4 is 40 %)"},
                      BadKeys{"LoadNegative", "kind = \"bus-load\"\nbus = \"body\"\nmax = -0.1", "max = ", 7,
                              "'max' must be a load from 0 to 1 (0.4 is 40 %)"},
                      BadKeys{"LoadWindowZero", "kind = \"bus-load\"\nbus = \"body\"\nmax = 0.5\nwindow = \"0s\"",
                              "window = ", 10, "'window' must be positive"},
                      BadKeys{"UnknownNode", "kind = \"can-error-state\"\nbus = \"body\"\nnode = \"bb\"", "node = ", 8,
                              "'node' 'bb' is no node of bus 'body'; did you mean 'b'?"},
                      BadKeys{"MisspelledKey", "kind = \"bus-load\"\nbus = \"body\"\nmax = 0.5\nwindw = \"1ms\"",
                              "windw = ", 1, "unknown key 'windw'; did you mean 'window'?"}),
    [](const ::testing::TestParamInfo<BadKeys>& param) { return std::string(param.param.name); });

TEST(BusCheckErrors, AllowIsAChoice) {
  const std::string text = loaded(check("x", "can-error-state", "bus = \"body\"\nallow = \"bus-off\""));
  const std::string message = error_of(text);
  EXPECT_NE(message.find(fmt::format("test.toml:{}:9: error: [[check]] 'x': 'allow'", line_of(text, "allow = "))),
            std::string::npos)
      << message;
  EXPECT_NE(message.find("error-passive"), std::string::npos) << message;
}

}  // namespace
}  // namespace vecusim::bus
