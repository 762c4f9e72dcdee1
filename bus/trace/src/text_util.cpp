#include "text_util.hpp"

#include <charconv>

#include <fmt/format.h>

namespace vecusim::trace::detail {

bool read_line(std::istream& in, std::string& line) {
  if (!std::getline(in, line)) return false;
  if (!line.empty() && line.back() == '\r') line.pop_back();
  return true;
}

std::vector<std::string_view> split_words(std::string_view text) {
  std::vector<std::string_view> words;
  std::size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && (text[i] == ' ' || text[i] == '\t')) ++i;
    const std::size_t start = i;
    while (i < text.size() && text[i] != ' ' && text[i] != '\t') ++i;
    if (i > start) words.push_back(text.substr(start, i - start));
  }
  return words;
}

std::optional<std::uint32_t> parse_hex(std::string_view text) noexcept {
  if (text.empty() || text.size() > 8) return std::nullopt;
  std::uint32_t v = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v, 16);
  if (ec != std::errc() || ptr != text.data() + text.size()) return std::nullopt;
  return v;
}

std::optional<std::uint64_t> parse_decimal(std::string_view text) noexcept {
  if (text.empty()) return std::nullopt;
  std::uint64_t v = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v, 10);
  if (ec != std::errc() || ptr != text.data() + text.size()) return std::nullopt;
  return v;
}

std::optional<std::uint8_t> parse_hex_byte(std::string_view two_digits) noexcept {
  if (two_digits.size() != 2) return std::nullopt;
  const auto v = parse_hex(two_digits);
  if (!v) return std::nullopt;
  return static_cast<std::uint8_t>(*v);
}

std::optional<std::int64_t> parse_seconds(std::string_view text) noexcept {
  bool negative = false;
  if (!text.empty() && text.front() == '-') {
    negative = true;
    text.remove_prefix(1);
  }
  const std::size_t dot = text.find('.');
  const std::string_view whole = text.substr(0, dot);
  std::string_view fraction = dot == std::string_view::npos ? std::string_view() : text.substr(dot + 1);
  const auto s = parse_decimal(whole);
  if (!s || *s > 9'000'000'000ull) return std::nullopt;
  if (dot != std::string_view::npos && fraction.empty()) return std::nullopt;
  std::int64_t ns = 0;
  std::int64_t scale = 100'000'000;
  for (const char c : fraction) {
    if (c < '0' || c > '9') return std::nullopt;
    ns += (c - '0') * scale;
    scale /= 10;
  }
  const std::int64_t total = static_cast<std::int64_t>(*s) * 1'000'000'000 + ns;
  return negative ? -total : total;
}

std::string format_micros(std::int64_t nanoseconds, int width) {
  const bool negative = nanoseconds < 0;
  const std::uint64_t magnitude =
      negative ? static_cast<std::uint64_t>(-(nanoseconds + 1)) + 1 : static_cast<std::uint64_t>(nanoseconds);
  const std::uint64_t micros = (magnitude + 500) / 1000;  // nearest microsecond
  const std::string text = fmt::format("{}{}.{:06}", negative ? "-" : "", micros / 1'000'000, micros % 1'000'000);
  if (static_cast<int>(text.size()) >= width) return text;
  return std::string(static_cast<std::size_t>(width) - text.size(), ' ') + text;
}

std::string excerpt(std::string_view line) {
  constexpr std::size_t max_chars = 60;
  while (!line.empty() && (line.front() == ' ' || line.front() == '\t')) line.remove_prefix(1);
  std::string out;
  std::size_t shown = 0;
  for (; shown < line.size() && out.size() < max_chars; ++shown) {
    const auto c = static_cast<unsigned char>(line[shown]);
    if (c >= 0x20 && c < 0x7F)
      out += static_cast<char>(c);
    else
      out += fmt::format("\\x{:02X}", c);
  }
  if (shown < line.size()) out += "...";
  return out;
}

}  // namespace vecusim::trace::detail
