// A vECU in a scenario: one instance of a plug-in, its OS (task_scheduler.hpp), its ports
// as kernel signals or Com signals, and its CAN controllers.
//
// Lifecycle, on top of Component's:
//   construction   loads nothing (the PluginLibrary is given), creates the instance: the
//                  plug-in declares its interface; a failed create or a wrong declaration
//                  is an Error(plugin_load) naming the file.
//   set_config()   the scenario's mapping, checked against interface() by the [[vecu]]
//                  section; attach() puts the CAN controllers on their buses.
//   configure      every port that is not a Com signal becomes the kernel signal
//                  "<vecu>.<port>" (an input or output, with the declared initial value).
//   initialize     the plug-in's init with the slot of every such signal (ports are direct
//                  pointers into the signal store), the Com and CAN configuration and the
//                  parameter values; then the OS starts.
//   run            tasks in Phase::ecu (see task_scheduler.hpp); CAN in the bus's phases.
//   finish         the plug-in's shutdown; the instance is destroyed with the component.
//   report         summary.json "vecus" -> name: plug-in, category, per task activations,
//                  overruns (with their times), worst response; CAN frames; log lines.
//
// Faults (vecu_faults.hpp) are installed while the scenario is built, after set_config():
// a crash stops the vECU's code (stop_code), a reset makes its instance again (recreate).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "vecusim/component.hpp"
#include "vecusim/vecu/plugin_interface.hpp"
#include "vecusim/vecu/plugin_library.hpp"
#include "vecusim/vecu/vecu_config.hpp"

namespace vecusim::bus {
class CanBusComponent;
}

namespace vecusim::vecu {

class HostState;
class TaskScheduler;
class CanAttachment;
class ExactValueStore;
class VecuFaultPlan;

struct LogLine {
  TimePoint time;
  std::uint32_t level;
  std::string text;
};

class VecuComponent final : public Component {
 public:
  VecuComponent(std::string name, PluginLibrary library);
  ~VecuComponent() override;

  const PluginLibrary& library() const noexcept { return library_; }
  const PluginInterface& interface() const noexcept;

  /// The scenario's mapping; `config.name` must be the component's name. Before configure.
  void set_config(VecuConfig config);
  const VecuConfig& config() const noexcept { return config_; }
  /// Category 2: puts CAN controller `controller` (an index into config().can) on `bus`.
  /// `exact_values` carries the exact values beside quantized frames: one store per bus,
  /// the same for every vECU attached to it (the [[vecu]] section makes them).
  void attach(std::uint32_t controller, bus::CanBusComponent& bus, std::shared_ptr<ExactValueStore> exact_values);
  /// The store controller `controller` shares with its bus's other vECUs (null before attach).
  const ExactValueStore* exact_values(std::uint32_t controller) const;

  std::string kind() const override;
  void configure(ComponentContext& ctx) override;
  void initialize(ComponentContext& ctx) override;
  void finish(ComponentContext& ctx) noexcept override;
  void report(nlohmann::json& summary) const override;
  std::string summary_text() const override;

  /// The OS, for results and tests (after set_config).
  const TaskScheduler& scheduler() const noexcept { return *scheduler_; }
  TaskScheduler& scheduler() noexcept { return *scheduler_; }
  const std::vector<LogLine>& log() const noexcept;
  std::uint64_t log_count() const noexcept;

  /// The vECU's faults, made on first use (after set_config, before initialize).
  VecuFaultPlan& faults();
  /// A crash: no code of the plug-in runs any more. Its tasks stop (a running job's outputs
  /// never appear), its CAN controllers get no more frames from it and hand it none; what
  /// it had put into a bus's transmit queue is still sent, as a controller's mailboxes are.
  void stop_code();
  /// A reset: the instance is destroyed and created again (in `library`, a fresh private
  /// copy of the plug-in, when given), must declare the same interface, gets its outputs'
  /// declared initial values and its init; its tasks start again from their offsets.
  /// Throws Error(model_failed) when the new instance fails.
  void recreate(std::optional<PluginLibrary> library);

 private:
  void init_plugin(ComponentContext& ctx);

  PluginLibrary library_;  // declared first: unloaded after the instance is destroyed
  std::unique_ptr<HostState> host_;
  Vecu_Instance* instance_ = nullptr;
  VecuConfig config_;
  std::unique_ptr<TaskScheduler> scheduler_;
  std::vector<std::unique_ptr<CanAttachment>> controllers_;
  std::unique_ptr<VecuFaultPlan> faults_;  // none without faults
  std::string shutdown_error_;
};

}  // namespace vecusim::vecu
