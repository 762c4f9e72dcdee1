#include "vecusim/vecu/task_scheduler.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "vecusim/error.hpp"

namespace vecusim::vecu {

TaskScheduler::TaskScheduler(std::vector<Task> tasks, std::vector<std::uint32_t> alarm_tasks)
    : tasks_(std::move(tasks)), state_(tasks_.size()), stats_(tasks_.size()) {
  for (std::uint32_t task : alarm_tasks) alarms_.push_back({task, {}, Duration{0}, false});
  plugin_alarms_ = alarms_.size();
  for (std::uint32_t i = 0; i < tasks_.size(); ++i)
    if (tasks_[i].settings.period > Duration{0}) alarms_.push_back({i, {}, tasks_[i].settings.period, false});
  task_alarms_ = alarms_.size();
  stack_.reserve(tasks_.size());
  for (std::uint32_t i = 0; i < tasks_.size(); ++i)
    for (const ExecutionTime& e : tasks_[i].runnables)
      state_[i].timed = state_[i].timed || e.kind != ExecutionTime::Kind::none;
  for (TaskStats& s : stats_) s.overrun_times.reserve(max_recorded_overruns);
}

void TaskScheduler::propagate_outputs(SignalStore& store, std::vector<SignalId> outputs) {
  propagate_store_ = &store;
  propagate_ = std::move(outputs);
}

TimePoint TaskScheduler::now() const noexcept { return ctx_ != nullptr ? ctx_->now() : time_zero; }

std::uint64_t TaskScheduler::overruns() const noexcept {
  std::uint64_t n = 0;
  for (const TaskStats& s : stats_) n += s.overruns;
  return n;
}

void TaskScheduler::start(ComponentContext& ctx, RandomStream* execution_random) {
  ctx_ = &ctx;
  random_ = execution_random;
  start_watchdog(ctx);
  const TimePoint t0 = ctx.now();
  for (std::size_t a = plugin_alarms_; a < task_alarms_; ++a) {
    alarms_[a].expiry = t0 + tasks_[alarms_[a].task].settings.offset;
    alarms_[a].armed = true;
  }
  if (faults_ != nullptr) {
    const auto first = faults_->next_change();
    alarms_[task_alarms_] = {no_task, first.value_or(t0), Duration{0}, first.has_value()};
  }
  rearm();
}

void TaskScheduler::set_faults(Faults& faults) {
  faults_ = &faults;
  // An alarm of its own wakes the scheduler when a fault changes: rearm() needs no test.
  if (alarms_.size() == task_alarms_) alarms_.push_back({no_task, {}, Duration{0}, false});
}

void TaskScheduler::stop() noexcept {
  for (TaskState& st : state_) st.state = State::idle;
  stack_.clear();
  ready_count_ = 0;
  last_ready_ = no_task;
  for (std::size_t a = 0; a < task_alarms_; ++a) alarms_[a].armed = false;
}

void TaskScheduler::freeze(TimePoint t, TimePoint until) noexcept {
  if (until <= frozen_until_) return;  // inside a freeze that lasts at least as long
  if (!stack_.empty()) {
    Duration& remaining = state_[stack_.back()].remaining;
    if (t >= frozen_until_) remaining -= t - resumed_at_;  // it has run until now
    // Its CPU comes back at `until`; a freeze without an end keeps it (its end is then the
    // end of time, which no run reaches).
    resumed_at_ = until == TimePoint::max() ? TimePoint::max() - remaining : until;
  }
  frozen_until_ = until;
}

void TaskScheduler::end_restart() {
  initializing_ = false;
  const TimePoint t = now();
  for (std::size_t a = plugin_alarms_; a < task_alarms_; ++a) {
    alarms_[a].expiry = t + tasks_[alarms_[a].task].settings.offset;
    alarms_[a].armed = true;
  }
  rearm();
}

void TaskScheduler::start_watchdog(ComponentContext& ctx) {
  Duration smallest{0};
  for (const Task& t : tasks_)
    if (t.settings.max_wall_time > Duration{0} && (smallest == Duration{0} || t.settings.max_wall_time < smallest))
      smallest = t.settings.max_wall_time;
  if (smallest == Duration{0}) return;
  limit_reasons_.clear();
  for (const Task& t : tasks_)
    limit_reasons_.push_back(fmt::format("task '{}' of vECU '{}' ran longer than its wall-clock limit ({})", t.name,
                                         ctx.component_name(), format(t.settings.max_wall_time)));
  watchdog_ = &ctx.watchdog();
  watchdog_->start(smallest);
}

Vecu_Status TaskScheduler::activate(std::uint32_t task, std::string& why) {
  if (task >= tasks_.size()) {
    why = fmt::format("activate_task: no task #{}", task);
    return VECU_E_PARAM;
  }
  if (!in_task()) {
    why = fmt::format("activate_task('{}'): only a running task may activate a task", tasks_[task].name);
    return VECU_E_STATE;
  }
  on_activation(task, now());  // the dispatch loop that runs the current task picks it up
  return VECU_OK;
}

Vecu_Status TaskScheduler::set_alarm(std::uint32_t alarm, Duration offset, Duration cycle, std::string& why) {
  if (alarm >= plugin_alarms_) {
    why = fmt::format("set_rel_alarm: no alarm #{}", alarm);
    return VECU_E_PARAM;
  }
  const bool initializing = ctx_ == nullptr || initializing_;
  if (offset < Duration{0} || (offset == Duration{0} && !initializing) || cycle < Duration{0}) {
    why = fmt::format("set_rel_alarm: offset {} and cycle {} (the offset must be > 0, or >= 0 in init; the cycle >= 0)",
                      format(offset), format(cycle));
    return VECU_E_PARAM;
  }
  AlarmState& a = alarms_[alarm];
  a.expiry = now() + offset;
  a.cycle = cycle;
  a.armed = true;
  rearm();
  return VECU_OK;
}

Vecu_Status TaskScheduler::cancel_alarm(std::uint32_t alarm, std::string& why) {
  if (alarm >= plugin_alarms_) {
    why = fmt::format("cancel_alarm: no alarm #{}", alarm);
    return VECU_E_PARAM;
  }
  alarms_[alarm].armed = false;
  rearm();
  return VECU_OK;
}

void TaskScheduler::on_timer() {
  timer_pending_ = false;
  in_timer_ = true;
  const TimePoint t = ctx_->now();
  if (faults_ != nullptr) [[unlikely]] {
    on_timer_with_faults(t);
  } else {
    // 1. The running task's execution ends.
    if (!stack_.empty()) end_if_due(t);
    // 2. Alarms and periods that expire now, in alarm order.
    for (AlarmState& a : alarms_) {
      if (!a.armed || a.expiry != t) continue;
      if (a.cycle > Duration{0})
        a.expiry += a.cycle;
      else
        a.armed = false;
      on_activation(a.task, t);
    }
    // 3. Whoever has the highest priority now runs.
    if (ready_count_ > 0) dispatch(t);
  }
  in_timer_ = false;
  rearm();
}

// on_timer() of a vECU with faults: their changes come after the ends of the instant (a job
// that ends at a crash has ended) and before its activations (an activation at the start of a
// freeze is lost, one at a reset meets the new instance).
void TaskScheduler::on_timer_with_faults(TimePoint t) {
  if (!stack_.empty()) end_if_due(t);
  AlarmState& change = alarms_[task_alarms_];
  if (change.armed && change.expiry == t) {
    faults_->change(t);
    const auto next = faults_->next_change();
    change.armed = next.has_value();
    if (next) change.expiry = *next;
  }
  for (std::size_t i = 0; i < task_alarms_; ++i) {
    AlarmState& a = alarms_[i];
    if (!a.armed || a.expiry != t) continue;
    if (a.cycle > Duration{0})
      a.expiry += a.cycle;
    else
      a.armed = false;
    if (t < frozen_until_)
      faults_->lost(a.task, t);
    else
      on_activation(a.task, t);
  }
  if (ready_count_ > 0 && t >= frozen_until_) dispatch(t);
}

void TaskScheduler::end_if_due(TimePoint t) {
  if (resumed_at_ + state_[stack_.back()].remaining != t) return;
  const std::uint32_t done = stack_.back();
  stack_.pop_back();
  resumed_at_ = t;
  finish(done, t, true);
}

inline void TaskScheduler::on_activation(std::uint32_t task, TimePoint t) {
  TaskState& st = state_[task];
  if (st.state != State::idle) return overrun(task, t);
  ++stats_[task].activations;
  ++ready_count_;
  st.state = State::ready;
  st.ready_seq = ++ready_seq_;
  st.activated = t;
  last_ready_ = task;
}

void TaskScheduler::overrun(std::uint32_t task, TimePoint t) {
  TaskStats& s = stats_[task];
  ++s.overruns;
  if (s.overrun_times.size() < max_recorded_overruns) s.overrun_times.push_back(t);
  for (const OverrunObserver& observer : overrun_observers_) observer(task, t);
  if (ctx_ != nullptr)
    ctx_->trace(fmt::format("task '{}' overrun: activated at {} while its activation of {} has not ended",
                            tasks_[task].name, format(t), format(state_[task].activated)));
}

void TaskScheduler::dispatch(TimePoint t) {
  // The common case, one task ready on an idle CPU: no search.
  if (ready_count_ == 1 && stack_.empty() && last_ready_ != no_task) run(last_ready_, t);
  while (ready_count_ > 0) {
    std::uint32_t best = no_task;
    for (std::uint32_t i = 0; i < state_.size(); ++i) {
      if (state_[i].state != State::ready) continue;
      if (best == no_task || tasks_[i].settings.priority > tasks_[best].settings.priority ||
          (tasks_[i].settings.priority == tasks_[best].settings.priority &&
           state_[i].ready_seq < state_[best].ready_seq))
        best = i;
    }
    if (!stack_.empty()) {
      const std::uint32_t top = stack_.back();
      if (tasks_[top].settings.priority >= tasks_[best].settings.priority) return;
      state_[top].remaining -= t - resumed_at_;  // preempted: its CPU time so far is spent
      resumed_at_ = t;
    }
    run(best, t);
  }
}

inline void TaskScheduler::run(std::uint32_t task, TimePoint t) {
  --ready_count_;
  if (task == last_ready_) last_ready_ = no_task;
  state_[task].state = State::running;
  running_code_ = task;
  if (!state_[task].timed) {  // starts and ends now: one call
    const Vecu_Status status = task_code(task, [&] { return api_->run_task(instance_, task); });
    running_code_ = no_task;
    if (status != VECU_OK) plugin_failed(task, "start", status);
    finish(task, t, false);
    return;
  }
  const Vecu_Status status = task_code(task, [&] { return api_->start_task(instance_, task); });
  running_code_ = no_task;
  if (status != VECU_OK) plugin_failed(task, "start", status);
  Duration execution = draw_execution_time(task);
  if (faults_ != nullptr) [[unlikely]]
    execution = faults_->stretch(task, t, execution);
  if (execution == Duration{0}) {
    finish(task, t, true);
    return;
  }
  state_[task].remaining = execution;
  stack_.push_back(task);
  resumed_at_ = t;
}

inline void TaskScheduler::finish(std::uint32_t task, TimePoint t, bool call_end) {
  if (call_end) {
    const Vecu_Status status = task_code(task, [&] { return api_->end_task(instance_, task); });
    if (status != VECU_OK) plugin_failed(task, "end", status);
  }
  for (SignalId id : propagate_) propagate_store_->write_bits(id, propagate_store_->bits(id));
  TaskState& st = state_[task];
  st.state = State::idle;
  TaskStats& s = stats_[task];
  ++s.completions;
  s.max_response = std::max(s.max_response, t - st.activated);
}

Duration TaskScheduler::draw_execution_time(std::uint32_t task) {
  Duration total{0};
  for (const ExecutionTime& e : tasks_[task].runnables) {
    switch (e.kind) {
      case ExecutionTime::Kind::none: break;
      case ExecutionTime::Kind::fixed: total += e.value; break;
      case ExecutionTime::Kind::uniform: total += Duration{random_->uniform_int(e.min.count(), e.max.count())}; break;
      case ExecutionTime::Kind::normal: {
        const double drawn =
            std::round(random_->normal(static_cast<double>(e.mean.count()), static_cast<double>(e.stddev.count())));
        const double clamped =
            std::clamp(drawn, static_cast<double>(e.min.count()), static_cast<double>(e.max.count()));
        total += Duration{static_cast<std::int64_t>(clamped)};
        break;
      }
    }
  }
  return total;
}

void TaskScheduler::rearm() {
  if (in_timer_ || ctx_ == nullptr) return;  // on_timer rearms when it is done; start() does the first
  bool any = false;
  TimePoint next{};
  for (const AlarmState& a : alarms_)
    if (a.armed && (!any || a.expiry < next)) {
      next = a.expiry;
      any = true;
    }
  if (!stack_.empty()) {
    const TimePoint end = resumed_at_ + state_[stack_.back()].remaining;
    if (!any || end < next) next = end;
    any = true;
  }
  if (timer_pending_ && any && timer_time_ == next) return;
  if (timer_pending_) ctx_->kernel().cancel(timer_);
  timer_pending_ = false;
  if (!any) return;
  timer_ = ctx_->schedule_at(next, Phase::ecu, Callback::member<&TaskScheduler::on_timer>(this));
  timer_time_ = next;
  timer_pending_ = true;
}

void TaskScheduler::plugin_failed(std::uint32_t task, const char* step, Vecu_Status status) const {
  const char* message = api_->last_error(instance_);
  const std::string text = message != nullptr && *message != '\0' ? message : fmt::format("status {}", status);
  if (std::string_view(step) == "start")
    throw Error(errc::model_failed, fmt::format("task '{}': {}", tasks_[task].name, text));
  throw Error(errc::model_failed, fmt::format("task '{}' (at its end): {}", tasks_[task].name, text));
}

}  // namespace vecusim::vecu
