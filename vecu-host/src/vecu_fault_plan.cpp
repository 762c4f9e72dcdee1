#include "vecu_fault_plan.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "vecusim/vecu/vecu_component.hpp"

namespace vecusim::vecu {
namespace {

// factor x drawn, to the nearest nanosecond; capped far beyond any run (about 146 years),
// so that no factor overflows the clock.
Duration scaled(Duration drawn, double factor) {
  constexpr double cap = 4.6e18;
  const double ns = std::min(std::round(static_cast<double>(drawn.count()) * factor), cap);
  return Duration{static_cast<std::int64_t>(ns)};
}

}  // namespace

void VecuFaultPlan::add_change(TimePoint at, Kind kind, std::size_t index) {
  // After every change at the same time: simultaneous faults act in the order of their entries.
  const auto later =
      std::upper_bound(changes_.begin(), changes_.end(), at, [](TimePoint t, const Change& c) { return t < c.at; });
  changes_.insert(later, {at, kind, index});
}

void VecuFaultPlan::add_crash(TimePoint at, FaultRecord& record) {
  crashes_.push_back({at, &record});
  add_change(at, Kind::crash, crashes_.size() - 1);
}

void VecuFaultPlan::add_freeze(FaultWindow window, FaultRecord& record) {
  freezes_.push_back({window, &record});
  add_change(window.from, Kind::freeze_begins, freezes_.size() - 1);
  // The end wakes the OS: tasks that were ready and the job the freeze held go on then.
  if (window.until != TimePoint::max()) add_change(window.until, Kind::freeze_ends, freezes_.size() - 1);
}

void VecuFaultPlan::add_reset(TimePoint at, std::optional<PluginLibrary> library, FaultRecord& record) {
  resets_.push_back({at, std::move(library), &record});
  add_change(at, Kind::reset, resets_.size() - 1);
}

void VecuFaultPlan::add_overrun(std::uint32_t task, FaultWindow window, double factor, FaultRecord& record) {
  overruns_.push_back({task, window, factor, &record});
}

std::optional<TimePoint> VecuFaultPlan::next_change() const {
  if (next_ == changes_.size()) return std::nullopt;
  return changes_[next_].at;
}

void VecuFaultPlan::change(TimePoint t) {
  for (; next_ < changes_.size() && changes_[next_].at <= t; ++next_) {
    const Change& c = changes_[next_];
    switch (c.kind) {
      case Kind::crash: {
        if (crashed_) break;  // dead already: nothing left to stop
        const Crash& crash = crashes_[c.index];
        vecu_->stop_code();
        crashed_ = true;
        if (!crashed_at_) {
          crashed_at_ = t;
          crashed_by_ = crash.record->name();
        }
        crash.record->fired(t);
        break;
      }
      case Kind::freeze_begins: scheduler_->freeze(t, freezes_[c.index].window.until); break;
      case Kind::freeze_ends: break;  // the wake-up was all
      case Kind::reset: {
        Reset& reset = resets_[c.index];
        vecu_->recreate(std::move(reset.library));
        reset.library.reset();
        crashed_ = false;
        reset_times_.push_back(t);
        reset.record->fired(t);
        break;
      }
    }
  }
}

void VecuFaultPlan::lost(std::uint32_t /*task*/, TimePoint t) {
  for (const Freeze& f : freezes_)
    if (f.window.contains(t)) f.record->fired(t);
}

Duration VecuFaultPlan::stretch(std::uint32_t task, TimePoint t, Duration drawn) {
  for (const Overrun& o : overruns_) {
    if (o.task != task || !o.window.contains(t)) continue;
    drawn = scaled(drawn, o.factor);
    o.record->fired(t);
  }
  return drawn;
}

void VecuFaultPlan::report(nlohmann::json& vecu) const {
  if (crashed_at_) vecu["crashed_at_s"] = to_seconds(*crashed_at_);
  if (!reset_times_.empty()) {
    nlohmann::json times = nlohmann::json::array();
    for (TimePoint t : reset_times_) times.push_back(to_seconds(t));
    vecu["reset_times_s"] = times;
  }
}

std::string VecuFaultPlan::summary_text(std::string_view indent) const {
  std::string text;
  if (crashed_at_)
    text += fmt::format("{}crashed at t={} (fault '{}'): its tasks stopped{}\n", indent, format(*crashed_at_),
                        crashed_by_, crashed_ ? "" : ", until a reset");
  for (TimePoint t : reset_times_) text += fmt::format("{}reset at t={}\n", indent, format(t));
  return text;
}

}  // namespace vecusim::vecu
