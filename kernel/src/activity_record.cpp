#include "vecusim/activity_record.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

namespace vecusim {

nlohmann::json to_json(const ActivityRecord& r, std::string_view count_key) {
  const bool acted = r.count() > 0;
  return {{"kind", r.kind()},
          {"target", r.target()},
          {std::string(count_key), r.count()},
          {"first_s", acted ? nlohmann::json(to_seconds(r.first())) : nlohmann::json(nullptr)},
          {"last_s", acted ? nlohmann::json(to_seconds(r.last())) : nlohmann::json(nullptr)}};
}

std::string activity_table_header(std::string_view title, std::size_t size, std::string_view count_header) {
  return fmt::format("{}: {}\n  {:<20} {:<16} {:>9} {:>12} {:>12}  {}\n", title, size, "name", "kind", count_header,
                     "first", "last", "target");
}

std::string activity_table_row(const ActivityRecord& r) {
  const bool acted = r.count() > 0;
  return fmt::format("  {:<20} {:<16} {:>9} {:>12} {:>12}  {}\n", r.name(), r.kind(), r.count(),
                     acted ? format(r.first()) : "-", acted ? format(r.last()) : "-", r.target());
}

}  // namespace vecusim
