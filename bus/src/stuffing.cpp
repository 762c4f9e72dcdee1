#include <array>

#include "bit_buffer.hpp"
#include "stuff_table.hpp"

namespace vecusim::bus::detail {
namespace {

// Per (state, byte): stuff bits inside the byte (0..2) in bits 0-1, the state after it in
// bits 2-5, and in bit 6 whether the byte's last bit was followed by a stuff bit.
constexpr std::array<std::array<std::uint8_t, 256>, stuff_states> make_byte_table() {
  std::array<std::array<std::uint8_t, 256>, stuff_states> table{};
  for (int s = 0; s < stuff_states; ++s)
    for (int b = 0; b < 256; ++b) {
      std::uint8_t code = static_cast<std::uint8_t>(s);
      int count = 0;
      bool stuffed = false;
      for (int i = 7; i >= 0; --i) {
        code = stuff_step(code, ((b >> i) & 1) != 0, stuffed);
        count += stuffed ? 1 : 0;
      }
      table[s][b] = static_cast<std::uint8_t>(count | (code << 2) | (stuffed ? 0x40 : 0));
    }
  return table;
}

constexpr auto byte_table = make_byte_table();

}  // namespace

StuffCount count_stuff_bits(const BitBuffer& bits, int begin, int end, StuffState state) noexcept {
  StuffCount out;
  std::uint8_t code = state.code;
  int i = begin;
  std::uint8_t entry = 0;
  for (; i + 8 <= end; i += 8) {
    entry = byte_table[code][bits.byte_at(i)];
    out.stuff_bits += entry & 3;
    code = static_cast<std::uint8_t>((entry >> 2) & 0x0F);
  }
  bool stuffed = (entry & 0x40) != 0;
  for (; i < end; ++i) {
    code = stuff_step(code, bits.bit(i), stuffed);
    out.stuff_bits += stuffed ? 1 : 0;
  }
  out.stuffed_after_last = end > begin && stuffed;
  out.state.code = code;
  return out;
}

}  // namespace vecusim::bus::detail
