// How often something of a scenario's own acted in a run, and when: a fault that fired, a
// stimulus that was applied. Its implementation tells it; summary.json and the summary
// table of `vecusim run` show it (name, kind, target, count, first and last time).
#pragma once

#include <cstdint>
#include <deque>
#include <string>
#include <string_view>

#include <nlohmann/json_fwd.hpp>

#include "vecusim/time.hpp"

namespace vecusim {

class ActivityRecord {
 public:
  ActivityRecord(std::string name, std::string kind, std::string target)
      : name_(std::move(name)), kind_(std::move(kind)), target_(std::move(target)) {}

  const std::string& name() const noexcept { return name_; }
  const std::string& kind() const noexcept { return kind_; }
  /// What it acts on, in words ("bus chassis, id 0x101").
  const std::string& target() const noexcept { return target_; }
  /// For the kind's builder, which finds out what the entry selects after the record is made.
  void set_target(std::string target) { target_ = std::move(target); }

  std::uint64_t count() const noexcept { return count_; }
  TimePoint first() const noexcept { return first_; }
  TimePoint last() const noexcept { return last_; }

 protected:
  void note(TimePoint t) noexcept {
    if (count_ == 0) first_ = t;
    last_ = t;
    ++count_;
  }

 private:
  std::string name_, kind_, target_;
  std::uint64_t count_ = 0;
  TimePoint first_{}, last_{};
};

/// {"kind", "target", <count_key>, "first_s", "last_s"}; the times null when it never acted.
nlohmann::json to_json(const ActivityRecord& record, std::string_view count_key);

std::string activity_table_header(std::string_view title, std::size_t size, std::string_view count_header);
std::string activity_table_row(const ActivityRecord& record);

/// The lines of the summary table: "<title>: N", a header with `count_header`, a row each;
/// nothing when there are no records.
template <class Record>
std::string activity_table(std::string_view title, std::string_view count_header, const std::deque<Record>& records) {
  if (records.empty()) return {};
  std::string out = activity_table_header(title, records.size(), count_header);
  for (const ActivityRecord& r : records) out += activity_table_row(r);
  return out;
}

}  // namespace vecusim
