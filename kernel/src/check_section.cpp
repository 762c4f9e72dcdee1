#include "vecusim/check_section.hpp"

#include <algorithm>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "vecusim/error.hpp"
#include "vecusim/system.hpp"

namespace vecusim {

std::string_view to_string(Verdict verdict) noexcept {
  switch (verdict) {
    case Verdict::pass: return "pass";
    case Verdict::fail: return "fail";
    case Verdict::error: return "error";
  }
  return "error";
}

// ---- SampledCheck -----------------------------------------------------------------------

std::optional<TimePoint> SampledCheck::run_end() const {
  if (system_ == nullptr) return std::nullopt;  // never started
  return system_->kernel().now();
}

// ---- CheckRecord ------------------------------------------------------------------------

void CheckRecord::violated(TimePoint t, std::string_view what) {
  if (violations_ == 0) first_ = fmt::format("at {} s: {}", format_seconds(t), what);
  if (times_.size() < max_recorded_violations) times_.push_back(t);
  ++violations_;
}

void CheckRecord::error(std::string why) {
  if (!error_) error_ = std::move(why);
}

Verdict CheckRecord::verdict() const noexcept {
  if (error_) return Verdict::error;
  return violations_ > 0 ? Verdict::fail : Verdict::pass;
}

std::string CheckRecord::message() const {
  std::string text;
  if (error_) {
    text = *error_;
  } else if (violations_ > 0) {
    text = first_;
    if (violations_ > 1) text += fmt::format(" ({} violations)", violations_);
  }
  if (!measured_.empty()) text += text.empty() ? measured_ : fmt::format("; {}", measured_);
  return text;
}

// ---- CheckReport ------------------------------------------------------------------------

CheckRecord& CheckReport::add(std::string name, std::string kind) {
  return records_.emplace_back(std::move(name), std::move(kind));
}

Verdict CheckReport::verdict() const noexcept {
  Verdict worst = Verdict::pass;
  for (const CheckRecord& r : records_) worst = std::max(worst, r.verdict());
  return worst;
}

void CheckReport::report(nlohmann::json& summary) const {
  nlohmann::json checks = nlohmann::json::array();
  for (const CheckRecord& r : records_) {
    nlohmann::json times = nlohmann::json::array();
    for (TimePoint t : r.violation_times()) times.push_back(to_seconds(t));
    const auto first = r.first_violation();
    checks.push_back({{"name", r.name()},
                      {"kind", r.kind()},
                      {"verdict", to_string(r.verdict())},
                      {"message", r.message()},
                      {"violations", r.violations()},
                      {"first_violation_s", first ? nlohmann::json(to_seconds(*first)) : nlohmann::json(nullptr)},
                      {"violation_times_s", std::move(times)},
                      {"reads", r.reads()}});
  }
  summary["checks"] = std::move(checks);
  summary["verdict"] = to_string(verdict());
}

std::string CheckReport::summary_text() const {
  if (records_.empty()) return {};
  std::size_t passed = 0;
  for (const CheckRecord& r : records_) passed += r.verdict() == Verdict::pass ? 1 : 0;
  std::string out = fmt::format("checks: {} of {} pass, verdict {}\n", passed, records_.size(), to_string(verdict()));
  std::size_t width = 4;
  for (const CheckRecord& r : records_) width = std::max(width, r.name().size());
  width = std::min<std::size_t>(width, 48);
  for (const CheckRecord& r : records_)
    out += fmt::format("  {:<5} {:<{}}  {}\n", to_string(r.verdict()), r.name(), width, r.message());
  return out;
}

// ---- CheckSection -----------------------------------------------------------------------

void CheckSection::begin(BuildContext& ctx) {
  KindSection::begin(ctx);
  report_ = nullptr;
}

void CheckSection::build(const ConfigTable& entry, BuildContext& ctx) {
  const std::string name = read_name(entry);
  std::string kind;
  const CheckBuilder& builder = read_kind(entry, kind);
  const TimeWindow window = read_window(entry);
  CheckRecord& record = report_of(report_, entry, ctx).add(name, kind);
  builder(CheckEntry{entry, name, kind, window, record}, ctx);
  entry.finish();
}

}  // namespace vecusim
