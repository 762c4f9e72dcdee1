// The OS of one vECU: when its tasks run, on one simulated CPU, as kernel events in
// Phase::ecu.
//
// Activation: a periodic task at offset + k * period; a task of an alarm when the alarm
// expires; a task that a running task activates. An activation of a task whose previous
// activation has not ended is an overrun: it is lost, counted, recorded with its time and
// added to the trace hash.
//
// Dispatch: ready tasks run by priority (higher first; equal priorities in activation
// order). A task's code runs when it starts (start_task: it reads its inputs then); its
// execution time is the sum of its runnables' execution times, drawn per activation; its
// end (end_task: its outputs appear) comes that much CPU time later. A higher-priority task
// that becomes ready preempts a running one, whose end moves back by the preempting task's
// execution time (fixed-priority preemptive scheduling). Without execution times every task
// starts and ends at its activation instant, in priority order.
//
// At one instant, in this order: tasks whose execution ends, then alarms and periods that
// expire, then dispatch. So a task whose execution time equals its period does not overrun.
//
// Wall-clock limit: a task with settings.max_wall_time has each call into its code
// (start_task, run_task, end_task) watched by the system's WallClockWatchdog, which ends the
// process when a call takes longer (an endless loop in a plug-in); tasks without one cost
// nothing.
//
// Events: the scheduler keeps one kernel event pending per vECU, at the earliest of the
// next activation and the running task's end, and nothing allocates per activation.
//
// Faults ([[fault]] kind = "vecu-*", vecu_faults.hpp) reach the OS through Faults: at the
// instants where one begins or ends (after that instant's ends, before its activations) and
// for every activation in a freeze and every job of a stretched task. Without faults this
// costs a pointer test per timer event and per job with an execution time.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <vecu/abi.h>

#include "vecusim/component.hpp"
#include "vecusim/random.hpp"
#include "vecusim/vecu/vecu_config.hpp"
#include "vecusim/wall_clock_watchdog.hpp"

namespace vecusim::vecu {

class TaskScheduler {
 public:
  struct Task {
    std::string name;
    TaskSettings settings;
    std::vector<ExecutionTime> runnables;  ///< the task's runnables, in order
  };
  struct TaskStats {
    std::uint64_t activations = 0;
    std::uint64_t completions = 0;
    std::uint64_t overruns = 0;
    std::vector<TimePoint> overrun_times;  ///< the first max_recorded_overruns
    Duration max_response{0};              ///< activation to end
  };
  static constexpr std::size_t max_recorded_overruns = 100;

  /// What a vECU's faults do to its OS (the scheduler never owns them).
  class Faults {
   public:
    virtual ~Faults() = default;
    /// The next instant at which a fault begins or ends, after the ones changed so far.
    virtual std::optional<TimePoint> next_change() const = 0;
    /// At `t`, the earliest next_change(): may stop(), freeze() or restart the OS.
    virtual void change(TimePoint t) = 0;
    /// An activation of `task` at `t` was lost to a freeze.
    virtual void lost(std::uint32_t task, TimePoint t) = 0;
    /// The execution time of a job of `task` that starts at `t`, drawn as `drawn`.
    virtual Duration stretch(std::uint32_t task, TimePoint t, Duration drawn) = 0;
  };

  /// `alarm_tasks[i]` is the task alarm i activates.
  TaskScheduler(std::vector<Task> tasks, std::vector<std::uint32_t> alarm_tasks);
  TaskScheduler(const TaskScheduler&) = delete;
  TaskScheduler& operator=(const TaskScheduler&) = delete;

  /// The plug-in whose tasks this schedules.
  void bind(const Vecu_PluginApi& api, Vecu_Instance* instance) noexcept {
    api_ = &api;
    instance_ = instance;
  }
  /// Gauss-Seidel coupling: re-publishes these outputs after every task end, so that the
  /// slot writes of the plug-in reach the connected inputs at once.
  void propagate_outputs(SignalStore& store, std::vector<SignalId> outputs);

  /// Arms the periodic tasks and schedules the first event (in initialize(), after the
  /// plug-in's init). `execution_random` draws the random execution times.
  void start(ComponentContext& ctx, RandomStream* execution_random);

  // ---- faults ------------------------------------------------------------------------------
  /// Before start().
  void set_faults(Faults& faults);
  /// Every task stops: the running and preempted jobs are dropped (their ends never come),
  /// ready ones too, and no alarm or period expires any more.
  void stop() noexcept;
  /// From `t` to `until` no task runs: activations are lost (Faults::lost), the running job
  /// keeps its CPU time left and goes on at `until`, as on a halted core.
  void freeze(TimePoint t, TimePoint until) noexcept;
  /// After stop(), around the init of the plug-in's new instance: alarms may be set with an
  /// offset of 0 in between, as in the first init; then the periodic tasks start again from
  /// their offsets, counted from now.
  void begin_restart() noexcept { initializing_ = true; }
  void end_restart();

