// The stuffing rule per byte as a map from every state to the state after the byte and
// the stuff bits inserted among its bits, for counting with byte shuffles (SSSE3 pshufb).
// Internal to the bus library; x86-64 only.
//
// Why maps: the byte-table walk (stuff_table.hpp) is a chain of dependent lookups as long
// as the region, 12 for an 8-byte standard frame, each waiting for the one before. The map
// of two bytes in a row is the composition of their maps, one shuffle for the states and
// one shuffle and one add for the counts, and composition is associative: the region's map
// is a tree of compositions, log2(bytes) deep, over lookups that are independent of each
// other. Only the lead state is then looked up in the result.
#pragma once

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define VECUSIM_STUFF_MAPS 1

#include <tmmintrin.h>

#include <array>
#include <cstdint>

#include "stuff_table.hpp"

// The functions are compiled for SSSE3 on their own, whatever the build's target: the
// caller checks the processor before it calls them.
#define VECUSIM_SSSE3 __attribute__((target("ssse3")))

namespace vecusim::bus::detail {

/// Lane s (a state, 0..8; lanes 9..15 unused): the state after the byte, and the stuff
/// bits among its bits, when the byte is sent in state s.
struct alignas(16) StuffByteMap {
  std::uint8_t next[16];
  std::uint8_t count[16];
};

inline constexpr auto stuff_byte_maps = [] {
  std::array<StuffByteMap, 256> maps{};
  for (std::uint32_t b = 0; b < 256; ++b)
    for (int s = 0; s < stuff_states; ++s) {
      const std::uint32_t e = stuff_entry(static_cast<std::uint8_t>(s), b, 8);
      maps[b].next[s] = static_cast<std::uint8_t>((e & stuff_state_mask) >> 8);
      maps[b].count[s] = static_cast<std::uint8_t>(e >> stuff_count_shift);
    }
  return maps;
}();

struct StuffMap {
  __m128i next;
  __m128i count;  // at most 2 per byte: a byte adds up to 28 for the longest region
};

VECUSIM_SSSE3 inline StuffMap stuff_map_of(std::uint8_t byte) noexcept {
  const StuffByteMap& m = stuff_byte_maps[byte];
  return {_mm_load_si128(reinterpret_cast<const __m128i*>(m.next)),
          _mm_load_si128(reinterpret_cast<const __m128i*>(m.count))};
}

/// `first`, then `second`.
VECUSIM_SSSE3 inline StuffMap then(const StuffMap& first, const StuffMap& second) noexcept {
  return {_mm_shuffle_epi8(second.next, first.next),
          _mm_add_epi8(first.count, _mm_shuffle_epi8(second.count, first.next))};
}

/// The map of bytes[Begin, End).
template <int Begin, int End>
VECUSIM_SSSE3 inline StuffMap stuff_map_of(const std::uint8_t* bytes) noexcept {
  static_assert(End > Begin);
  if constexpr (End - Begin == 1) {
    return stuff_map_of(bytes[Begin]);
  } else {
    constexpr int middle = Begin + (End - Begin) / 2;
    return then(stuff_map_of<Begin, middle>(bytes), stuff_map_of<middle, End>(bytes));
  }
}

/// What stuff_walk<N>() gives, by maps, for the region of a classical frame: its last two
/// bytes hold the CRC, which is known last, so they join the tree at its root.
template <int N>
VECUSIM_SSSE3 inline int stuff_map_walk(std::uint32_t lead_entry, const std::uint8_t* bytes) noexcept {
  static_assert(N >= 4);
  const StuffMap m = then(stuff_map_of<0, N - 2>(bytes), stuff_map_of<N - 2, N>(bytes));
  const int lead_state = static_cast<int>((lead_entry & stuff_state_mask) >> 8);
  const __m128i count = _mm_shuffle_epi8(m.count, _mm_cvtsi32_si128(lead_state));
  return static_cast<int>(lead_entry >> stuff_count_shift) + (_mm_cvtsi128_si32(count) & 0xFF);
}

}  // namespace vecusim::bus::detail

#endif
