// The text of the numeric fields of result files (signals.csv, can_frames.csv), appended to
// a buffer without allocating and without parsing a format string: these files get a row
// every macro step or every frame, and the text of their numbers is most of their cost.
#pragma once

#include <cstdint>

#include <fmt/compile.h>
#include <fmt/format.h>

#include "vecusim/time.hpp"

namespace vecusim {

/// format_seconds(d): exact decimal seconds, trailing zeros trimmed ("0.001", "12", "-1.5").
void append_seconds(fmt::memory_buffer& out, Duration d);

/// fmt::format("{}", value): the shortest text that reads back as the same double.
inline void append_number(fmt::memory_buffer& out, double value) {
  fmt::format_to(fmt::appender(out), FMT_COMPILE("{}"), value);
}

/// fmt::format("{}", value).
inline void append_number(fmt::memory_buffer& out, std::int64_t value) {
  fmt::format_to(fmt::appender(out), FMT_COMPILE("{}"), value);
}
inline void append_number(fmt::memory_buffer& out, std::uint64_t value) {
  fmt::format_to(fmt::appender(out), FMT_COMPILE("{}"), value);
}

}  // namespace vecusim
