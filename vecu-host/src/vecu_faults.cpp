// The builders of the vecu-* fault kinds: they check an entry's keys against the vECUs the
// [[vecu]] section built and hand the fault to the vECU's VecuFaultPlan.
#include "vecusim/vecu/vecu_faults.hpp"

#include <cmath>

#include <fmt/format.h>

#include "vecu_fault_plan.hpp"
#include "vecu_lookup.hpp"
#include "vecusim/vecu/vecu_component.hpp"

namespace vecusim::vecu {
namespace {

VecuComponent* find_vecu(const FaultEntry& entry, BuildContext& ctx) { return detail::find_vecu(entry.table, ctx); }

// A crash and a reset happen at one instant.
void refuse_until(const FaultEntry& entry) {
  if (entry.table.has("until"))
    entry.table.fail("until", fmt::format("is given, but a {} happens at one instant, 'from'",
                                          entry.kind == "vecu-crash" ? "crash" : "reset"));
}

void build_crash(const FaultEntry& entry, BuildContext& ctx) {
  refuse_until(entry);
  if (VecuComponent* vecu = find_vecu(entry, ctx)) {
    entry.record.set_target("vecu " + vecu->name());
    vecu->faults().add_crash(entry.window.from, entry.record);
  }
}

void build_freeze(const FaultEntry& entry, BuildContext& ctx) {
  if (VecuComponent* vecu = find_vecu(entry, ctx)) {
    entry.record.set_target("vecu " + vecu->name());
    vecu->faults().add_freeze(entry.window, entry.record);
  }
}

void build_reset(const FaultEntry& entry, BuildContext& ctx) {
  refuse_until(entry);
  VecuComponent* vecu = find_vecu(entry, ctx);
  if (vecu == nullptr) return;
  // The new instance gets a library of its own, loaded now, so that the globals of C-style
  // code start afresh too and nothing is read from the disk while the run goes on.
  std::optional<PluginLibrary> fresh;
  try {
    fresh.emplace(PluginLibrary::load(vecu->library().file(), Isolation::private_copy));
  } catch (const Error& e) {
    entry.table.fail("vecu", fmt::format("names '{}', whose plug-in cannot be loaded again for the reset: {}",
                                         vecu->name(), e.what()));
  }
  entry.record.set_target("vecu " + vecu->name());
  vecu->faults().add_reset(entry.window.from, std::move(fresh), entry.record);
}

// The declared task `task` names, which must have an execution time to stretch.
std::uint32_t overrun_task(const FaultEntry& entry, const VecuComponent& vecu, const std::string& task) {
  const PluginInterface& declared = vecu.interface();
  const std::uint32_t index = detail::find_task(entry.table, "task", vecu);
  bool timed = false;
  for (std::uint32_t r : declared.tasks[index].runnables)
    timed = timed || vecu.config().runnables.at(r).kind != ExecutionTime::Kind::none;
  if (!timed)
    entry.table.fail("task", fmt::format("is '{}', which has no execution time, so no factor can stretch it (give "
                                         "its runnables one: [[vecu]] '{}' runnables.<name>.execution_time)",
                                         task, vecu.name()));
  return index;
}

void build_overrun(const FaultEntry& entry, BuildContext& ctx) {
  VecuComponent* vecu = find_vecu(entry, ctx);
  const std::string task = entry.table.get<std::string>("task");
  const double factor = entry.table.get<double>("factor");
  entry.table.require(std::isfinite(factor) && factor > 0.0, "factor",
                      fmt::format("is {}, but must be greater than 0", factor));
  if (vecu == nullptr) return;
  const std::uint32_t index = overrun_task(entry, *vecu, task);
  entry.record.set_target("vecu " + vecu->name() + ", task " + task);
  vecu->faults().add_overrun(index, entry.window, factor, entry.record);
}

}  // namespace

void register_vecu_fault_kinds(FaultSection& section) {
  section.add_kind("vecu-crash", "a vECU's code stops for good at 'from'; the run goes on (vecu)", build_crash);
  section.add_kind("vecu-freeze", "no task of a vECU runs from 'from' to 'until'; activations are lost (vecu)",
                   build_freeze);
  section.add_kind("vecu-reset", "a vECU's plug-in is created and initialized again at 'from' (vecu)", build_reset);
  section.add_kind("vecu-overrun", "a task's execution time times 'factor' from 'from' to 'until' (vecu, task, factor)",
                   build_overrun);
}

}  // namespace vecusim::vecu
