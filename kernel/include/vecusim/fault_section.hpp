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

#include "vecusim/component.hpp"
#include "vecusim/config.hpp"
#include "vecusim/scenario.hpp"
#include "vecusim/time.hpp"

namespace vecusim {

/// When a fault is active: from `from` (included) to `until` (excluded).
using FaultWindow = TimeWindow;

/// How often one fault fired, and when.
class FaultRecord {
 public:
  FaultRecord(std::string name, std::string kind, std::string target)
      : name_(std::move(name)), kind_(std::move(kind)), target_(std::move(target)) {}

  const std::string& name() const noexcept { return name_; }
  const std::string& kind() const noexcept { return kind_; }
  /// What it hits, in words ("bus chassis, id 0x101").
  const std::string& target() const noexcept { return target_; }
  /// For the kind's builder, which finds out what the entry selects after the record is made.
  void set_target(std::string target) { target_ = std::move(target); }

  void fired(TimePoint t) noexcept {
    if (count_ == 0) first_ = t;
    last_ = t;
    ++count_;
  }
  std::uint64_t count() const noexcept { return count_; }
  TimePoint first() const noexcept { return first_; }
  TimePoint last() const noexcept { return last_; }

 private:
  std::string name_, kind_, target_;
  std::uint64_t count_ = 0;
  TimePoint first_{}, last_{};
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

class FaultSection : public SectionBuilder {
 public:
  /// The kind `kind` ("can-loss"), with a line for the error that lists the kinds.
  void add_kind(std::string kind, std::string description, FaultBuilder builder);

  std::string_view key() const override { return "fault"; }
  void begin(BuildContext& ctx) override;
  void build(const ConfigTable& entry, BuildContext& ctx) override;
  /// Runs the steps given to when_connected(), in the order they were given.
  void connect(BuildContext& ctx) override;

  /// For a builder whose target exists only once the ports are declared and connected (a
  /// signal): `step` runs in connect(), after every other section's. An error it throws is
  /// reported with those of the other faults.
  void when_connected(std::function<void(BuildContext& ctx)> step);

 private:
  struct Kind {
    std::string description;
    FaultBuilder builder;
  };
  std::map<std::string, Kind, std::less<>> kinds_;
  FaultReport* report_ = nullptr;                                  // made by the first entry of a build
  std::map<std::string, toml::source_region, std::less<>> names_;  // where each fault of this build is named
  std::vector<std::function<void(BuildContext&)>> connected_;
};

}  // namespace vecusim
