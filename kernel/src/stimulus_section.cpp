#include "vecusim/stimulus_section.hpp"

#include <algorithm>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "vecusim/error.hpp"
#include "vecusim/system.hpp"

namespace vecusim {

// ---- StimulusReport ---------------------------------------------------------------------

StimulusRecord& StimulusReport::add(std::string name, std::string kind, std::string target) {
  return records_.emplace_back(std::move(name), std::move(kind), std::move(target));
}

void StimulusReport::install(StimulusRecord& record, std::unique_ptr<Stimulus> stimulus) {
  installed_.push_back({&record, std::move(stimulus), std::nullopt});
}

bool StimulusReport::installed(const StimulusRecord& record) const noexcept {
  return std::any_of(installed_.begin(), installed_.end(), [&](const Installed& i) { return i.record == &record; });
}

void StimulusReport::watch(StimulusRecord& record, Expression condition, bool repeat) {
  const auto it =
      std::find_if(installed_.begin(), installed_.end(), [&](const Installed& i) { return i.record == &record; });
  if (it == installed_.end())
    throw Error(errc::model_failed, fmt::format("stimulus '{}' has nothing installed to trigger", record.name()));
  it->watched.emplace(Watched{std::move(condition), repeat});
}

void StimulusReport::write_unconnected(SignalId input, std::unique_ptr<ConnectionFilter> filter) {
  auto same =
      std::find_if(unconnected_.begin(), unconnected_.end(), [&](const Unconnected& u) { return u.input == input; });
  if (same == unconnected_.end()) same = unconnected_.insert(unconnected_.end(), Unconnected{input, {}});
  same->chain.push_back(std::move(filter));
}

// System::initialize() schedules its first commit after every component's initialize(): an
// event scheduled here for the start, in the commit phase, goes before it (the kernel's seq),
// and so does each one that event schedules for the next step, before the system's commit
// schedules its own. That puts before_commit() before every commit and, through one more
// event, after_commit() after every commit.
void StimulusReport::initialize(ComponentContext& ctx) {
  ctx_ = &ctx;
  for (Installed& i : installed_) i.stimulus->start(ctx);
  if (!unconnected_.empty()) ctx.schedule_at<&StimulusReport::before_commit>(ctx.now(), Phase::commit, this);
  if (std::any_of(installed_.begin(), installed_.end(), [](const Installed& i) { return i.watched.has_value(); }))
    ctx.schedule_at<&StimulusReport::start_watching>(ctx.now(), Phase::commit, this);
}

void StimulusReport::before_commit() {
  const TimePoint now = ctx_->now();
  SignalStore& signals = ctx_->signals();
  for (const Unconnected& u : unconnected_) {
    std::uint64_t bits = signals.info(u.input).initial;
    for (const auto& filter : u.chain) bits = filter->deliver(bits);
    signals.write_bits(u.input, bits);
  }
  ctx_->schedule_at<&StimulusReport::before_commit>(now + ctx_->macro_step(), Phase::commit, this);
}

void StimulusReport::start_watching() {
  // Scheduled now, from before the system's commit: after it.
  ctx_->schedule_at<&StimulusReport::after_commit>(ctx_->now(), Phase::commit, this);
}

void StimulusReport::after_commit() {
  const TimePoint now = ctx_->now();
  const TimePoint next = now + ctx_->macro_step();
  for (Installed& i : installed_) {
    if (!i.watched) continue;
    Watched& w = *i.watched;
    const bool holds = w.condition.holds();
    if (holds && !w.was_true && (w.repeat || !w.fired)) {
      w.fired = w.active = true;
      ctx_->trace(fmt::format("stimulus '{}' triggered", i.record->name()));  // in the trace hash
      i.stimulus->trigger(next);
    } else if (!holds && w.was_true && w.active) {
      w.active = false;
      ctx_->trace(fmt::format("stimulus '{}' released", i.record->name()));
      i.stimulus->release(next);
    }
    w.was_true = holds;
  }
  ctx_->schedule_at<&StimulusReport::after_commit>(next, Phase::commit, this);
}

void StimulusReport::report(nlohmann::json& summary) const {
  nlohmann::json stimuli = nlohmann::json::object();
  for (const StimulusRecord& r : records_) stimuli[r.name()] = to_json(r, "applied");
  summary["stimuli"] = std::move(stimuli);
}

std::string StimulusReport::summary_text() const { return activity_table("stimuli", "applied", records_); }

// ---- StimulusSection --------------------------------------------------------------------

void StimulusSection::begin(BuildContext& ctx) {
  KindSection::begin(ctx);
  report_ = nullptr;
  conditions_.clear();
}

void StimulusSection::install(StimulusRecord& record, std::unique_ptr<Stimulus> stimulus) {
  report_->install(record, std::move(stimulus));
}

void StimulusSection::build(const ConfigTable& entry, BuildContext& ctx) {
  const std::string name = read_name(entry);
  std::string kind_name;
  const StimulusBuilder& builder = read_kind(entry, kind_name);

  // When: `when` (a trigger), or `at` (an instant), or `from` / `until` (a window), each
  // excluding the others, so that an entry means one thing.
  const bool triggered = entry.has("when");
  std::optional<TimePoint> at;
  TimeWindow window;
  if (triggered) {
    for (const char* key : {"at", "from", "until"})
      if (entry.has(key))
        entry.fail(key,
                   "is no key of a stimulus with 'when', which starts at its trigger (one macro step after "
                   "its condition becomes true)");
    (void)entry.get<std::string>("when");  // compiled in connect(), once the signals exist
  } else if (entry.has("at")) {
    for (const char* key : {"from", "until"})
      if (entry.has(key))
        entry.fail(key,
                   "and 'at' exclude each other: a stimulus starts at an instant ('at') or has a window "
                   "('from', 'until')");
    const Duration d = entry.get<Duration>("at");
    entry.require(d >= Duration::zero(), "at", "must not be negative");
    at = time_zero + d;
    window.from = *at;
  } else {
    window = read_window(entry);
  }
  const std::optional<bool> repeat = entry.get_optional<bool>("repeat");
  if (repeat && !triggered) entry.fail("repeat", "needs 'when': only a stimulus with a condition repeats");

  StimulusRecord& record = report_of(report_, entry, ctx).add(name, kind_name, {});
  builder(StimulusEntry{entry, name, kind_name, at, window, triggered, record}, ctx);
  if (triggered) conditions_.push_back({entry, &record, repeat.value_or(false)});
  entry.finish();
}

void StimulusSection::connect(BuildContext& ctx) {
  ErrorList errors;
  errors.attempt([&] { KindSection::connect(ctx); });
  for (const Condition& c : conditions_)
    errors.attempt([&] {
      auto condition = compile_unless_left_out(c.table, "when", ctx);
      // Without its run-time part the entry failed, and its error is reported already.
      if (condition && report_->installed(*c.record)) report_->watch(*c.record, std::move(*condition), c.repeat);
    });
  conditions_.clear();
  errors.throw_if_any();
}

}  // namespace vecusim
