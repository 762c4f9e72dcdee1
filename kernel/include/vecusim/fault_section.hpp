// [[fault]]: faults injected into a run, as part of the scenario.
//
//   [[fault]]
//   name = "brake demand lost"   # required, unique among the faults
//   kind = "can-loss"            # required: one of the kinds the modules registered
//   from = "2s"                  # default: the start of the run
//   until = "2.05s"              # default: the end of the run
//   ...                          # the kind's own keys
//
// A fault is deterministic: whatever it draws comes from its own random stream,
// "fault/<name>" (random.hpp), so the same scenario and seed give the same faults, and a
// fault's draws never shift those of another fault or component.
//
// The kinds belong to the modules that own what they hit (the bus module registers can-*,
// the vECU host vecu-*, the kernel signal-*): each registers a FaultBuilder, which reads the
// entry's own keys, checks that what it selects exists (a fault that can never match is an
// error at load time) and installs the fault on its target. The section runs after every
// other section, so every component is there to be found; ports and connections exist only
// once every entry is built, so a builder that hits them checks and installs in a step it
// gives to FaultSection::when_connected().
//
// What a run shows: every fault has a FaultRecord, which its implementation tells when it
// fires; summary.json "faults" -> name -> kind, target, fired, first and last time.
#pragma once

#include <deque>
#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "vecusim/activity_record.hpp"
#include "vecusim/component.hpp"
#include "vecusim/config.hpp"
#include "vecusim/kind_section.hpp"
#include "vecusim/scenario.hpp"
#include "vecusim/time.hpp"

namespace vecusim {

/// When a fault is active: from `from` (included) to `until` (excluded).
using FaultWindow = TimeWindow;

/// How often one fault fired, and when.
class FaultRecord : public ActivityRecord {
 public:
  using ActivityRecord::ActivityRecord;
  void fired(TimePoint t) noexcept { note(t); }
};

/// One [[fault]] entry, as its kind's builder gets it: the common keys read already.
struct FaultEntry {
  const ConfigTable& table;  ///< the entry: the builder reads (and so marks) its own keys
  std::string name;
  std::string kind;
  FaultWindow window;
  std::string stream;  ///< the name of its random stream, "fault/<name>"
  FaultRecord& record;
};

/// Reads the kind's keys of `entry`, checks them against the system built so far and
/// installs the fault. Throws vecusim::Error (bad_scenario) located at the offending key.
using FaultBuilder = std::function<void(const FaultEntry& entry, BuildContext& ctx)>;

/// The component that holds the run's FaultRecords and writes summary.json "faults".
class FaultReport : public Component {
 public:
  FaultReport() : Component("faults") {}
  std::string kind() const override { return "faults"; }
  void configure(ComponentContext& /*ctx*/) override {}
  void report(nlohmann::json& summary) const override;
  std::string summary_text() const override;

  FaultRecord& add(std::string name, std::string kind, std::string target);
  const std::deque<FaultRecord>& records() const noexcept { return records_; }

 private:
  std::deque<FaultRecord> records_;  // a deque: the records' addresses stay valid
};

class FaultSection : public KindSection<FaultBuilder> {
 public:
  std::string_view key() const override { return "fault"; }
  void begin(BuildContext& ctx) override;
  void build(const ConfigTable& entry, BuildContext& ctx) override;

 private:
  FaultReport* report_ = nullptr;  // made by the first entry of a build
};

}  // namespace vecusim
