// Recorded signals read back from a file: the sample times and one column of values per
// signal. What a comparison and a report work on, whichever file the run wrote.
#pragma once

#include <algorithm>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "vecusim/time.hpp"

namespace vecusim {

struct SignalTable {
  std::filesystem::path file;
  std::vector<std::string> names;            ///< the signals, without the time
  std::vector<std::string> units;            ///< one per name; "" where the file has none
  std::vector<TimePoint> time;               ///< one per row
  std::vector<std::vector<double>> columns;  ///< columns[signal][row]; NaN where invalid

  std::size_t row_count() const noexcept { return time.size(); }
  std::optional<std::size_t> column(std::string_view name) const {
    const auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end()) return std::nullopt;
    return static_cast<std::size_t>(it - names.begin());
  }
};

}  // namespace vecusim
