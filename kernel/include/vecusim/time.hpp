// Simulated time: signed 64-bit integer nanoseconds, never a floating-point number.
//
// `Duration` and `TimePoint` are std::chrono types on a clock of their own, `SimClock`,
// whose now() is deleted: wall-clock time cannot be mixed in by accident, and every
// chrono facility (arithmetic, comparisons, literals, duration_cast) works as usual.
// The range at nanosecond resolution is about +-292 years of simulated time.
//
// Text form, used in scenarios and printed back by format(): a decimal number and a
// unit, "100ns", "250us", "10ms", "1.5s", "2min", "1h". Parsing is exact: "0.1s" is
// 100'000'000 ns, computed with integers only. Conversions to and from double exist for
// the edges (plots, FMI) and are named so that their loss is visible.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>
#include <string_view>

namespace vecusim {

struct SimClock {
  using rep = std::int64_t;
  using period = std::nano;
  using duration = std::chrono::duration<rep, period>;
  using time_point = std::chrono::time_point<SimClock>;
  static constexpr bool is_steady = true;
  static time_point now() = delete;  // simulated time comes from the kernel only
};

using Duration = SimClock::duration;
using TimePoint = SimClock::time_point;

using std::chrono_literals::operator""ns;
using std::chrono_literals::operator""us;
using std::chrono_literals::operator""ms;
using std::chrono_literals::operator""s;
using std::chrono_literals::operator""min;
using std::chrono_literals::operator""h;

/// The start of every simulation.
inline constexpr TimePoint time_zero{};

/// A span of simulated time: from `from` (included) to `until` (excluded). When a fault
/// is active, where a check looks.
struct TimeWindow {
  TimePoint from{};
  TimePoint until = TimePoint::max();
  constexpr bool contains(TimePoint t) const noexcept { return t >= from && t < until; }
};

/// Parses "<decimal><unit>" with unit ns, us, ms, s, min or h, and an optional sign.
/// Throws vecusim::Error (errc::bad_value) for an unknown or missing unit, a malformed
/// number, digits below one nanosecond ("1.5ns") and values outside the int64 range.
/// Blanks around the value are ignored (" 10ms " is 10 ms).
Duration parse_duration(std::string_view text);

/// Prints a duration so that parse_duration() gives it back exactly: whole minutes as
/// "2min", otherwise the largest of s, ms, us, ns that is not larger than the value,
/// with as many decimals as needed ("1.5s", "250us", "0s").
std::string format(Duration d);
std::string format(TimePoint t);

/// Seconds as an exact decimal string with up to nine decimals ("0.001", "12", "-1.5"),
/// for CSV columns that must not lose precision.
std::string format_seconds(Duration d);
inline std::string format_seconds(TimePoint t) { return format_seconds(t.time_since_epoch()); }

/// Lossy conversion to seconds, for plots, FMI and physical models. The nearest double to
/// the exact value (a division: 1e-9 is not a double, so a product would be off in the last
/// bit, and 60 s would print as 60.00000000000001).
constexpr double to_seconds(Duration d) noexcept { return static_cast<double>(d.count()) / 1e9; }
constexpr double to_seconds(TimePoint t) noexcept { return to_seconds(t.time_since_epoch()); }

/// Rounds seconds to the nearest nanosecond. Throws vecusim::Error (errc::bad_value) for a
/// non-finite value or one outside the range.
Duration from_seconds(double seconds);

}  // namespace vecusim
