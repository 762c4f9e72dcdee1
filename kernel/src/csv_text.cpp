// The numbers of result files as text. A double takes the digits of fmt's shortest
// representation (Dragonbox, the algorithm behind fmt's "{}") and is laid out here the way
// fmt's "{}" lays them out: fmt's general writer, which handles every format specification,
// locale-aware digit grouping included, costs several times as much as the digits do, and
// signals.csv has a double in nearly every field.
#include "vecusim/csv_text.hpp"

#include <array>
#include <bit>
#include <cmath>
#include <cstring>

namespace vecusim {
namespace {

// "00" to "99": two digits per division.
constexpr std::array<char, 200> digit_pairs = [] {
  std::array<char, 200> pairs{};
  for (int i = 0; i < 100; ++i) {
    pairs[static_cast<std::size_t>(2 * i)] = static_cast<char>('0' + i / 10);
    pairs[static_cast<std::size_t>(2 * i + 1)] = static_cast<char>('0' + i % 10);
  }
  return pairs;
}();

// The last `count` decimal digits of `v` at `out`, with leading zeros; returns the end.
char* write_digits(char* out, std::uint64_t v, int count) noexcept {
  char* const end = out + count;
  char* p = end;
  for (; count >= 2; count -= 2) {
    p -= 2;
    std::memcpy(p, &digit_pairs[2 * (v % 100)], 2);
    v /= 100;
  }
  if (count == 1) *--p = static_cast<char>('0' + v % 10);
  return end;
}

int digit_count(std::uint64_t v) noexcept {
  // powers[k] = 10^k, except powers[0]: 0 has one digit, like every v below 8.
  static constexpr auto powers = [] {
    std::array<std::uint64_t, 20> p{};
    p[1] = 10;
    for (std::size_t k = 2; k < p.size(); ++k) p[k] = p[k - 1] * 10;
    return p;
  }();
  // log10(2) ~ 1233 / 4096: the count from the bit width, one too high at most.
  const int guess = (static_cast<int>(std::bit_width(v | 1)) * 1233) >> 12;
  return guess + 1 - (v < powers[static_cast<std::size_t>(guess)] ? 1 : 0);
}

// The decimal digits of `v` at `out`; returns the end.
char* write_digits(char* out, std::uint64_t v) noexcept {
  return write_digits(out, v, digit_count(v));
}

}  // namespace

char* write_number(char* out, double value) noexcept {
  // "inf", "-inf", "nan": rare, fmt's own path.
  if (!std::isfinite(value)) return fmt::format_to(out, FMT_COMPILE("{}"), value);
  // The longest texts: a sign, "0.000" and 17 digits (23), or a sign, 17 digits with a
  // point and "e-308" (24); the longest integer in fixed notation has 16 digits.
  char* p = out;
  if (std::signbit(value)) {
    *p++ = '-';
    value = -value;
  }
  // value = significand * 10^exponent, the significand without trailing zeros.
  const auto decimal = fmt::detail::dragonbox::to_decimal(value);
  char digits[20];
  const int size = static_cast<int>(write_digits(digits, decimal.significand) - digits);
  const int exponent = decimal.exponent;
  const int leading = exponent + size - 1;  // the power of ten of the first digit
  if (leading < -4 || leading >= 16) {
    // d[.ddd]e±XX, at least two exponent digits (1e-05, 1.5e+16, 5e-324).
    *p++ = digits[0];
    if (size > 1) {
      *p++ = '.';
      std::memcpy(p, digits + 1, static_cast<std::size_t>(size - 1));
      p += size - 1;
    }
    *p++ = 'e';
    *p++ = leading < 0 ? '-' : '+';
    const int magnitude = leading < 0 ? -leading : leading;
    if (magnitude >= 100) *p++ = static_cast<char>('0' + magnitude / 100);
    *p++ = static_cast<char>('0' + magnitude / 10 % 10);
    *p++ = static_cast<char>('0' + magnitude % 10);
  } else if (exponent >= 0) {
    // An integer: the digits and the zeros the exponent stands for, no point (100000).
    std::memcpy(p, digits, static_cast<std::size_t>(size));
    p += size;
    std::memset(p, '0', static_cast<std::size_t>(exponent));
    p += exponent;
  } else if (leading >= 0) {
    // A point among the digits (12.34).
    const int whole = leading + 1;
    std::memcpy(p, digits, static_cast<std::size_t>(whole));
    p += whole;
    *p++ = '.';
    std::memcpy(p, digits + whole, static_cast<std::size_t>(size - whole));
    p += size - whole;
  } else {
    // Below 1: "0.", zeros, the digits (0.001234).
    *p++ = '0';
    *p++ = '.';
    std::memset(p, '0', static_cast<std::size_t>(-leading - 1));
    p += -leading - 1;
    std::memcpy(p, digits, static_cast<std::size_t>(size));
    p += size;
  }
  return p;
}

char* write_seconds(char* out, Duration d) noexcept {
  const std::int64_t ns = d.count();
  const std::uint64_t magnitude = ns < 0 ? 0 - static_cast<std::uint64_t>(ns) : static_cast<std::uint64_t>(ns);
  // At most 21 characters: a sign, 10 digits of whole seconds (2^63 ns), a point, 9 decimals.
  char* p = out;
  if (ns < 0) *p++ = '-';
  p = write_digits(p, magnitude / 1'000'000'000);
  std::uint64_t rest = magnitude % 1'000'000'000;
  if (rest != 0) {
    // The decimals without trailing zeros; simulated times are mostly whole milli- or
    // microseconds, so those are tried first.
    int count = 9;
    if (rest % 1'000'000 == 0) {
      rest /= 1'000'000;
      count = 3;
    } else if (rest % 1'000 == 0) {
      rest /= 1'000;
      count = 6;
    }
    while (rest % 10 == 0) {
      rest /= 10;
      --count;
    }
    *p++ = '.';
    p = write_digits(p, rest, count);
  }
  return p;
}

}  // namespace vecusim
