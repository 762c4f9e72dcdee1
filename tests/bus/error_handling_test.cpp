// Error frames on the medium, fault confinement of its nodes, retransmission, suspend
// transmission and bus-off recovery, against times and counters worked out by hand from the
// frame's bits (ISO 11898-1:2015, clauses 10.11 and 12).
//
// Frame lengths come from frame_bits(), which is checked against an independent bit-level
// oracle elsewhere; what these tests derive is everything the error adds to it:
//  - ACK error: the flag starts at the ACK delimiter, bit T - 11 of a frame of T bits
//    (T counts SOF .. intermission; the tail after the stuffed region is 13 bits: CRC
//    delimiter, ACK slot, ACK delimiter, 7 EOF, 3 intermission);
//  - an active flag is 6 bits, a passive one 6 recessive bits, the delimiter 8, the
//    intermission 3, suspend transmission 8 (error-passive transmitter);
//  - 500 kbit/s: one bit is 2 us.
#include <gtest/gtest.h>

#include <vector>

#include "bus_test_util.hpp"
#include "vecusim/bus/can_bus.hpp"

namespace vecusim::bus {
namespace {

using namespace std::chrono_literals;
using testing::frame8;
using testing::Recorder;

constexpr Duration bit = 2us;  // 500 kbit/s
Duration bits(std::int64_t n) { return n * bit; }

struct ErrorLog {
  struct Entry {
    TimePoint sof, flag_start, end;
    ErrorKind kind;
    int bit;
    std::uint32_t detector;
    int flag_bits;
    std::vector<NodeErrorView> nodes;
  };
  std::vector<Entry> errors;
  void on_error(const BusError& e) {
    errors.push_back({e.frame.arbitration_start,
                      e.flag_start,
                      e.frame.end,
                      e.kind,
                      e.bit,
                      e.first_detector.value,
                      e.bits.flag,
                      {e.nodes.begin(), e.nodes.end()}});
  }
};

struct StateLog {
  std::vector<ErrorStateChange> changes;
  void on_change(const ErrorStateChange& c) { changes.push_back(c); }
};

// Disturbs the first `count` frames (every attempt is a frame on the wire) with `d`.
struct Disturber {
  Disturbance d;
  int count = 1'000'000;
  int fired = 0;
  bool on_frame(const Transmission&, Disturbance& out) {
    if (fired >= count) return false;
    ++fired;
    out = d;
    return true;
  }
};

int total_bits(const CanFrame& f) { return frame_bits(f).total; }

// ---- a lone transmitter ---------------------------------------------------------------------

TEST(ErrorHandling, ALoneTransmitterGetsAckErrorsAndStaysErrorPassive) {
  Kernel k;
  CanBus can{BusConfig{}};
  can.bind(k);
  ErrorLog log;
  can.medium().add_error_observer(ErrorHandler::member<&ErrorLog::on_error>(&log));
  Recorder r;
  StateLog states;
  DeviceOptions o = r.options();
  o.on_error_state = ErrorStateHandler::member<&StateLog::on_change>(&states);
  NetworkInterface& n = can.attach("alone", o);
  const CanFrame f = frame8(0x123, 0x5A);
  const int T = total_bits(f);
  n.add(f);
  k.run_until(TimePoint{50ms});

  ASSERT_GE(log.errors.size(), 40u);
  EXPECT_TRUE(r.confirmed.empty());
  TimePoint sof{};
  for (std::size_t i = 0; i < 40; ++i) {
    const auto& e = log.errors[i];
    SCOPED_TRACE(i);
    const bool active = i < 16;  // the 16th error still has an active flag (rule i)
    EXPECT_EQ(e.sof, sof);
    EXPECT_EQ(e.kind, ErrorKind::ack);
    EXPECT_EQ(e.bit, T - 12);  // the ACK slot
    EXPECT_EQ(e.flag_start, sof + bits(T - 11));
    EXPECT_EQ(e.flag_bits, 6);
    EXPECT_EQ(e.end, sof + bits(T - 11 + 6 + 8 + 3));
    // TEC + 8 per error until 128, then the error-passive ACK exception keeps it there.
    EXPECT_EQ(e.nodes[0].transmit_errors, std::min<int>(8 * static_cast<int>(i + 1), 128));
    EXPECT_EQ(e.nodes[0].state, i < 15 ? ErrorState::active : ErrorState::passive);
    // The next attempt: at once while error-active, after 8 bits of suspend transmission
    // once error-passive (from the end of the 16th error frame on).
    sof = e.end + (active && i < 15 ? Duration{0} : bits(8));
  }
  EXPECT_EQ(n.error_state(), ErrorState::passive);
  EXPECT_EQ(n.transmit_error_count(), 128);
  ASSERT_EQ(states.changes.size(), 1u);
  EXPECT_EQ(states.changes[0].state, ErrorState::passive);
  EXPECT_EQ(states.changes[0].transmit_errors, 128);
  EXPECT_EQ(states.changes[0].time, log.errors[15].end);
  EXPECT_EQ(can.medium().error_counts().error_frames, log.errors.size());
  EXPECT_EQ(can.medium().error_counts().by_kind[static_cast<int>(ErrorKind::ack)], log.errors.size());
}

TEST(ErrorHandling, IdealAcknowledgementLetsALoneTransmitterThrough) {
  Kernel k;
  BusConfig config;
  config.ideal_acknowledge = true;
  CanBus can{config};
  can.bind(k);
  Recorder r;
  NetworkInterface& n = can.attach("alone", r.options());
  const CanFrame f = frame8(0x123);
  n.add(f);
  k.run_until(TimePoint{10ms});
  ASSERT_EQ(r.confirmed.size(), 1u);
  EXPECT_EQ(r.confirmed[0].end, TimePoint{} + bits(total_bits(f)));
  EXPECT_EQ(can.medium().error_counts().error_frames, 0u);
}

// ---- a frame corrupted on every attempt -------------------------------------------------------

// A bit of the data field right after a stuff bit: eight zero bytes are stuffed 0 0 0 0 0 1,
// so the bit after a stuff bit is the first of five dominant bits, and the stuff bit before
// it follows five dominant ones.
int data_bit_after_stuff(const CanFrame& f) {
  const std::vector<WireBit> w = wire_bits(f);
  for (int i = 6; i + 6 < static_cast<int>(w.size()); ++i)
    if (w[i - 1].field == BitField::stuff && w[i].field == BitField::data && w[i + 5].field == BitField::stuff &&
        w[i - 1].level && !w[i - 2].level && !w[i].level)
      return i;
  return -1;
}

TEST(ErrorHandling, ACorruptedFrameTakesItsSenderToBusOffAndBack) {
  Kernel k;
  CanBus can{BusConfig{}};
  can.bind(k);
  ErrorLog log;
  can.medium().add_error_observer(ErrorHandler::member<&ErrorLog::on_error>(&log));
  Recorder ra, rb;
  StateLog sa;
  DeviceOptions oa = ra.options();
  oa.on_error_state = ErrorStateHandler::member<&StateLog::on_change>(&sa);
  NetworkInterface& a = can.attach("a", oa);
  NetworkInterface& b = can.attach("b", rb.options());
  const CanFrame f = frame8(0x100);  // eight zero bytes
  const int T = total_bits(f);
  const int p = data_bit_after_stuff(f);
  ASSERT_GT(p, 0);
  Disturber flip{{Disturbance::Kind::bit_flip, p}, 32};
  can.medium().set_disturbance(DisturbanceSource::member<&Disturber::on_frame>(&flip));
  a.add(f);
  k.run_until(TimePoint{200ms});

  ASSERT_EQ(log.errors.size(), 32u);
  TimePoint sof{};
  for (int i = 0; i < 32; ++i) {
    const auto& e = log.errors[i];
    SCOPED_TRACE(i);
    const bool active = i < 16;
    EXPECT_EQ(e.sof, sof);
    EXPECT_EQ(e.kind, ErrorKind::bit);
    EXPECT_EQ(e.bit, p);
    EXPECT_EQ(e.detector, 0u);
    EXPECT_EQ(e.flag_start, sof + bits(p + 1));
    if (active) {
      // a's flag (dominant) from p + 1; b sees 1 (stuff) 1 (flipped) and then six dominant
      // bits: its stuff error at p + 6, its flag p + 7 .. p + 12: 12 bits superposed.
      EXPECT_EQ(e.nodes[1].kind, ErrorKind::stuff);
      EXPECT_EQ(e.nodes[1].bit, p + 6);
      EXPECT_EQ(e.flag_bits, 12);
    } else {
      // a's passive flag is recessive: b sees the stuff bit, the flipped bit and four flag
      // bits recessive, a stuff error at p + 4, its flag p + 5 .. p + 10; a's passive flag
      // is complete with the 6 equal (dominant) bits of b's: 10 bits.
      EXPECT_EQ(e.nodes[1].bit, p + 4);
      EXPECT_EQ(e.flag_bits, 10);
    }
    EXPECT_EQ(e.end, e.flag_start + bits(e.flag_bits + 8 + 3));
    // Rule c: + 8 per error, error-passive or not (no ACK error); b: rule a, + 1.
    EXPECT_EQ(e.nodes[0].transmit_errors, std::min(8 * (i + 1), 256));
    EXPECT_EQ(e.nodes[1].receive_errors, i + 1);
    EXPECT_EQ(e.nodes[0].state, i < 15 ? ErrorState::active : i < 31 ? ErrorState::passive : ErrorState::bus_off);
    sof = e.end + (i < 15 || i == 31 ? Duration{0} : bits(8));
  }
  // Bus-off at the end of the 32nd error frame; the error delimiter and intermission are the
  // first of the 128 sequences of 11 recessive bits, the idle bus gives the other 127.
  const TimePoint bus_off = log.errors[31].end;
  const TimePoint recovered = bus_off + bits(127 * 11);
  ASSERT_EQ(sa.changes.size(), 3u);
  EXPECT_EQ(sa.changes[0].state, ErrorState::passive);
  EXPECT_EQ(sa.changes[0].time, log.errors[15].end);
  EXPECT_EQ(sa.changes[1].state, ErrorState::bus_off);
  EXPECT_EQ(sa.changes[1].time, bus_off);
  EXPECT_EQ(sa.changes[2].state, ErrorState::active);
  EXPECT_EQ(sa.changes[2].time, recovered);
  EXPECT_EQ(sa.changes[2].transmit_errors, 0);
  // The frame goes out at once, for the 33rd time, and b gets it.
  ASSERT_EQ(ra.confirmed.size(), 1u);
  EXPECT_EQ(ra.confirmed[0].start, recovered);
  EXPECT_EQ(ra.confirmed[0].end, recovered + bits(T));
  EXPECT_EQ(ra.confirmed[0].attempts, 33u);
  ASSERT_EQ(rb.received.size(), 1u);
  EXPECT_EQ(b.receive_error_count(), 31);  // rule h: - 1 for the good frame
  EXPECT_EQ(a.transmit_error_count(), 0);
  const NodeErrorHistory& h = can.medium().error_counts().nodes[0];
  EXPECT_EQ(h.error_passive, 1u);
  EXPECT_EQ(h.bus_off, 1u);
  EXPECT_EQ(h.recovered, 1u);
  EXPECT_EQ(h.max_transmit_errors, 256);
}

TEST(ErrorHandling, RecoveryOnRequestWaitsForTheHost) {
  Kernel k;
  CanBus can{BusConfig{}};
  can.bind(k);
  Recorder ra, rb;
  DeviceOptions oa = ra.options();
  oa.recovery = BusOffRecovery::on_request;
  NetworkInterface& a = can.attach("a", oa);
  can.attach("b", rb.options());
  const CanFrame f = frame8(0x100);
  const int T = total_bits(f);
  Disturber flip{{Disturbance::Kind::bit_flip, data_bit_after_stuff(f)}, 32};
  can.medium().set_disturbance(DisturbanceSource::member<&Disturber::on_frame>(&flip));
  a.add(f);
  k.run_until(TimePoint{100ms});
  EXPECT_EQ(a.error_state(), ErrorState::bus_off);
  EXPECT_TRUE(ra.confirmed.empty());
  auto request = [&] { a.request_recovery(); };
  testing::at(k, TimePoint{100ms}, Phase::ecu, request);
  k.run_until(TimePoint{200ms});
  // 128 sequences of 11 bits from the request, on an idle bus.
  ASSERT_EQ(ra.confirmed.size(), 1u);
  EXPECT_EQ(ra.confirmed[0].start, TimePoint{100ms} + bits(128 * 11));
  EXPECT_EQ(ra.confirmed[0].end, TimePoint{100ms} + bits(128 * 11 + T));
}

// ---- a local CRC error ---------------------------------------------------------------------------

TEST(ErrorHandling, ALocalCrcErrorDestroysTheFrameForAllAndDelaysTheOthersByTheAttempt) {
  auto run = [](bool with_error, ErrorLog& log, Recorder& ra, Recorder& rb, Recorder& rc, std::vector<int>& counters) {
    Kernel k;
    CanBus can{BusConfig{}};
    can.bind(k);
    can.medium().add_error_observer(ErrorHandler::member<&ErrorLog::on_error>(&log));
    NetworkInterface& a = can.attach("a", ra.options());
    NetworkInterface& b = can.attach("b", rb.options());
    NetworkInterface& c = can.attach("c", rc.options());
    Disturber crc{{Disturbance::Kind::crc_error, 0, NodeIndex{1}}, with_error ? 1 : 0};
    can.medium().set_disturbance(DisturbanceSource::member<&Disturber::on_frame>(&crc));
    a.add(frame8(0x100));
    c.add(frame8(0x200));
    k.run_until(TimePoint{10ms});
    counters = {a.transmit_error_count(), b.receive_error_count(), c.receive_error_count(), a.receive_error_count()};
  };
  ErrorLog clean_log, log;
  Recorder ra0, rb0, rc0, ra, rb, rc;
  std::vector<int> clean_counters, counters;
  run(false, clean_log, ra0, rb0, rc0, clean_counters);
  run(true, log, ra, rb, rc, counters);
  const int T = total_bits(frame8(0x100));
  ASSERT_EQ(log.errors.size(), 1u);
  const auto& e = log.errors[0];
  // b finds the CRC error at the end of the CRC, signals it from the first EOF bit (T - 10);
  // a and c see that dominant bit where EOF must be recessive: a form error, one bit later.
  EXPECT_EQ(e.kind, ErrorKind::crc);
  EXPECT_EQ(e.detector, 1u);
  EXPECT_EQ(e.bit, T - 11);
  EXPECT_EQ(e.flag_start, TimePoint{} + bits(T - 10));
  EXPECT_EQ(e.nodes[0].kind, ErrorKind::form);
  EXPECT_EQ(e.nodes[0].bit, T - 10);
  EXPECT_EQ(e.nodes[2].kind, ErrorKind::form);
  EXPECT_EQ(e.flag_bits, 7);
  const Duration attempt = bits(T - 10 + 7 + 8 + 3);
  EXPECT_EQ(e.end, TimePoint{} + attempt);
  // After the error frame: a + 8 (rule c); b + 1 (rule a) and + 8 (rule b: the others' flags
  // go on after its own); c + 1.
  EXPECT_EQ(e.nodes[0].transmit_errors, 8);
  EXPECT_EQ(e.nodes[1].receive_errors, 9);
  EXPECT_EQ(e.nodes[2].receive_errors, 1);
  // The retransmission wins again; then c's frame. Everything after the error is later by
  // the destroyed attempt exactly.
  ASSERT_EQ(ra.confirmed.size(), 1u);
  ASSERT_EQ(rc.confirmed.size(), 1u);
  EXPECT_EQ(ra.confirmed[0].start, TimePoint{} + attempt);
  EXPECT_EQ(ra.confirmed[0].attempts, 2u);
  EXPECT_EQ(ra.confirmed[0].end, ra0.confirmed[0].end + attempt);
  EXPECT_EQ(rc.confirmed[0].end, rc0.confirmed[0].end + attempt);
  // Rule g for a (8 -> 7); rule h for b twice (9 -> 7) and c once, as receiver of a's frame.
  EXPECT_EQ(counters, (std::vector<int>{7, 7, 0, 0}));
  EXPECT_EQ(clean_counters, (std::vector<int>{0, 0, 0, 0}));
}

TEST(ErrorHandling, AnErrorPassiveReceiversOwnErrorLeavesTheFrameToTheOthers) {
  Kernel k;
  CanBus can{BusConfig{}};
  can.bind(k);
  ErrorLog log;
  can.medium().add_error_observer(ErrorHandler::member<&ErrorLog::on_error>(&log));
  Recorder ra, rb, rc;
  StateLog sb;
  NetworkInterface& a = can.attach("a", ra.options());
  DeviceOptions ob = rb.options();
  ob.on_error_state = ErrorStateHandler::member<&StateLog::on_change>(&sb);
  NetworkInterface& b = can.attach("b", ob);
  can.attach("c", rc.options());
  // b's own CRC error on 16 attempts in a row: while error-active each costs it 1 (rule a)
  // + 8 (rule b: the others' flags go on after its own): 15 errors, REC 135, error-passive.
  Disturber crc{{Disturbance::Kind::crc_error, 0, NodeIndex{1}}, 16};
  can.medium().set_disturbance(DisturbanceSource::member<&Disturber::on_frame>(&crc));
  for (int i = 0; i < 16; ++i) a.add(frame8(0x100, static_cast<std::uint8_t>(i)));
  k.run_until(TimePoint{100ms});
  EXPECT_EQ(log.errors.size(), 15u);
  EXPECT_EQ(log.errors[14].nodes[1].receive_errors, 135);
  // The 16th: b's passive flag leaves the bus recessive, a and c take the frame, b misses it
  // (REC 136). Then 15 good frames: the first sets REC back to 127 (rule h, this model's
  // choice in 119..127), the other 14 take 1 each.
  EXPECT_EQ(can.medium().error_counts().silent_errors, 1u);
  EXPECT_EQ(ra.confirmed.size(), 16u);
  EXPECT_EQ(rc.received.size(), 16u);
  ASSERT_EQ(rb.received.size(), 15u);
  EXPECT_EQ(rb.received[0].first_byte, 1);
  EXPECT_EQ(b.receive_error_count(), 127 - 14);
  // a: 15 * 8, then - 1 for each of its 16 good frames.
  EXPECT_EQ(a.transmit_error_count(), 15 * 8 - 16);
  ASSERT_EQ(sb.changes.size(), 2u);
  EXPECT_EQ(sb.changes[0].state, ErrorState::passive);
  EXPECT_EQ(sb.changes[0].receive_errors, 135);
  EXPECT_EQ(sb.changes[1].state, ErrorState::active);
  EXPECT_EQ(sb.changes[1].receive_errors, 127);
  EXPECT_EQ(sb.changes[1].time, rb.received[0].end);
}

// ---- CAN FD with BRS --------------------------------------------------------------------------

TEST(ErrorHandling, AnErrorInTheDataPhaseIsSignalledAtTheNominalRateFromTheNextBit) {
  Kernel k;
  BusConfig config;
  config.fd = true;
  config.rates = {500'000, 2'000'000};
  CanBus can{config};
  can.bind(k);
  ErrorLog log;
  can.medium().add_error_observer(ErrorHandler::member<&ErrorLog::on_error>(&log));
  Recorder ra, rb;
  NetworkInterface& a = can.attach("a", ra.options());
  can.attach("b", rb.options());
  std::vector<std::uint8_t> zeros(16, 0);
  const CanFrame f = CanFrame::make(CanId::standard(0x100), zeros, true, true);
  // A data bit after a stuff bit, as above: in the data phase (after BRS).
  const std::vector<WireBit> w = wire_bits(f);
  const int p = data_bit_after_stuff(f);
  ASSERT_GT(p, 0);
  int brs = 0;
  while (w[brs].field != BitField::brs) ++brs;
  ASSERT_TRUE(w[p].data_rate);
  Disturber flip{{Disturbance::Kind::bit_flip, p}, 1};
  can.medium().set_disturbance(DisturbanceSource::member<&Disturber::on_frame>(&flip));
  a.add(f);
  k.run_until(TimePoint{5ms});
  ASSERT_EQ(log.errors.size(), 1u);
  // SOF .. BRS at 2 us a bit, ESI .. the flipped bit at 0.5 us, then the error frame at 2 us:
  // 12 flag bits (the receiver's stuff error 6 bits after, as in the classical case), 8, 3.
  const TimePoint flag = TimePoint{} + bits(brs + 1) + (p - brs) * 500ns;
  EXPECT_EQ(log.errors[0].flag_start, flag);
  EXPECT_EQ(log.errors[0].flag_bits, 12);
  EXPECT_EQ(log.errors[0].end, flag + bits(12 + 8 + 3));
  ASSERT_EQ(ra.confirmed.size(), 1u);
  EXPECT_EQ(ra.confirmed[0].start, log.errors[0].end);
}

// ---- abstract loss and delay ----------------------------------------------------------------------

TEST(ErrorHandling, ALostFrameReachesNoReceiverAndADelayedOneArrivesLate) {
  Kernel k;
  CanBus can{BusConfig{}};
  can.bind(k);
  Recorder ra, rb, rc;
  NetworkInterface& a = can.attach("a", ra.options());
  can.attach("b", rb.options());
  can.attach("c", rc.options());
  const CanFrame f = frame8(0x100);
  const int T = total_bits(f);
  Disturber loss{{Disturbance::Kind::drop, 0, NodeIndex{1}}, 1};  // b loses the first frame
  can.medium().set_disturbance(DisturbanceSource::member<&Disturber::on_frame>(&loss));
  a.add(f);
  k.run_until(TimePoint{1ms});
  EXPECT_EQ(ra.confirmed.size(), 1u);  // no error frame: the sender is confirmed
  EXPECT_TRUE(rb.received.empty());
  ASSERT_EQ(rc.received.size(), 1u);

  Disturber late{{Disturbance::Kind::delay, 0, {}, true, 300us}, 1};  // every receiver, 300 us
  can.medium().set_disturbance(DisturbanceSource::member<&Disturber::on_frame>(&late));
  a.add(f);
  k.run_until(TimePoint{3ms});
  ASSERT_EQ(rb.received.size(), 1u);
  ASSERT_EQ(rc.received.size(), 2u);
  EXPECT_EQ(ra.confirmed[1].end, TimePoint{1ms} + bits(T));
  EXPECT_EQ(rb.received[0].end, TimePoint{1ms} + bits(T) + 300us);
  EXPECT_EQ(rc.received[1].end, TimePoint{1ms} + bits(T) + 300us);
  EXPECT_EQ(can.medium().error_counts().dropped, 1u);
  EXPECT_EQ(can.medium().error_counts().delayed, 1u);
}

// ---- a medium stuck dominant ------------------------------------------------------------------------

TEST(ErrorHandling, AnIdleBusStuckDominantMakesEveryNodeErrorPassiveByRuleF) {
  Kernel k;
  CanBus can{BusConfig{}};
  can.bind(k);
  Recorder ra, rb;
  StateLog sa, sb;
  DeviceOptions oa = ra.options(), ob = rb.options();
  oa.on_error_state = ErrorStateHandler::member<&StateLog::on_change>(&sa);
  ob.on_error_state = ErrorStateHandler::member<&StateLog::on_change>(&sb);
  NetworkInterface& a = can.attach("a", oa);
  NetworkInterface& b = can.attach("b", ob);
  const TimePoint t0{1ms}, t1{3ms};
  auto stick = [&] { can.medium().set_stuck_dominant(true); };
  auto unstick = [&] { can.medium().set_stuck_dominant(false); };
  auto queue = [&] { a.add(frame8(0x100)); };
  testing::at(k, t0, Phase::bus, stick);
  testing::at(k, t0 + 100us, Phase::ecu, queue);
  testing::at(k, t1, Phase::bus, unstick);
  k.run_until(TimePoint{10ms});
  // Both see an SOF at t0 and a stuff error at bit 5 (6 dominant bits): REC 1; their flags end
  // 6 bits later (bit 11); rule b at bit 12: 9; rule f every 8 bits after the flag: REC > 127
  // after 15 of them, 12 + 15 * 8 = 132 bits after t0.
  for (const StateLog* log : {&sa, &sb}) {
    ASSERT_GE(log->changes.size(), 1u);
    EXPECT_EQ(log->changes[0].state, ErrorState::passive);
    EXPECT_EQ(log->changes[0].time, t0 + bits(132));
    EXPECT_EQ(log->changes[0].receive_errors, 9 + 15 * 8);
  }
  // REC stops at 255; nobody is bus-off. a's frame, queued meanwhile, starts after the error
  // delimiter and intermission (11 bits) once the bus is recessive again.
  ASSERT_EQ(ra.confirmed.size(), 1u);
  EXPECT_EQ(ra.confirmed[0].start, t1 + bits(11));
  // Rule h: b's REC above 127 goes to 127, error-active again; a, the sender, keeps its 255.
  EXPECT_EQ(b.receive_error_count(), 127);
  EXPECT_EQ(b.error_state(), ErrorState::active);
  EXPECT_EQ(a.receive_error_count(), 255);
}

TEST(ErrorHandling, AFrameCaughtByAStuckDominantBusTakesItsSenderToBusOffAtItsBitTimes) {
  Kernel k;
  CanBus can{BusConfig{}};
  can.bind(k);
  ErrorLog log;
  can.medium().add_error_observer(ErrorHandler::member<&ErrorLog::on_error>(&log));
  Recorder ra, rb;
  StateLog sa, sb;
  DeviceOptions oa = ra.options(), ob = rb.options();
  oa.on_error_state = ErrorStateHandler::member<&StateLog::on_change>(&sa);
  ob.on_error_state = ErrorStateHandler::member<&StateLog::on_change>(&sb);
  NetworkInterface& a = can.attach("a", oa);
  can.attach("b", ob);
  const CanFrame f = frame8(0x100, 0x5A);
  const int T = total_bits(f);
  const std::vector<WireBit> w = wire_bits(f);
  const TimePoint t0{100us}, t1{10ms};
  auto stick = [&] { can.medium().set_stuck_dominant(true); };
  auto unstick = [&] { can.medium().set_stuck_dominant(false); };
  testing::at(k, t0, Phase::bus, stick);
  testing::at(k, t1, Phase::bus, unstick);
  a.add(f);
  k.run_until(TimePoint{20ms});
  // From bit 50 (100 us) on every bit is dominant: a detects a bit error at its first
  // recessive bit there; TEC 8 (rule c), then + 8 every 8 bits after its flag: error-passive
  // at the 15th step, bus-off at the 31st.
  int tx = 50;
  while (!w[tx].level || w[tx].field == BitField::ack_slot) ++tx;
  const TimePoint flag_end = TimePoint{} + bits(tx + 1 + 6);
  ASSERT_EQ(sa.changes.size(), 3u);
  EXPECT_EQ(sa.changes[0].state, ErrorState::passive);
  EXPECT_EQ(sa.changes[0].time, flag_end + bits(15 * 8));
  EXPECT_EQ(sa.changes[1].state, ErrorState::bus_off);
  EXPECT_EQ(sa.changes[1].time, flag_end + bits(31 * 8));
  EXPECT_EQ(sa.changes[1].transmit_errors, 256);
  // The recovery counts from t1: 128 sequences of 11 recessive bits; then the frame again.
  EXPECT_EQ(sa.changes[2].state, ErrorState::active);
  EXPECT_EQ(sa.changes[2].time, t1 + bits(128 * 11));
  ASSERT_EQ(ra.confirmed.size(), 1u);
  EXPECT_EQ(ra.confirmed[0].start, t1 + bits(128 * 11));
  EXPECT_EQ(ra.confirmed[0].end, t1 + bits(128 * 11 + T));
  // One error frame, from the SOF to the end of the delimiter and intermission after t1.
  ASSERT_EQ(log.errors.size(), 1u);
  const auto& e = log.errors[0];
  EXPECT_EQ(e.sof, TimePoint{});
  EXPECT_EQ(e.end, t1 + bits(11));
  EXPECT_EQ(e.nodes[0].kind, ErrorKind::bit);
  EXPECT_EQ(e.nodes[0].bit, tx);
  EXPECT_EQ(e.nodes[1].kind, ErrorKind::stuff);
  EXPECT_GE(e.nodes[1].bit, 50);
  EXPECT_LE(e.nodes[1].bit, 55);
  // b: REC 1 at its stuff error, 9 by rule b, error-passive 15 steps after its flag.
  ASSERT_GE(sb.changes.size(), 1u);
  EXPECT_EQ(sb.changes[0].state, ErrorState::passive);
  EXPECT_EQ(sb.changes[0].time, TimePoint{} + bits(e.nodes[1].bit + 1 + 6 + 15 * 8));
}

// ---- single shot, suspend -----------------------------------------------------------------------

TEST(ErrorHandling, ASingleShotControllerDropsADestroyedFrameAndALostArbitration) {
  Kernel k;
  CanBus can{BusConfig{}};
  can.bind(k);
  Recorder ra, rb, rc;
  DeviceOptions oa = ra.options();
  oa.single_shot = true;
  NetworkInterface& a = can.attach("a", oa);
  can.attach("b", rb.options());
  NetworkInterface& c = can.attach("c", rc.options());
  const CanFrame f = frame8(0x100);
  Disturber flip{{Disturbance::Kind::bit_flip, data_bit_after_stuff(f)}, 1};
  can.medium().set_disturbance(DisturbanceSource::member<&Disturber::on_frame>(&flip));
  a.add(f);
  k.run_until(TimePoint{5ms});
  EXPECT_TRUE(ra.confirmed.empty());
  EXPECT_EQ(a.controller().frames_abandoned(), 1u);
  // Lost arbitration: c's 0x050 wins over a's 0x300, which is not tried again.
  auto both = [&] {
    c.add(frame8(0x050));
    a.add(frame8(0x300));
  };
  testing::at(k, TimePoint{10ms}, Phase::ecu, both);
  k.run_until(TimePoint{20ms});
  EXPECT_TRUE(ra.confirmed.empty());
  EXPECT_EQ(rc.confirmed.size(), 1u);
  EXPECT_EQ(a.controller().frames_abandoned(), 2u);
  EXPECT_EQ(rb.received_ids(), (std::vector<std::uint32_t>{0x050}));
}

TEST(ErrorHandling, AnErrorPassiveTransmitterSuspendsButOthersMayUseTheBus) {
  Kernel k;
  CanBus can{BusConfig{}};
  can.bind(k);
  ErrorLog log;
  can.medium().add_error_observer(ErrorHandler::member<&ErrorLog::on_error>(&log));
  Recorder ra, rb;
  NetworkInterface& a = can.attach("a", ra.options());
  NetworkInterface& b = can.attach("b", rb.options());
  const CanFrame f = frame8(0x100);
  const int T = total_bits(f);
  // 20 errors: TEC 160, error-passive for the next 32 good frames.
  Disturber flip{{Disturbance::Kind::bit_flip, data_bit_after_stuff(f)}, 20};
  can.medium().set_disturbance(DisturbanceSource::member<&Disturber::on_frame>(&flip));
  for (int i = 0; i < 3; ++i) a.add(f);
  const CanFrame g = frame8(0x300);
  const int Tg = total_bits(g);
  auto queue_b = [&] { b.add(g); };
  TimePoint first{};
  k.run_until(TimePoint{30ms});
  ASSERT_EQ(log.errors.size(), 20u);
  first = log.errors[19].end + bits(8);
  ASSERT_EQ(ra.confirmed.size(), 3u);
  // Alone on the bus, a's frames are T + 8 bits apart: suspend transmission after each.
  EXPECT_EQ(ra.confirmed[0].start, first);
  EXPECT_EQ(ra.confirmed[1].start, first + bits(T + 8));
  EXPECT_EQ(ra.confirmed[2].start, first + bits(2 * (T + 8)));
  EXPECT_EQ(a.transmit_error_count(), 160 - 3);

  // Again, with b's frame queued during a suspension: b takes the idle bus at once, and a
  // follows b's frame without waiting (it was a receiver meanwhile).
  for (int i = 0; i < 2; ++i) a.add(f);
  const TimePoint again = TimePoint{30ms};
  testing::at(k, again + bits(T + 4), Phase::ecu, queue_b);
  k.run_until(TimePoint{60ms});
  ASSERT_EQ(ra.confirmed.size(), 5u);
  ASSERT_EQ(rb.confirmed.size(), 1u);
  EXPECT_EQ(ra.confirmed[3].start, again);
  EXPECT_EQ(rb.confirmed[0].start, again + bits(T + 4));
  EXPECT_EQ(ra.confirmed[4].start, again + bits(T + 4 + Tg));
}

}  // namespace
}  // namespace vecusim::bus
