// System: a kernel, the signal store and the components of one scenario, and the
// co-simulation master that drives them at the macro step.
//
// At every macro-step boundary t_k = k * macro_step the system schedules
//   (t_k, Phase::commit): under Jacobi, connections copy outputs to inputs; every signal
//                         sample goes into the trace hash; the observers whose interval
//                         t_k is on get sample(t_k) (the recorders of signals.csv and
//                         signals.mf4 among them, vecusim/observer.hpp);
//   (t_k, Phase::step):   every stepped component gets step(t_k, macro_step), in declaration
//                         order (Jacobi: the order cannot matter) or in the declared
//                         Gauss-Seidel order.
// Between the two, events of other phases at t_k run (bus deliveries, vECU tasks).
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "vecusim/component.hpp"
#include "vecusim/kernel.hpp"
#include "vecusim/observer.hpp"
#include "vecusim/wall_clock_watchdog.hpp"
#include "vecusim/results.hpp"
#include "vecusim/signal.hpp"

namespace vecusim {

/// What a scenario asks to record of its signals ([simulation.outputs]); the recorders that
/// do it are observers of the recording layer (vecusim/recording/signal_recorders.hpp).
struct RecordOptions {
  /// Row interval of signals.csv and signals.mf4; zero means every macro step. A multiple
  /// of the macro step.
  Duration interval{0};
  /// Signals to write, by "component.port"; empty means every connected output, by name.
  std::vector<std::string> signals;
  /// Write signals.csv at all.
  bool enabled = true;
  /// Write signals.mf4 (ASAM MDF 4, the signals' binary values; see vecusim/recording/mf4.hpp).
  bool mf4 = false;
};

struct SystemOptions {
  Duration macro_step = std::chrono::milliseconds(1);
  Coupling coupling = Coupling::jacobi;
  std::uint64_t seed = 0;
  /// Gauss-Seidel order of stepped components, by name; those not named step after them
  /// in declaration order.
  std::vector<std::string> step_order;
  RecordOptions record;
};

class System {
 public:
  explicit System(SystemOptions options);
  ~System();
  System(const System&) = delete;
  System& operator=(const System&) = delete;

  /// Adds a component; names are unique (throws vecusim::Error bad_scenario otherwise).
  Component& add(std::unique_ptr<Component> component);
  template <class C, class... Args>
  C& emplace(Args&&... args) {
    return static_cast<C&>(add(std::make_unique<C>(std::forward<Args>(args)...)));
  }
  Component* find(std::string_view name) const noexcept;
  const std::vector<std::unique_ptr<Component>>& components() const noexcept { return components_; }

  /// Stage 1: every component declares its ports.
  void configure();
  /// Stage 2: joins "a.out" to "b.in"; returns the reason when it cannot.
  std::optional<std::string> connect(std::string_view from, std::string_view to);
  /// Adds an observer (before initialize()); it gets sample() at every macro step, or at
  /// every multiple of `interval` (a positive multiple of the macro step). Observers are
  /// called in the order they were added.
  Observer& add_observer(std::unique_ptr<Observer> observer, Duration interval = Duration::zero());

  /// Stage 3: start values and first events. `results` may be null (no files written).
  void initialize(ResultFiles* results = nullptr);
  /// Runs to `stop`; see Kernel::run_until.
  Kernel::RunResult run_until(TimePoint stop);
  /// For a process about to end abnormally (a plug-in crashed it): what the observers
  /// buffer goes to their files, so that the run's signals so far are on disk. Best effort;
  /// never throws.
  void flush_recordings() noexcept;
  /// Stage 5, once; never throws. A component that fails there says so through
  /// ComponentContext::fail_at_finish(); finish_failure() then holds its message.
  void finish() noexcept;
  const std::optional<std::string>& finish_failure() const noexcept { return finish_failure_; }
  /// Stage 6: each component's section of summary.json.
  void report(nlohmann::json& summary) const;
  std::string summary_text() const;

  Kernel& kernel() noexcept { return kernel_; }
  const Kernel& kernel() const noexcept { return kernel_; }
  SignalStore& signals() noexcept { return signals_; }
  const SignalStore& signals() const noexcept { return signals_; }
  const SystemOptions& options() const noexcept { return options_; }
  ResultFiles* results() noexcept { return results_; }

  /// The names of the stepped components, in the order they step.
  std::vector<std::string> step_sequence() const;

 private:
  friend class ComponentContext;
  struct Observed {
    std::unique_ptr<Observer> observer;
    Duration interval;
    TimePoint next{};  // its next sampling time: time zero, then every interval
    bool sampled = true;
  };
  void on_commit();
  void on_step();

  SystemOptions options_;
  WallClockWatchdog watchdog_;  // before the components: its thread ends after they are gone
  Kernel kernel_;
  SignalStore signals_;
  std::vector<std::unique_ptr<Component>> components_;
  std::map<std::string, std::size_t, std::less<>> index_;  // name -> position in components_
  std::vector<std::unique_ptr<ComponentContext>> contexts_;
  std::vector<bool> wants_step_;
  std::vector<Component*> stepped_;
  std::vector<Observed> observers_;
  std::vector<std::uint32_t> sample_order_;  // slots by signal name, for the trace hash
  ResultFiles* results_ = nullptr;
  std::optional<std::string> finish_failure_;
  bool configured_ = false;
  bool initialized_ = false;
  bool finished_ = false;
};

}  // namespace vecusim
