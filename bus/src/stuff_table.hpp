// The stuffing rule as a state machine (stuff_step: one bit; the CAN FD count in
// stuffing.cpp builds its own byte table from it) and as a table that takes a whole byte
// per step, for counting the stuff bits of a classical frame in one pass without branches.
// Internal to the bus library.
//
// Why a byte table: a frame's stuffed region is at most 118 bits, so the count is at most
// 15 table steps, each a load and two ALU operations, with no data-dependent branch (a
// walk over runs of equal bits costs a branch per run, and runs are what frame contents
// differ in).
#pragma once

#include <array>
#include <cstdint>

namespace vecusim::bus::detail {

// State between bits: 0 = nothing sent yet; otherwise 1 + 4 * level + (run - 1) for a run
// of 1..4 equal bits (stuff bits included) at `level`. A fifth equal bit is followed by a
// stuff bit at once, which starts a run of 1 at the other level.
inline constexpr int stuff_states = 9;

constexpr std::uint8_t stuff_step(std::uint8_t state, bool bit, bool& stuffed) noexcept {
  stuffed = false;
  const auto fresh = static_cast<std::uint8_t>(1 + (bit ? 4 : 0));  // a run of 1 at this level
  if (state == 0) return fresh;
  const bool level = state >= 5;
  const int run = (state - 1) % 4 + 1;
  if (level != bit) return fresh;
  if (run + 1 == 5) {
    stuffed = true;
    return static_cast<std::uint8_t>(1 + (bit ? 0 : 4));  // the stuff bit starts a run of 1
  }
  return static_cast<std::uint8_t>(state + 1);
}

// An entry: the state after the bits times 256 in bits 0..15 (where its row of the byte
// table starts, so the next index is (entry & 0xFFFF) | byte, one zero-extending move and
// an OR), the stuff bits inserted among them (stuff bits after the last one included) in
// bits 16..31. Entries of a walk are summed as they are: the counts add up in the high
// half, and the states (at most 8 * 256 per step, 15 steps) never carry into it.
inline constexpr std::uint32_t stuff_state_mask = 0xFFFF;
inline constexpr int stuff_count_shift = 16;

constexpr std::uint32_t stuff_entry(std::uint8_t state, std::uint32_t bits, int count) noexcept {
  std::uint32_t stuff = 0;
  bool stuffed = false;
  for (int i = count - 1; i >= 0; --i) {
    state = stuff_step(state, ((bits >> i) & 1u) != 0, stuffed);
    stuff += stuffed ? 1 : 0;
  }
  return (stuff << stuff_count_shift) | (std::uint32_t{state} << 8);
}

/// Row `state`, column `byte`: the 8 bits of `byte`, MSB first, sent in `state`.
inline constexpr auto stuff_byte_table = [] {
  std::array<std::uint32_t, stuff_states * 256> t{};
  for (int s = 0; s < stuff_states; ++s)
    for (std::uint32_t b = 0; b < 256; ++b)
      t[static_cast<std::size_t>(s) * 256 + b] = stuff_entry(static_cast<std::uint8_t>(s), b, 8);
  return t;
}();

/// The first `Bits` bits of a stream (from the start state), indexed by their value.
template <int Bits>
inline constexpr auto stuff_lead_table = [] {
  std::array<std::uint32_t, (1u << Bits)> t{};
  for (std::uint32_t v = 0; v < t.size(); ++v) t[v] = stuff_entry(0, v, Bits);
  return t;
}();

/// The stuff bits of a stream: its lead entry, then `N` whole bytes.
template <int N>
inline int stuff_walk(std::uint32_t lead_entry, const std::uint8_t* bytes) noexcept {
  std::uint32_t entry = lead_entry;
  std::uint32_t sum = lead_entry;
  for (int k = 0; k < N; ++k) {
    entry = stuff_byte_table[(entry & stuff_state_mask) | bytes[k]];
    sum += entry;
  }
  return static_cast<int>(sum >> stuff_count_shift);
}

}  // namespace vecusim::bus::detail
