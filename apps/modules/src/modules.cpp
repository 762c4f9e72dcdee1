#include "vecusim/app/modules.hpp"

#include <memory>

#include "vecusim/bus/bus_checks.hpp"
#include "vecusim/bus/bus_faults.hpp"
#include "vecusim/bus/bus_stimuli.hpp"
#include "vecusim/bus/scenario_section.hpp"
#include "vecusim/check_section.hpp"
#include "vecusim/fault_section.hpp"
#include "vecusim/fmi/scenario_section.hpp"
#include "vecusim/plants/basic_models.hpp"
#include "vecusim/plants/models.hpp"
#include "vecusim/report/golden_settings.hpp"
#include "vecusim/report/reference_checks.hpp"
#include "vecusim/restbus/bus_keys.hpp"
#include "vecusim/signal_checks.hpp"
#include "vecusim/signal_faults.hpp"
#include "vecusim/signal_stimuli.hpp"
#include "vecusim/stimulus_section.hpp"
#include "vecusim/vecu/dbc_com.hpp"
#include "vecusim/vecu/scenario_section.hpp"
#include "vecusim/vecu/vecu_checks.hpp"
#include "vecusim/vecu/vecu_faults.hpp"

namespace vecusim::app {

void register_modules(ScenarioBuilder& builder) {
  plants::register_basic_models(builder.models());
  plants::register_models(builder.models());
  // The bus section with the keys of the rest-bus module (dbc, nodes, traces, replay).
  bus::register_sections(builder, restbus::bus_key_extensions());
  // The vECU section with [vecu.dbc]: a category-2 vECU's Com from its bus's DBC.
  vecu::register_sections(
      builder, {{"dbc", [](const ConfigTable& entry, const vecu::PluginInterface& declared, vecu::VecuConfig& config,
                           BuildContext& ctx) { vecu::add_dbc_com(entry, declared, config, ctx.system); }}});
  // [fmi] (the interface of an exported FMU) and [[plant]] fmu = "..." (an imported one).
  fmi::register_sections(builder);
  // [[stimulus]], after every section it drives and before [[fault]], so that a fault on a
  // connection changes what a stimulus delivers. The kinds: set, step, ramp (kernel), can-send (bus).
  auto stimuli = std::make_unique<StimulusSection>();
  register_signal_stimulus_kinds(*stimuli);
  bus::register_bus_stimulus_kinds(*stimuli);
  builder.add_section(std::move(stimuli));
  // [[fault]], last of all: a fault finds its target among the components of every other section.
  // The kinds of each module: signal-* (kernel), can-* (bus), vecu-* (vECU host).
  auto faults = std::make_unique<FaultSection>();
  register_signal_fault_kinds(*faults);
  bus::register_bus_fault_kinds(*faults);
  vecu::register_vecu_fault_kinds(*faults);
  builder.add_section(std::move(faults));
  // [[check]]: what the run must do (a test case's expectations), over every component and signal.
  // The kinds: always, never, eventually, at, response (kernel), within (report), can-*, bus-load
  // (bus), vecu-* (vECU host).
  auto checks = std::make_unique<CheckSection>();
  register_signal_check_kinds(*checks);
  report::register_reference_check_kinds(*checks);
  bus::register_bus_check_kinds(*checks);
  vecu::register_vecu_check_kinds(*checks);
  builder.add_section(std::move(checks));
  // [golden]: the tolerances of `vecusim test --golden`, checked with the rest of the scenario.
  builder.add_section(report::golden_section());
}

}  // namespace vecusim::app
