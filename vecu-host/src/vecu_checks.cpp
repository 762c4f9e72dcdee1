// The vECU host's [[check]] kinds: reading their keys, and the checks at run time.
#include "vecusim/vecu/vecu_checks.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "vecu_lookup.hpp"
#include "vecusim/vecu/task_scheduler.hpp"
#include "vecusim/system.hpp"

namespace vecusim::vecu {
namespace {

// vecu-overrun: every overrun, as the OS counts it (TaskScheduler::add_overrun_observer).
class NoOverrun final : public SampledCheck {
 public:
  NoOverrun(TimeWindow window, CheckRecord& record, VecuComponent& vecu, std::optional<std::uint32_t> task)
      : SampledCheck(window, record, false), vecu_(vecu), task_(task) {
    vecu.scheduler().add_overrun_observer([this](std::uint32_t k, TimePoint t) { overrun(k, t); });
  }

 private:
  void overrun(std::uint32_t k, TimePoint t) {
    if ((task_ && *task_ != k) || !window().contains(t)) return;
    record().violated(t, fmt::format("task '{}' of vECU '{}' was activated before its last activation ended",
                                     vecu_.scheduler().tasks()[k].name, vecu_.name()));
  }
  void settle(std::optional<TimePoint> /*last*/) override {
    if (record().violations() == 0) record().set_measured("no overrun");
  }

  VecuComponent& vecu_;
  std::optional<std::uint32_t> task_;
};

// vecu-executions: completions of a task between the first step at or after `from` and the
// end of the window (the last step before `until`, or the end of the run).
class Executions final : public SampledCheck {
 public:
  Executions(TimeWindow window, CheckRecord& record, const VecuComponent& vecu, std::uint32_t task, std::string what,
             std::uint64_t min, std::uint64_t max)
      : SampledCheck(TimeWindow{window.from, TimePoint::max()}, record),
        until_(window.until),
        vecu_(vecu),
        task_(task),
        what_(std::move(what)),
        min_(min),
        max_(max) {}

 private:
  std::uint64_t completions() const { return vecu_.scheduler().stats()[task_].completions; }
  void step(TimePoint t) override {
    if (!start_) start_ = completions();
    if (ended_) return;
    // The count stops at the commit at `until`, or at the last one before it when no
    // commit falls on it: what ran after that is outside the window.
    if (t < until_ || t == until_) count_ = completions() - *start_;
    ended_ = t >= until_;
  }
  void settle(std::optional<TimePoint> last) override {
    if (!start_) {
      record().error("the run ended before the check's window began");
      return;
    }
    if (!ended_) count_ = completions() - *start_;
    const std::string text = fmt::format("{} ran {} times", what_, count_);
    if (count_ < min_ || count_ > max_)
      record().violated(
          std::min(last.value_or(window().from), until_),  // when the count was final, as `eventually`
          fmt::format("{}, not {}", text,
                      max_ == UINT64_MAX ? fmt::format("at least {}", min_) : fmt::format("{} to {}", min_, max_)));
    else
      record().set_measured(text);
  }

  TimePoint until_;
  const VecuComponent& vecu_;
  std::uint32_t task_;
  std::string what_;
  std::uint64_t min_, max_;
  std::optional<std::uint64_t> start_;
  std::uint64_t count_ = 0;
  bool ended_ = false;
};

}  // namespace

void register_vecu_check_kinds(CheckSection& section) {
  section.add_kind(
      "vecu-overrun", "no task (or `task`) of `vecu` overruns", [](const CheckEntry& e, BuildContext& ctx) {
        VecuComponent* vecu = detail::find_vecu(e.table, ctx);
        const bool has_task = e.table.has("task");
        if (has_task) (void)e.table.get<std::string>("task");
        if (vecu == nullptr) return;
        std::optional<std::uint32_t> task;
        if (has_task) task = detail::find_task(e.table, "task", *vecu);
        e.record.set_reads(
            {has_task ? fmt::format("{}.{}", vecu->name(), e.table.get<std::string>("task")) : vecu->name()});
        ctx.system.add_observer(std::make_unique<NoOverrun>(e.window, e.record, *vecu, task));
      });
  section.add_kind("vecu-executions", "`task` or `runnable` of `vecu` runs from `min` to `max` times in the window",
                   [](const CheckEntry& e, BuildContext& ctx) {
                     const ConfigTable& t = e.table;
                     const VecuComponent* vecu = detail::find_vecu(t, ctx);
                     const bool by_task = t.has("task");
                     if (by_task == t.has("runnable"))
                       t.fail(by_task ? "runnable" : "vecu", by_task ? "and 'task' exclude each other: name one"
                                                                     : "needs 'task' or 'runnable', what it counts");
                     const std::string name = t.get<std::string>(by_task ? "task" : "runnable");
                     const std::int64_t min = t.get_or<std::int64_t>("min", 0);
                     t.require(min >= 0, "min", "must not be negative");
                     const auto max = t.get_optional<std::int64_t>("max");
                     if (max) t.require(*max >= min, "max", fmt::format("is {}, below 'min' ({})", *max, min));
                     if (!t.has("min") && !max) t.fail("vecu", "needs 'min', 'max' or both, the range of the count");
                     if (vecu == nullptr) return;
                     std::uint32_t task = 0;
                     std::string what;
                     if (by_task) {
                       task = detail::find_task(t, "task", *vecu);
                       what = fmt::format("task '{}'", name);
                     } else {
                       const PluginInterface& declared = vecu->interface();
                       const auto runnable = declared.find_runnable(name);
                       if (!runnable) {
                         std::string hint;
                         if (auto near = closest_match(name, PluginInterface::names(declared.runnables)))
                           hint = fmt::format("; did you mean '{}'?", *near);
                         t.fail("runnable", fmt::format("is '{}', which is not a runnable of vECU '{}'{}", name,
                                                        vecu->name(), hint));
                       }
                       task = declared.runnables[*runnable].task;
                       what = fmt::format("runnable '{}' (task '{}')", name, declared.tasks[task].name);
                     }
                     e.record.set_reads({fmt::format("{}.{}", vecu->name(), name)});
                     ctx.system.add_observer(std::make_unique<Executions>(
                         e.window, e.record, *vecu, task, std::move(what), static_cast<std::uint64_t>(min),
                         max ? static_cast<std::uint64_t>(*max) : UINT64_MAX));
                   });
}

}  // namespace vecusim::vecu
