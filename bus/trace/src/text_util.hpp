// Small text helpers shared by the text trace formats.
#pragma once

#include <cstdint>
#include <istream>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace vecusim::trace::detail {

/// Reads a line without its line end (LF or CRLF); false at the end of the stream.
bool read_line(std::istream& in, std::string& line);

/// Splits at runs of spaces and tabs.
std::vector<std::string_view> split_words(std::string_view text);

std::optional<std::uint32_t> parse_hex(std::string_view text) noexcept;
std::optional<std::uint64_t> parse_decimal(std::string_view text) noexcept;
std::optional<std::uint8_t> parse_hex_byte(std::string_view two_digits) noexcept;

/// "<seconds>.<fraction>" as exact nanoseconds (up to 9 decimals; more are dropped).
std::optional<std::int64_t> parse_seconds(std::string_view text) noexcept;

/// Nanoseconds as "<seconds>.<6 decimals>", rounded to the nearest microsecond; `width` pads on
/// the left.
std::string format_micros(std::int64_t nanoseconds, int width = 0);

/// A line as an error message quotes it: leading blanks dropped, at most 60 characters,
/// bytes outside printable ASCII as \xNN (a binary file read as text stays readable).
std::string excerpt(std::string_view line);

}  // namespace vecusim::trace::detail
