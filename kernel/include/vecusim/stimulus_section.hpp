// [[stimulus]]: what a test drives into a run, as part of the scenario: values on signals,
// frames on a bus, at given times or when a condition becomes true.
//
//   [[stimulus]]
//   name = "driver brakes"       # required, unique among the stimuli
//   kind = "set"                 # required: one of the kinds the modules registered
//   at = "2s"                    # an instant; or from = ... / until = ... (a window);
//                                # or when = "<condition>" (repeat = true: every time)
//   ...                          # the kind's own keys
//
// The kinds belong to the modules that own what they drive (the kernel registers set, step
// and ramp on signals, the bus module can-send), as the fault kinds do (fault_section.hpp):
// each registers a StimulusBuilder, which reads the entry's own keys, checks what they name
// (a name that is nothing is an error at load time, with the closest valid name) and puts
// the stimulus's run-time part, a Stimulus, in place with StimulusSection::install(). The
// section runs after every other section but [[fault]], so that a fault on a connection
// changes what the stimulus delivers; ports and connections exist only once every entry is
// built, so a builder that hits them works in a step given to when_connected().
//
// Order in the kernel: a signal stimulus acts at the commit of each macro step (before the
// components step at that time, so that every one of them sees it); a `when` condition is
// evaluated at every commit, after the connections copied their values, and a condition
// that becomes true at t_k starts its stimulus at t_k + macro step. Everything a stimulus
// does goes through the kernel's events, so a run is the same, bit for bit, every time.
//
// What a run shows: every stimulus has a StimulusRecord, which its implementation tells when
// it acts; summary.json "stimuli" -> name -> kind, target, applied, first_s, last_s.
#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "vecusim/activity_record.hpp"
#include "vecusim/component.hpp"
#include "vecusim/config.hpp"
#include "vecusim/expression.hpp"
#include "vecusim/kind_section.hpp"
#include "vecusim/scenario.hpp"
#include "vecusim/time.hpp"

namespace vecusim {

/// How often one stimulus acted, and when: macro steps for a signal, frames for a bus.
class StimulusRecord : public ActivityRecord {
 public:
  using ActivityRecord::ActivityRecord;
  void applied(TimePoint t) noexcept { note(t); }
};

/// The run-time part of one stimulus, owned by the run's StimulusReport.
class Stimulus {
 public:
  virtual ~Stimulus() = default;
  /// Once, as the run starts (the "stimuli" component's initialize(), with its context): a
  /// timed stimulus schedules what it does.
  virtual void start(ComponentContext& ctx) = 0;
  /// A stimulus with `when`: its condition became true at the commit one macro step before
  /// `start` (called from that commit, after the connections copied); it starts at `start`.
  /// With `repeat`, it may come again: the stimulus starts afresh.
  virtual void trigger(TimePoint start) = 0;
  /// Its condition became false again, after a trigger, at the commit one macro step
  /// before `end`. A stimulus that lasts while its condition holds ends at `end`.
  virtual void release(TimePoint /*end*/) {}
};

/// One [[stimulus]] entry, as its kind's builder gets it: the common keys read already.
struct StimulusEntry {
  const ConfigTable& table;  ///< the entry: the builder reads (and so marks) its own keys
  std::string name;
  std::string kind;
  /// `at`, or nothing; with it, `window` is [at, end of the run).
  std::optional<TimePoint> at;
  /// `at` or `from` (default: the start of the run) to `until` (default: the end).
  TimeWindow window;
  /// `when` is given: `at`, `from` and `until` are not (the section refuses them), and the
  /// stimulus waits for Stimulus::trigger().
  bool triggered = false;
  StimulusRecord& record;
};

/// Reads the kind's keys of `entry`, checks them against the system built so far and
/// installs the stimulus (StimulusSection::install). Throws vecusim::Error (bad_scenario)
/// located at the offending key.
using StimulusBuilder = std::function<void(const StimulusEntry& entry, BuildContext& ctx)>;

/// The component "stimuli": it holds the run's stimuli and their records, starts them,
/// evaluates their `when` conditions, writes the inputs without a source that stimuli
/// drive, and writes summary.json "stimuli".
class StimulusReport : public Component {
 public:
  StimulusReport() : Component("stimuli") {}
  std::string kind() const override { return "stimuli"; }
  void configure(ComponentContext& /*ctx*/) override {}
  void initialize(ComponentContext& ctx) override;
  void report(nlohmann::json& summary) const override;
  std::string summary_text() const override;

  StimulusRecord& add(std::string name, std::string kind, std::string target);
  const std::deque<StimulusRecord>& records() const noexcept { return records_; }

  /// The run-time part of the stimulus of `record` (one each).
  void install(StimulusRecord& record, std::unique_ptr<Stimulus> stimulus);
  /// Watches `condition` for the stimulus of `record`: trigger() when it becomes true (the
  /// first time only, unless `repeat`), release() when it becomes false after a trigger.
  void watch(StimulusRecord& record, Expression condition, bool repeat);
  bool installed(const StimulusRecord& record) const noexcept;

  /// For an input that nothing feeds: at every commit, before the connections copy, the
  /// input gets what `filter` makes of its initial value (several filters of one input in
  /// the order they were given, each from what the one before delivers, as on a connection).
  void write_unconnected(SignalId input, std::unique_ptr<ConnectionFilter> filter);

 private:
  struct Watched {
    Expression condition;
    bool repeat;
    bool was_true = false;
    bool fired = false;   // triggered once at least
    bool active = false;  // triggered and not released since
  };
  struct Installed {
    StimulusRecord* record;
    std::unique_ptr<Stimulus> stimulus;
    std::optional<Watched> watched;
  };
  struct Unconnected {
    SignalId input;
    std::vector<std::unique_ptr<ConnectionFilter>> chain;
  };

  void before_commit();
  void start_watching();
  void after_commit();

  std::deque<StimulusRecord> records_;  // a deque: the records' addresses stay valid
  std::vector<Installed> installed_;    // in the order of the entries
  std::vector<Unconnected> unconnected_;
  ComponentContext* ctx_ = nullptr;
};

class StimulusSection : public KindSection<StimulusBuilder> {
 public:
  std::string_view key() const override { return "stimulus"; }
  void begin(BuildContext& ctx) override;
  void build(const ConfigTable& entry, BuildContext& ctx) override;
  /// Runs the steps given to when_connected(), in the order they were given, then compiles
  /// the `when` conditions (the signals exist now).
  void connect(BuildContext& ctx) override;

  /// Puts the run-time part of the stimulus of `record` in place (in a builder or a step).
  void install(StimulusRecord& record, std::unique_ptr<Stimulus> stimulus);
  /// The component of this build's stimuli (there from the first entry on).
  StimulusReport& report() { return *report_; }

 private:
  struct Condition {
    ConfigTable table;  // a view of the scenario's document, which outlives the build
    StimulusRecord* record;
    bool repeat;
  };
  StimulusReport* report_ = nullptr;
  std::vector<Condition> conditions_;
};

}  // namespace vecusim