  // ---- requests of the plug-in; a refusal returns a status and says why ------------------
  Vecu_Status activate(std::uint32_t task, std::string& why);
  Vecu_Status set_alarm(std::uint32_t alarm, Duration offset, Duration cycle, std::string& why);
  Vecu_Status cancel_alarm(std::uint32_t alarm, std::string& why);
  /// True while a task's code runs.
  bool in_task() const noexcept { return running_code_ != no_task; }

  const std::vector<Task>& tasks() const noexcept { return tasks_; }
  const std::vector<TaskStats>& stats() const noexcept { return stats_; }
  std::uint64_t overruns() const noexcept;
  /// Called at every overrun with the task and the time (the activation that found the
  /// last one running), after it is counted: for a check that needs every one, not only the
  /// first max_recorded_overruns.
  using OverrunObserver = std::function<void(std::uint32_t task, TimePoint t)>;
  void add_overrun_observer(OverrunObserver observer) { overrun_observers_.push_back(std::move(observer)); }

 private:
  static constexpr std::uint32_t no_task = UINT32_MAX;
  enum class State : std::uint8_t { idle, ready, running };
  struct TaskState {
    State state = State::idle;
    bool timed = false;  // it has runnables with execution times
    std::uint64_t ready_seq = 0;
    TimePoint activated{};
    Duration remaining{0};  // CPU time left while running (or preempted)
  };
  struct AlarmState {
    std::uint32_t task = 0;
    TimePoint expiry{};
    Duration cycle{0};
    bool armed = false;
  };

  TimePoint now() const noexcept;
  void on_timer();
  void on_timer_with_faults(TimePoint now);
  void end_if_due(TimePoint now);
  void on_activation(std::uint32_t task, TimePoint now);
  [[gnu::noinline]] void overrun(std::uint32_t task, TimePoint now);
  void dispatch(TimePoint now);
  void run(std::uint32_t task, TimePoint now);
  void finish(std::uint32_t task, TimePoint now, bool call_end);
  Duration draw_execution_time(std::uint32_t task);
  void rearm();
  void start_watchdog(ComponentContext& ctx);
  [[noreturn]] void plugin_failed(std::uint32_t task, const char* step, Vecu_Status status) const;
  // The plug-in's code of `task`: a call into it under the task's wall-clock limit, if it
  // has one (settings.max_wall_time).
  template <class Call>
  Vecu_Status task_code(std::uint32_t task, Call call) {
    if (limit_reasons_.empty() || tasks_[task].settings.max_wall_time == Duration{0}) return call();
    watchdog_->arm(tasks_[task].settings.max_wall_time, limit_reasons_[task].c_str());
    const Vecu_Status status = call();
    watchdog_->disarm();
    return status;
  }

  std::vector<Task> tasks_;
  std::vector<TaskState> state_;
  std::vector<TaskStats> stats_;
  // The plug-in's alarms, then one per periodic task, then with faults one for their changes.
  std::vector<AlarmState> alarms_;
  std::size_t plugin_alarms_ = 0;
  std::size_t task_alarms_ = 0;       // the plug-in's and the periodic ones
  std::vector<std::uint32_t> stack_;  // running task on top, preempted ones below
  TimePoint resumed_at_{};            // when the top of the stack last got the CPU
  std::uint64_t ready_seq_ = 0;
  std::uint32_t ready_count_ = 0;
  std::uint32_t last_ready_ = no_task;  // the latest activation, while it is ready
  std::uint32_t running_code_ = no_task;

  const Vecu_PluginApi* api_ = nullptr;
  Vecu_Instance* instance_ = nullptr;
  ComponentContext* ctx_ = nullptr;
  RandomStream* random_ = nullptr;
  SignalStore* propagate_store_ = nullptr;
  std::vector<SignalId> propagate_;
  WallClockWatchdog* watchdog_ = nullptr;
  std::vector<std::string> limit_reasons_;  // per task, when any task has a wall-clock limit
  Faults* faults_ = nullptr;
  TimePoint frozen_until_{};   // activations before it are lost
  bool initializing_ = false;  // a restart's init: alarms with an offset of 0 are allowed

  EventId timer_;
  TimePoint timer_time_{};
  bool timer_pending_ = false;
  bool in_timer_ = false;
  std::vector<OverrunObserver> overrun_observers_;  // last: rare, out of the way of the dispatch's members
};

}  // namespace vecusim::vecu
