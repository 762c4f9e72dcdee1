// VecuFaultPlan: the [[fault]] entries of kind vecu-* that hit one vECU (vecu_faults.hpp),
// carried out by its OS and its component. The TaskScheduler asks it at the instants where a
// fault begins or ends, for every activation lost to a freeze and for every job of a task
// that may be stretched; a vECU without faults has no plan.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "vecusim/fault_section.hpp"
#include "vecusim/vecu/plugin_library.hpp"
#include "vecusim/vecu/task_scheduler.hpp"

namespace vecusim::vecu {

class VecuComponent;

class VecuFaultPlan final : public TaskScheduler::Faults {
 public:
  VecuFaultPlan(VecuComponent& vecu, TaskScheduler& scheduler) : vecu_(&vecu), scheduler_(&scheduler) {}

  void add_crash(TimePoint at, FaultRecord& record);
  void add_freeze(FaultWindow window, FaultRecord& record);
  /// `library`: a fresh private copy of the plug-in for the new instance, or nothing (the
  /// instance is made again in the library it has).
  void add_reset(TimePoint at, std::optional<PluginLibrary> library, FaultRecord& record);
  void add_overrun(std::uint32_t task, FaultWindow window, double factor, FaultRecord& record);

  std::optional<TimePoint> next_change() const override;
  void change(TimePoint t) override;
  void lost(std::uint32_t task, TimePoint t) override;
  Duration stretch(std::uint32_t task, TimePoint t, Duration drawn) override;

  /// summary.json "vecus" -> name: "crashed_at_s", "reset_times_s", when they happened.
  void report(nlohmann::json& vecu) const;
  /// Console lines under the vECU's, each starting with `indent`.
  std::string summary_text(std::string_view indent) const;

 private:
  enum class Kind : std::uint8_t { crash, freeze_begins, freeze_ends, reset };
  struct Change {
    TimePoint at;
    Kind kind;
    std::size_t index;  // into the kind's list
  };
  struct Crash {
    TimePoint at;
    FaultRecord* record;
  };
  struct Freeze {
    FaultWindow window;
    FaultRecord* record;
  };
  struct Reset {
    TimePoint at;
    std::optional<PluginLibrary> library;
    FaultRecord* record;
  };
  struct Overrun {
    std::uint32_t task;
    FaultWindow window;
    double factor;
    FaultRecord* record;
  };
  void add_change(TimePoint at, Kind kind, std::size_t index);

  VecuComponent* vecu_;
  TaskScheduler* scheduler_;
  std::vector<Change> changes_;  // by time, then in the order of the entries
  std::size_t next_ = 0;         // the first change not made yet
  std::vector<Crash> crashes_;
  std::vector<Freeze> freezes_;
  std::vector<Reset> resets_;
  std::vector<Overrun> overruns_;

  bool crashed_ = false;  // and not reset since
  std::optional<TimePoint> crashed_at_;
  std::string crashed_by_;
  std::vector<TimePoint> reset_times_;
};

}  // namespace vecusim::vecu
