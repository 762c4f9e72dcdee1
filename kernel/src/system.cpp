#include "vecusim/system.hpp"

#include <algorithm>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "vecusim/config.hpp"
#include "vecusim/error.hpp"

namespace vecusim {

// ---- ComponentContext -------------------------------------------------------------------

ComponentContext::ComponentContext(System& system, OwnerId owner, std::string component_name)
    : system_(&system), kernel_(&system.kernel_), owner_(owner), name_(std::move(component_name)) {}

Duration ComponentContext::macro_step() const noexcept { return system_->options_.macro_step; }
SignalStore& ComponentContext::signals() noexcept { return system_->signals_; }
ResultFiles* ComponentContext::results() noexcept { return system_->results_; }

void ComponentContext::fail_at_finish(std::string message) {
  if (!system_->finish_failure_) system_->finish_failure_ = std::move(message);
}

void ComponentContext::add_unconnectable(std::string_view port, std::string reason) {
  system_->signals_.add_unconnectable(fmt::format("{}.{}", name_, port), std::move(reason));
}

SignalId ComponentContext::add_port(std::string_view port, SignalType type, PortDirection direction,
                                    std::uint64_t initial, std::string unit) {
  if (system_->configured_)
    throw Error(errc::model_failed, fmt::format("{}: port '{}' declared after configuration", name_, port));
  return system_->signals_.add(fmt::format("{}.{}", name_, port), type, direction, initial, std::move(unit));
}

void ComponentContext::set_stepped() {
  // Contexts sit at their component's position.
  system_->wants_step_[system_->index_.find(name_)->second] = true;
}

Component* ComponentContext::find(std::string_view component) const noexcept { return system_->find(component); }

WallClockWatchdog& ComponentContext::watchdog() noexcept { return system_->watchdog_; }

RandomStream& ComponentContext::random(std::string_view name) {
  return system_->kernel_.random(fmt::format("{}/{}", name_, name));
}

void ComponentContext::trace(std::string_view what) {
  system_->kernel_.trace().record(now(), name_, what);
  for (auto& o : system_->observers_) o.observer->event(now(), name_, what);
}

// ---- System -----------------------------------------------------------------------------

System::System(SystemOptions options)
    : options_(std::move(options)), kernel_(options_.seed), signals_(options_.coupling) {
  if (options_.macro_step <= Duration::zero())
    throw Error(errc::bad_value, fmt::format("macro step must be positive, not {}", format(options_.macro_step)));
  if (options_.record.interval != Duration::zero() &&
      (options_.record.interval < Duration::zero() ||
       options_.record.interval % options_.macro_step != Duration::zero()))
    throw Error(errc::bad_value, fmt::format("record interval {} is not a positive multiple of the macro step {}",
                                             format(options_.record.interval), format(options_.macro_step)));
}

System::~System() = default;

Component& System::add(std::unique_ptr<Component> component) {
  if (configured_) throw Error(errc::model_failed, "components must be added before configure()");
  if (component->name().empty() || component->name().find('.') != std::string::npos)
    throw Error(errc::bad_scenario,
                fmt::format("component name '{}' must be non-empty and must not contain '.'", component->name()));
  if (!index_.emplace(component->name(), components_.size()).second)
    throw Error(errc::bad_scenario, fmt::format("component name '{}' is used twice", component->name()));
  const OwnerId owner = kernel_.add_owner(component->name());
  contexts_.push_back(std::make_unique<ComponentContext>(*this, owner, component->name()));
  wants_step_.push_back(false);
  components_.push_back(std::move(component));
  return *components_.back();
}

Component* System::find(std::string_view name) const noexcept {
  const auto it = index_.find(name);
  return it == index_.end() ? nullptr : components_[it->second].get();
}

namespace {

// Runs one lifecycle stage of a component, so that whatever it throws names the component.
template <class F>
void in_stage(const Component& c, TimePoint now, F&& f) {
  try {
    f();
  } catch (const Error& e) {
    if (e.sim_time()) throw;
    throw Error::in_component(c.name(), now, e.what(), static_cast<errc>(e.code().value()));
  } catch (const std::exception& e) {
    throw Error::in_component(c.name(), now, e.what());
  }
}

}  // namespace

void System::configure() {
  if (configured_) return;
  for (std::size_t i = 0; i < components_.size(); ++i)
    in_stage(*components_[i], kernel_.now(), [&] { components_[i]->configure(*contexts_[i]); });
  configured_ = true;
}

std::optional<std::string> System::connect(std::string_view from, std::string_view to) {
  const auto a = signals_.find(from);
  if (!a) return signals_.why_not_a_signal(from);
  const auto b = signals_.find(to);
  if (!b) return signals_.why_not_a_signal(to);
  return signals_.connect(*a, *b);
}

std::vector<std::string> System::step_sequence() const {
  std::vector<std::string> names;
  std::vector<bool> placed(components_.size(), false);
  for (const std::string& n : options_.step_order)
    if (const auto it = index_.find(n); it != index_.end() && wants_step_[it->second] && !placed[it->second]) {
      names.push_back(n);
      placed[it->second] = true;
    }
  for (std::size_t i = 0; i < components_.size(); ++i)
    if (wants_step_[i] && !placed[i]) names.push_back(components_[i]->name());
  return names;
}

Observer& System::add_observer(std::unique_ptr<Observer> observer, Duration interval) {
  if (initialized_) throw Error(errc::model_failed, "observers must be added before initialize()");
  if (interval == Duration::zero()) interval = options_.macro_step;
  if (interval < Duration::zero() || interval % options_.macro_step != Duration::zero())
    throw Error(errc::bad_value, fmt::format("observer interval {} is not a positive multiple of the macro step {}",
                                             format(interval), format(options_.macro_step)));
  const bool sampled = observer->samples();
  observers_.push_back({std::move(observer), interval, {}, sampled});
  return *observers_.back().observer;
}

void System::flush_recordings() noexcept {
  for (auto& o : observers_) o.observer->flush();
  if (results_) results_->flush();
}

void System::initialize(ResultFiles* results) {
  if (!configured_) configure();
  if (initialized_) return;
  results_ = results;
  for (const std::string& n : options_.step_order) {
    Component* c = find(n);
    if (c == nullptr) throw Error(errc::bad_scenario, fmt::format("order names '{}', which is not a component", n));
  }
  for (const std::string& n : step_sequence()) stepped_.push_back(find(n));

  for (auto& o : observers_) o.observer->start(*this);

  // The trace hash takes the outputs' samples (inputs only repeat them) in name order, for
  // the same reason.
  sample_order_.clear();
  for (std::uint32_t i = 0; i < signals_.size(); ++i)
    if (signals_.info(SignalId{i}).direction == PortDirection::output) sample_order_.push_back(i);
  std::sort(sample_order_.begin(), sample_order_.end(), [&](std::uint32_t a, std::uint32_t b) {
    return signals_.info(SignalId{a}).name < signals_.info(SignalId{b}).name;
  });

  for (std::size_t i = 0; i < components_.size(); ++i)
    in_stage(*components_[i], kernel_.now(), [&] { components_[i]->initialize(*contexts_[i]); });
  kernel_.schedule_at(kernel_.now(), Phase::commit, Callback::member<&System::on_commit>(this));
  if (!stepped_.empty()) kernel_.schedule_at(kernel_.now(), Phase::step, Callback::member<&System::on_step>(this));
  initialized_ = true;
}

void System::on_commit() {
  const TimePoint now = kernel_.now();
  signals_.commit();
  kernel_.trace().add_gathered(TraceHash::Tag::samples, now, signals_.all_bits(), sample_order_);
  // The next sampling time of each observer, not a division per observer and step: commits
  // come at every multiple of the macro step, and an interval is one of those.
  for (auto& o : observers_)
    if (o.sampled && now >= o.next) {
      o.next = now + o.interval;
      o.observer->sample(now, signals_);
    }
  kernel_.schedule_at(now + options_.macro_step, Phase::commit, Callback::member<&System::on_commit>(this));
}

void System::on_step() {
  const TimePoint now = kernel_.now();
  for (Component* c : stepped_) in_stage(*c, now, [&] { c->step(now, options_.macro_step); });
  kernel_.schedule_at(now + options_.macro_step, Phase::step, Callback::member<&System::on_step>(this));
}

Kernel::RunResult System::run_until(TimePoint stop) {
  if (!initialized_) initialize(results_);
  return kernel_.run_until(stop);
}

void System::finish() noexcept {
  if (finished_) return;
  finished_ = true;
  for (std::size_t i = 0; i < components_.size(); ++i) components_[i]->finish(*contexts_[i]);
  for (auto& o : observers_) o.observer->finish();
}

void System::report(nlohmann::json& summary) const {
  for (const auto& c : components_) c->report(summary);
}

std::string System::summary_text() const {
  std::string text;
  for (const auto& c : components_) text += c->summary_text();
  return text;
}

}  // namespace vecusim
