// The text of the numeric fields of result files (signals.csv, can_frames.csv), written
// without allocating and without parsing a format string: these files get a row every
// macro step or every frame, and the text of their numbers is most of their cost.
//
// The write_ functions put the text at `out` (at most max_number_text characters, no
// terminating zero) and return the end, like std::to_chars; a row of a file is written
// into room reserved once, not appended field by field. The append_ functions add the
// same text to a buffer.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include <fmt/compile.h>
#include <fmt/format.h>

#include "vecusim/time.hpp"

namespace vecusim {

/// A text field as RFC 4180 writes it: as it is, or in double quotes (a quote doubled)
/// when it holds a comma, a quote or a line break. For names in headers and rows: a
/// signal "x[1,2]" of an imported FMU stays one column.
std::string csv_field(std::string_view text);

/// The longest text of a write_ function: a double such as "-2.2250738585072014e-308".
inline constexpr std::size_t max_number_text = 24;

/// format_seconds(d): exact decimal seconds, trailing zeros trimmed ("0.001", "12", "-1.5").
char* write_seconds(char* out, Duration d) noexcept;

/// fmt::format("{}", value): the shortest text that reads back as the same double.
char* write_number(char* out, double value) noexcept;

/// fmt::format("{}", value).
char* write_number(char* out, std::int64_t value) noexcept;
char* write_number(char* out, std::uint64_t value) noexcept;
/// fmt::format("{:X}", value): upper-case hex digits without leading zeros.
char* write_hex(char* out, std::uint64_t value) noexcept;

inline void append_seconds(fmt::memory_buffer& out, Duration d) {
  char text[max_number_text];
  out.append(text, write_seconds(text, d));
}

template <class Number>
void append_number(fmt::memory_buffer& out, Number value) {
  char text[max_number_text];
  out.append(text, write_number(text, value));
}

}  // namespace vecusim
