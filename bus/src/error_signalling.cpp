// Error detection per node for a disturbed frame (error_signalling.hpp), on the wire bits of
// wire_bits(): only a disturbed frame pays for them.
#include "error_signalling.hpp"

#include <algorithm>
#include <string>

#include "vecusim/error.hpp"

namespace vecusim::bus {

std::optional<BitRange> corruptible_bits(const CanFrame& frame) {
  const std::vector<WireBit> w = wire_bits(frame);
  int last_arbitration = 0;
  int limit = static_cast<int>(w.size());
  for (int i = 0; i < static_cast<int>(w.size()); ++i) {
    const BitField f = w[i].field;
    if (f == BitField::rtr || f == BitField::rrs) last_arbitration = i;
    if (f == BitField::fixed_stuff || f == BitField::stuff_count || f == BitField::parity ||
        f == BitField::crc_delimiter) {
      limit = i;
      break;
    }
  }
  int first = last_arbitration + 1;
  // A stuff bit right after the arbitration field is left alone: whether its flip counts as
  // arbitration is what rule c's exception 2 is about.
  while (first < limit && w[first].field == BitField::stuff) ++first;
  const int last = limit - 1 - error_flag_bits;
  if (last < first) return std::nullopt;
  return BitRange{first, last};
}

namespace detail {
namespace {

constexpr bool recessive = true;
constexpr bool dominant = false;

// The first bit >= `from` at which a receiver that sees the wire (with bit `flip` inverted,
// -1 for none, and `flag_level` for the 6 bits from `flag_start`) has seen 6 equal bits in a
// row: its stuff error.
int stuff_error_bit(const std::vector<WireBit>& w, int flip, int flag_start, bool flag_level, int from) {
  auto level = [&](int i) {
    if (i >= flag_start && i < flag_start + error_flag_bits) return flag_level;
    return i == flip ? !w[i].level : w[i].level;
  };
  int run = 0;
  for (int i = 0; i < flag_start + error_flag_bits; ++i) {
    run = (i > 0 && level(i) == level(i - 1)) ? run + 1 : 1;
    if (i >= from && run >= error_flag_bits) return i;
  }
  throw Error(errc::model_failed,
              "error signalling: no stuff error within the error flag (bit " + std::to_string(flag_start) + ")");
}

void detect(NodeOutcome& node, ErrorKind kind, int bit) {
  node.detects = true;
  node.kind = kind;
  node.bit = bit;
}

void check_bit(const Disturbance& d, const std::vector<WireBit>& w) {
  if (d.bit < 0 || d.bit + error_flag_bits >= static_cast<int>(w.size()))
    throw Error(errc::bad_value, "error signalling: bit " + std::to_string(d.bit) + " outside the frame");
}

}  // namespace

void resolve(ErrorOutcome& out, const CanFrame& frame, const FrameBits& bits, std::uint32_t sender,
             std::span<const ErrorState> states, std::span<const std::uint8_t> present, const Disturbance& d,
             bool acknowledged) {
  const std::size_t n = states.size();
  out.nodes.assign(n, NodeOutcome{});
  out.error_frame = false;
  out.silent_error = false;
  out.bits = {};
  for (std::size_t i = 0; i < n; ++i) out.nodes[i].takes_part = present[i] != 0;
  auto receivers = [&](auto&& each) {
    for (std::uint32_t i = 0; i < n; ++i)
      if (i != sender && present[i]) each(i);
  };
  bool detected = false;
  switch (d.kind) {
    case Disturbance::Kind::bit_flip: {
      const std::vector<WireBit> w = wire_bits(frame);
      check_bit(d, w);
      detect(out.nodes[sender], ErrorKind::bit, d.bit);
      const bool flag = states[sender] == ErrorState::active ? dominant : recessive;
      const int q = stuff_error_bit(w, d.bit, d.bit + 1, flag, d.bit);
      receivers([&](std::uint32_t i) { detect(out.nodes[i], ErrorKind::stuff, q); });
      detected = true;
      break;
    }
    case Disturbance::Kind::stuff_error: {
      const std::uint32_t r = d.receiver.value;
      if (r >= n || r == sender || !present[r]) break;
      detect(out.nodes[r], ErrorKind::stuff, d.bit);
      if (states[r] != ErrorState::active) {
        out.silent_error = true;
        break;
      }
      const std::vector<WireBit> w = wire_bits(frame);
      check_bit(d, w);
      int j = d.bit + 1;
      while (w[j].level != recessive) ++j;  // the flag covers at most 5 of its dominant bits
      detect(out.nodes[sender], ErrorKind::bit, j);
      const int q = stuff_error_bit(w, -1, d.bit + 1, dominant, d.bit + 1);
      receivers([&](std::uint32_t i) {
        if (i != r) detect(out.nodes[i], ErrorKind::stuff, q);
      });
      detected = true;
      break;
    }
    case Disturbance::Kind::crc_error: {
      const std::uint32_t r = d.receiver.value;
      if (r >= n || r == sender || !present[r]) break;
      // It does not acknowledge: the frame is acknowledged only if another node does.
      bool other = false;
      receivers([&](std::uint32_t i) { other = other || i != r; });
      if (!other && !acknowledged) break;  // the ACK error below, which it sees as a form error
      detect(out.nodes[r], ErrorKind::crc, ack_delimiter_bit(bits));
      if (states[r] != ErrorState::active) {
        out.silent_error = true;
        break;
      }
      const int eof = end_of_frame_bit(bits);
      detect(out.nodes[sender], ErrorKind::form, eof);
      receivers([&](std::uint32_t i) {
        if (i != r) detect(out.nodes[i], ErrorKind::form, eof);
      });
      detected = true;
      break;
    }
    case Disturbance::Kind::none:
    case Disturbance::Kind::drop:
    case Disturbance::Kind::delay: break;
  }
  if (out.silent_error) return;
  if (!detected) {
    bool alone = !acknowledged;
    if (d.kind == Disturbance::Kind::crc_error && d.receiver.value < n && present[d.receiver.value]) {
      // The receiver with the CRC error was the only one to acknowledge.
      bool other = false;
      receivers([&](std::uint32_t i) { other = other || i != d.receiver.value; });
      alone = !other && !acknowledged;
    }
    if (!alone) return;
    detect(out.nodes[sender], ErrorKind::ack, ack_slot_bit(bits));
    receivers([&](std::uint32_t i) { detect(out.nodes[i], ErrorKind::form, ack_delimiter_bit(bits)); });
  }
  out.error_frame = true;

  // The first detection: the transmitter on a tie, else the lowest index.
  out.first_detector = sender;
  out.first_bit = out.nodes[sender].bit;
  for (std::uint32_t i = 0; i < n; ++i)
    if (out.nodes[i].detects && out.nodes[i].bit < out.first_bit) {
      out.first_bit = out.nodes[i].bit;
      out.first_detector = i;
    }
  out.kind = out.nodes[out.first_detector].kind;

  std::vector<ErrorSignaller> signallers;
  std::vector<std::uint32_t> who;
  for (std::uint32_t i = 0; i < n; ++i)
    if (out.nodes[i].detects) {
      signallers.push_back({out.nodes[i].bit - out.first_bit, states[i]});
      who.push_back(i);
    }
  out.bits = error_frame_bits(signallers, ErrorState::active);
  out.bits.suspend = 0;
  for (std::size_t k = 0; k < who.size(); ++k) {
    NodeOutcome& node = out.nodes[who[k]];
    node.view = node_error_flag(signallers, k);
    if (signallers[k].state != ErrorState::active) {
      const int start = signallers[k].detected_after + 1;
      for (const ErrorSignaller& s : signallers)
        if (s.state == ErrorState::active && s.detected_after + 1 <= node.view.flag_end &&
            s.detected_after + error_flag_bits >= start)
          node.dominant_in_flag = true;
    }
  }
}

}  // namespace detail
}  // namespace vecusim::bus
