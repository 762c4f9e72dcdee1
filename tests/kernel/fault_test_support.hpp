// Scenarios with [[fault]] entries, built from TOML text and run, for the fault tests: a
// builder with the basic models, two test models and the [[fault]] section with the signal
// kinds; a run records the bits of chosen signals at every commit.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "vecusim/error.hpp"
#include "vecusim/fault_section.hpp"
#include "vecusim/plants/basic_models.hpp"
#include "vecusim/scenario.hpp"
#include "vecusim/signal_faults.hpp"

namespace vecusim::fault_test {

// Writes `value` once, at initialization: under Gauss-Seidel nothing delivers it again but
// the commits.
class Hold final : public Component {
 public:
  Hold(std::string name, const ConfigTable& p) : Component(std::move(name)), value_(p.get_or<double>("value", 0.0)) {}
  std::string kind() const override { return "hold"; }
  void configure(ComponentContext& ctx) override { y_ = ctx.output<double>("y"); }
  void initialize(ComponentContext&) override { y_.write(value_); }

 private:
  double value_;
  Output<double> y_;
};

// Inputs of every type, read by nobody: what a fault can be put on.
class Sink final : public Component {
 public:
  Sink(std::string name, const ConfigTable&) : Component(std::move(name)) {}
  std::string kind() const override { return "sink"; }
  void configure(ComponentContext& ctx) override {
    ctx.input<double>("u");
    ctx.input<std::int64_t>("n");
    ctx.input<bool>("b");
  }
};

// Builds scenarios as the command line does, with the [[fault]] section last.
class Builder {
 public:
  Builder() {
    plants::register_basic_models(builder_.models());
    builder_.models().add("hold", "writes value once", [](const std::string& n, const ConfigTable& p) {
      return std::unique_ptr<Component>(std::make_unique<Hold>(n, p));
    });
    builder_.models().add("sink", "inputs u, n, b", [](const std::string& n, const ConfigTable& p) {
      return std::unique_ptr<Component>(std::make_unique<Sink>(n, p));
    });
    auto faults = std::make_unique<FaultSection>();
    section_ = faults.get();
    register_signal_fault_kinds(*faults);
    builder_.add_section(std::move(faults));
  }
  FaultSection& section() { return *section_; }

  std::unique_ptr<System> build(const std::string& text) { return builder_.build(Scenario::parse(text, "bad.toml")); }
  /// The build's error message, or "no error".
  std::string error(const std::string& text) {
    try {
      build(text);
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), errc::bad_scenario) << e.what();
      return e.what();
    }
    return "no error";
  }

 private:
  ScenarioBuilder builder_;
  FaultSection* section_ = nullptr;
};

// Every commit's value of some signals, as the components saw them.
struct Run {
  std::unique_ptr<System> system;
  std::vector<TimePoint> times;
  std::map<std::string, std::vector<std::uint64_t>> bits;  // by signal name, one per commit
  std::vector<std::vector<std::uint64_t>> all;             // every slot, one row per commit

  std::vector<double> real(const std::string& signal) const {
    std::vector<double> out;
    for (std::uint64_t b : bits.at(signal)) out.push_back(from_bits<double>(b));
    return out;
  }
  std::vector<std::int64_t> integer(const std::string& signal) const {
    std::vector<std::int64_t> out;
    for (std::uint64_t b : bits.at(signal)) out.push_back(from_bits<std::int64_t>(b));
    return out;
  }
};

class Recorder final : public Observer {
 public:
  Recorder(Run& run, std::vector<std::string> signals) : run_(run), signals_(std::move(signals)) {}
  void sample(TimePoint t, const SignalStore& store) override {
    run_.times.push_back(t);
    for (const std::string& s : signals_) run_.bits[s].push_back(store.bits(*store.find(s)));
    run_.all.emplace_back(store.all_bits().begin(), store.all_bits().end());
  }

 private:
  Run& run_;
  std::vector<std::string> signals_;
};

/// Builds `text`, records `signals` at every commit and runs to [simulation] stop_time.
inline Run run(const std::string& text, const std::vector<std::string>& signals) {
  Builder builder;
  Run r;
  const Scenario scenario = Scenario::parse(text, "run.toml");
  r.system = builder.build(text);
  r.system->add_observer(std::make_unique<Recorder>(r, signals));
  r.system->initialize();
  r.system->run_until(ScenarioBuilder::read_simulation(scenario).stop_time);
  r.system->finish();
  return r;
}

/// The record of the fault `name` of a built system.
inline const FaultRecord& record(const System& system, const std::string& name) {
  const auto* report = dynamic_cast<const FaultReport*>(system.find("faults"));
  if (report == nullptr) throw std::runtime_error("no fault report");
  for (const FaultRecord& r : report->records())
    if (r.name() == name) return r;
  throw std::runtime_error("no fault " + name);
}

}  // namespace vecusim::fault_test
