// [[check]]: what a run must do, checked while it runs, which makes a scenario a test case.
//
//   [[check]]
//   name = "friction demand never negative"   # required, unique among the checks
//   kind = "always"                           # required: one of the kinds the modules registered
//   condition = "brakes.friction_torque_demand_nm >= 0"
//   from = "1s"                               # default: the start of the run
//   until = "60s"                             # default: the end of the run
//
// Each check ends with a verdict: pass, fail (with its first violation's time and values,
// and the number of violations) or error (it could not be evaluated, as an `at` check whose
// time the run never reached). The run's verdict is the worst of its checks'.
//
// The kinds belong to the modules that own what they look at, as the fault kinds do
// (fault_section.hpp): the kernel registers the kinds over signals (always, never,
// eventually, at, response; signal_checks.hpp), the bus module those over frames, the vECU
// host those over tasks. A kind's builder reads the entry's own keys, checks what they name
// (a name that is nothing is an error at load time, located in the file, with the closest
// valid name) and installs what evaluates it. Signals exist only once every section is
// built, so a builder that reads them does its work in a step given to when_connected().
//
// What a run shows: summary.json "verdict" and "checks" (a list, in the order of the
// entries: name, kind, verdict, message, violations, first_violation_s, violation_times_s,
// reads), and the summary table of `vecusim run`.
#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "vecusim/component.hpp"
#include "vecusim/config.hpp"
#include "vecusim/kind_section.hpp"
#include "vecusim/observer.hpp"
#include "vecusim/scenario.hpp"
#include "vecusim/time.hpp"

namespace vecusim {

/// Ordered from best to worst: a run's verdict is the largest of its checks'.
enum class Verdict : std::uint8_t { pass, fail, error };
std::string_view to_string(Verdict verdict) noexcept;

/// What one check found. Its evaluator reports violations as they happen and settles the
/// rest at the end of the run (settle()).
class CheckRecord {
 public:
  /// Violation times kept for summary.json and the report's marks; the count goes on.
  static constexpr std::size_t max_recorded_violations = 100;

  CheckRecord(std::string name, std::string kind) : name_(std::move(name)), kind_(std::move(kind)) {}

  const std::string& name() const noexcept { return name_; }
  const std::string& kind() const noexcept { return kind_; }

  /// A violation at `t`; `what` says it (with the values read) the first time.
  void violated(TimePoint t, std::string_view what);
  /// The check could not be evaluated; the first reason is kept.
  void error(std::string why);
  /// What was measured, for every verdict ("max reaction 12 ms"), said after the rest.
  void set_measured(std::string text) { measured_ = std::move(text); }
  /// The signals (or frames, tasks) it reads, for the report.
  void set_reads(std::vector<std::string> reads) { reads_ = std::move(reads); }

  Verdict verdict() const noexcept;
  /// "at 1.234 s: brakes.x = -3 Nm (2 violations)", "why", or the measurement.
  std::string message() const;
  std::uint64_t violations() const noexcept { return violations_; }
  std::optional<TimePoint> first_violation() const noexcept {
    return violations_ > 0 ? std::optional<TimePoint>(times_.front()) : std::nullopt;
  }
  const std::vector<TimePoint>& violation_times() const noexcept { return times_; }
  const std::vector<std::string>& reads() const noexcept { return reads_; }
  const std::string& measured() const noexcept { return measured_; }

 private:
  std::string name_, kind_;
  std::uint64_t violations_ = 0;
  std::vector<TimePoint> times_;
  std::string first_;
  std::optional<std::string> error_;
  std::string measured_;
  std::vector<std::string> reads_;
};

/// What evaluates a check at every macro step, in the commit phase (an Observer, added by
/// the kind's builder with System::add_observer): step() gets the steps in the check's
/// window only, settle() the time of the last step the run made (nullopt when it made none),
/// after the run ended and before the report.
class SampledCheck : public Observer {
 public:
  /// `each_step` false: a check that sees what it needs otherwise (frames as they end) and
  /// only settles; it costs nothing at the macro steps, and settle() gets the run's end.
  SampledCheck(TimeWindow window, CheckRecord& record, bool each_step = true)
      : window_(window), record_(record), each_step_(each_step) {}

  bool samples() const final { return each_step_; }
  void start(const System& system) final { system_ = &system; }
  void sample(TimePoint t, const SignalStore& /*signals*/) final {
    last_ = t;
    if (window_.contains(t)) step(t);
  }
  void finish() final { settle(each_step_ ? last_ : run_end()); }

 protected:
  virtual void step(TimePoint /*t*/) {}
  virtual void settle(std::optional<TimePoint> /*last*/) {}
  const TimeWindow& window() const noexcept { return window_; }
  CheckRecord& record() noexcept { return record_; }

 private:
  std::optional<TimePoint> run_end() const;

  TimeWindow window_;
  CheckRecord& record_;
  bool each_step_;
  const System* system_ = nullptr;
  std::optional<TimePoint> last_;
};

/// One [[check]] entry, as its kind's builder gets it: the common keys read already.
struct CheckEntry {
  const ConfigTable& table;  ///< the entry: the builder reads (and so marks) its own keys
  std::string name;
  std::string kind;
  TimeWindow window;  ///< `from` and `until`; a kind that has no window refuses them itself
  CheckRecord& record;
};

/// Reads the kind's keys of `entry`, checks them against the system built so far and
/// installs what evaluates the check. Throws vecusim::Error (bad_scenario) located at the
/// offending key.
using CheckBuilder = std::function<void(const CheckEntry& entry, BuildContext& ctx)>;

/// The component that holds the run's CheckRecords and writes summary.json "checks" and
/// "verdict". Evaluators that need the end of the run to decide (eventually, a pending
/// response) settle in their finish(), which runs before report().
class CheckReport : public Component {
 public:
  CheckReport() : Component("checks") {}
  std::string kind() const override { return "checks"; }
  void configure(ComponentContext& /*ctx*/) override {}
  void report(nlohmann::json& summary) const override;
  std::string summary_text() const override;

  CheckRecord& add(std::string name, std::string kind);
  const std::deque<CheckRecord>& records() const noexcept { return records_; }
  Verdict verdict() const noexcept;

 private:
  std::deque<CheckRecord> records_;  // a deque: the records' addresses stay valid
};

class CheckSection : public KindSection<CheckBuilder> {
 public:
  std::string_view key() const override { return "check"; }
  void begin(BuildContext& ctx) override;
  void build(const ConfigTable& entry, BuildContext& ctx) override;

 private:
  CheckReport* report_ = nullptr;  // made by the first entry of a build
};

}  // namespace vecusim
