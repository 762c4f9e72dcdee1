// The [[bus]] section of a scenario: CAN buses and their traffic nodes. Every key is listed
// in bus/README.md; unknown keys are errors that name the closest valid key.
//
//   [[bus]]
//   name = "chassis"            # required, unique among components
//   kind = "can"                # "can" (classical only) or "can-fd"
//   bitrate = 500_000           # nominal bit rate, bit/s
//   data_bitrate = 2_000_000    # can-fd only; default: bitrate
//   stuffing = "exact"          # "exact", "worst-case" or "none"
//   timing = "exact"            # "exact" or "ideal" (zero-delay bus)
//   ideal_ack = false           # acknowledge every frame, also of a sender alone on the bus
//   frames_csv = true           # lines in can_frames.csv
//   stop_after_frames = 1000    # optional: end the run after this many frames
//     [[bus.node]]              # a traffic generator node
//     name = "engine"
//     queue = "priority"        # "priority", "fifo" or "overwrite"
//     queue_size = 64
//     overflow = "drop-newest"  # "drop-newest", "drop-oldest" or "error"
//     mode = "periodic"         # or "rounds" with round_frames = N (the W1 traffic)
//       [[bus.node.message]]
//       id = 0x100              # required
//       period = "10ms"         # required
//       name, extended, fd, brs, dlc, offset, jitter, deadline, data = "11 22", counter = true
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "vecusim/bus/can_bus_component.hpp"
#include "vecusim/config.hpp"
#include "vecusim/scenario.hpp"

namespace vecusim::bus {

/// One [[bus]] entry as plain data. Throws vecusim::Error (bad_scenario) with the location of
/// the offending key. The entry's own keys are marked read (the caller calls finish()); the
/// nested node and message tables are finished here.
BusComponentConfig read_bus_entry(const ConfigTable& entry);

/// Every [[bus]] of a scenario, read without building anything (for `vecusim can rta`).
std::vector<BusComponentConfig> read_buses(const Scenario& scenario);

/// Another module's keys in a [[bus]] entry (for example "dbc"): the handler reads its key
/// from the entry and may act on the bus component (declare_periodic, attach devices).
struct BusKeyExtension {
  std::string key;
  std::function<void(const ConfigTable& entry, CanBusComponent& bus, BuildContext& ctx)> handler;
};

class BusSection : public SectionBuilder {
 public:
  explicit BusSection(std::vector<BusKeyExtension> extensions = {}) : extensions_(std::move(extensions)) {}
  std::string_view key() const override { return "bus"; }
  void begin(BuildContext& ctx) override;
  void build(const ConfigTable& entry, BuildContext& ctx) override;

 private:
  std::vector<BusKeyExtension> extensions_;
  CanBusComponent* first_ = nullptr;  // the first bus of this build: owner of the shared can_frames.csv
};

/// Adds the [[bus]] section to a scenario builder.
void register_sections(ScenarioBuilder& builder);
void register_sections(ScenarioBuilder& builder, std::vector<BusKeyExtension> extensions);

}  // namespace vecusim::bus
