#include "vecusim/signal_stimuli.hpp"

#include <cmath>
#include <cstdint>
#include <memory>

#include <fmt/format.h>

#include "vecusim/error.hpp"
#include "vecusim/system.hpp"

namespace vecusim {
namespace {

std::uint64_t bits_of(double v, SignalType type) noexcept {
  return type == SignalType::integer ? to_bits(round_to_integer(v)) : to_bits(v);
}

double value_of(std::uint64_t bits, SignalType type) noexcept {
  return type == SignalType::integer ? static_cast<double>(from_bits<std::int64_t>(bits)) : from_bits<double>(bits);
}

enum class Shape : std::uint8_t { set, ramp };

// What a ramp's filter took as its start value (the value it received when the ramp
// started), and for which start.
struct Capture {
  std::uint64_t start = UINT64_MAX;
  double value = 0;
};

// What one stimulus delivers over time, shared by the filters that put it on its signal's
// connections. A trigger moves its window.
class Profile final : public Stimulus {
 public:
  struct Spec {
    Shape shape;
    SignalType type;
    std::uint64_t set_bits;             // set: the value, in the signal's type
    std::optional<double> start_value;  // ramp: given, or what the signal holds at the start
    double end_value;                   // ramp
    TimeWindow window;                  // when it is active: a ramp, until the end of the run
    TimePoint ramp_end;                 // ramp: the end of its slope (`until`)
    std::optional<Duration> duration;   // triggered: how long from the trigger (nothing: forever)
  };

  Profile(Spec spec, Duration macro_step, StimulusRecord& record)
      : spec_(spec), macro_step_(macro_step), record_(record) {}

  void start(ComponentContext& /*ctx*/) override {}

  void trigger(TimePoint start) override {
    const Duration length = spec_.duration.value_or(Duration::max());
    const bool forever = !spec_.duration || start > TimePoint::max() - length;
    if (spec_.shape == Shape::ramp) {
      spec_.window = {start, TimePoint::max()};
      spec_.ramp_end = start + length;  // a ramp always has a duration
    } else {
      spec_.window = {start, forever ? TimePoint::max() : start + length};
    }
    ++starts_;
  }

  std::uint64_t deliver(TimePoint now, std::uint64_t incoming, Capture& capture) noexcept {
    if (!spec_.window.contains(now)) return incoming;
    count(now);
    if (spec_.shape == Shape::set) return spec_.set_bits;
    if (capture.start != starts_) {
      capture.start = starts_;
      capture.value = spec_.start_value ? *spec_.start_value : value_of(incoming, spec_.type);
    }
    if (now >= spec_.ramp_end) return bits_of(spec_.end_value, spec_.type);
    const double share = static_cast<double>((now - spec_.window.from).count()) /
                         static_cast<double>((spec_.ramp_end - spec_.window.from).count());
    return bits_of(capture.value + (spec_.end_value - capture.value) * share, spec_.type);
  }

 private:
  // Once per macro step: under Gauss-Seidel a step can deliver several times, and an output
  // delivers to each input it feeds.
  void count(TimePoint now) noexcept {
    const std::int64_t step = now.time_since_epoch() / macro_step_;
    if (step == last_step_) return;
    last_step_ = step;
    record_.applied(now);
  }

  Spec spec_;
  Duration macro_step_;
  StimulusRecord& record_;
  std::int64_t last_step_ = -1;
  std::uint64_t starts_ = 0;  // triggers so far: a ramp's filters take a new start value at each
};

class StimulusFilter final : public ConnectionFilter {
 public:
  StimulusFilter(const Kernel& kernel, Profile& profile) : kernel_(kernel), profile_(profile) {}
  std::uint64_t deliver(std::uint64_t bits) noexcept override {
    return profile_.deliver(kernel_.now(), bits, capture_);
  }

 private:
  const Kernel& kernel_;
  Profile& profile_;
  Capture capture_;  // per connection: each input's own start value
};

// An entry as read at build time; its signal is resolved once every connection is made.
struct Pending {
  ConfigTable table;  // a view of the scenario's document, which outlives the build
  std::string signal;
  Profile::Spec spec;
  bool value_is_bool = false;  // set, step: `value = true/false`
  bool flag = false;
  double number = 0;
  StimulusRecord* record;
};

double finite(const ConfigTable& t, std::string_view key, double value) {
  t.require(std::isfinite(value), key, "must be a finite number");
  return value;
}

Duration positive(const ConfigTable& t, std::string_view key) {
  const Duration d = t.get<Duration>(key);
  t.require(d > Duration::zero(), key, "must be above 0");
  return d;
}

// `value`: a number, or true / false for a boolean signal (checked once the signal is known).
void read_value(const StimulusEntry& e, Pending& p) {
  const toml::node* node = e.table.raw().get("value");
  p.value_is_bool = node != nullptr && node->is_boolean();
  if (p.value_is_bool)
    p.flag = e.table.get<bool>("value");
  else
    p.number = e.table.get<double>("value");
}

Pending read_set(const StimulusEntry& e, bool step) {
  const ConfigTable& t = e.table;
  Pending p{t, t.get<std::string>("signal"), {}, false, false, 0, &e.record};
  p.spec.shape = Shape::set;
  p.spec.window = e.window;
  if (step) {
    for (const char* key : {"from", "until"})
      if (t.has(key))
        t.fail(key,
               "is no key of a step, which holds its value from 'at' to the end of the run (a window is "
               "kind = \"set\")");
    if (!e.triggered) (void)t.get<Duration>("at");  // required: "missing key 'at'"
  } else if (e.triggered) {
    if (t.has("duration")) p.spec.duration = positive(t, "duration");
  } else if (t.has("duration")) {
    t.fail("duration", "is the length of a stimulus with 'when'; a window ends at 'until'");
  }
  if (e.triggered) p.spec.window = {TimePoint::max(), TimePoint::max()};  // until its trigger
  read_value(e, p);
  return p;
}

Pending read_ramp(const StimulusEntry& e) {
  const ConfigTable& t = e.table;
  Pending p{t, t.get<std::string>("signal"), {}, false, false, 0, &e.record};
  p.spec.shape = Shape::ramp;
  if (const auto start = t.get_optional<double>("start_value")) p.spec.start_value = finite(t, "start_value", *start);
  p.spec.end_value = finite(t, "end_value", t.get<double>("end_value"));
  if (e.triggered) {
    p.spec.duration = positive(t, "duration");
    p.spec.window = {TimePoint::max(), TimePoint::max()};
  } else {
    if (e.at) t.fail("at", "is no key of a ramp, which needs a window: 'from' and 'until'");
    for (const char* key : {"from", "until"})
      if (!t.has(key))
        t.fail(fmt::format("a ramp needs 'from' and 'until' (or 'when' and 'duration'): '{}' is missing", key));
    if (t.has("duration")) t.fail("duration", "is the length of a ramp with 'when'; a window ends at 'until'");
    p.spec.window = {e.window.from, TimePoint::max()};  // it holds its end value after `until`
    p.spec.ramp_end = e.window.until;
  }
  return p;
}

// Checks the value against the signal's type and puts the stimulus on its connections, once
// every connection is made.
void install(Pending p, StimulusSection& section, BuildContext& ctx) {
  if (ctx.names_left_out(p.signal)) return;  // its ports are not known
  SignalStore& signals = ctx.system.signals();
  const auto id = signals.find(p.signal);
  if (!id) p.table.fail("signal", fmt::format("cannot be driven: {}", signals.why_not_a_signal(p.signal)));
  const PortInfo& port = signals.info(*id);
  p.spec.type = port.type;
  if (port.type == SignalType::boolean) {
    if (p.spec.shape == Shape::ramp)
      p.table.fail("signal", fmt::format("is '{}', a boolean signal; a ramp drives real and integer signals (a "
                                         "boolean one takes kind = \"set\" or \"step\")",
                                         p.signal));
    if (!p.value_is_bool)
      p.table.fail("value", fmt::format("must be true or false for the boolean signal '{}'", p.signal));
    p.spec.set_bits = to_bits(p.flag);
  } else if (p.spec.shape == Shape::set) {
    if (p.value_is_bool)
      p.table.fail("value",
                   fmt::format("is a boolean, but '{}' is a {} signal: give a number", p.signal, to_string(port.type)));
    if (port.type == SignalType::integer && !std::isfinite(p.number))
      p.table.fail("value", fmt::format("must be a finite number for the integer signal '{}'", p.signal));
    p.spec.set_bits = bits_of(p.number, port.type);
  }

  Kernel& kernel = ctx.system.kernel();
  auto profile = std::make_unique<Profile>(p.spec, ctx.system.options().macro_step, *p.record);
  if (port.direction == PortDirection::output) {
    std::string fed;
    for (const SignalStore::Connection& c : signals.connections())
      if (c.from == *id) fed += fmt::format("{}{}", fed.empty() ? "" : ", ", signals.info(c.to).name);
    if (fed.empty())
      p.table.fail("signal",
                   fmt::format("is '{}', an output that feeds no input: a stimulus there reaches nothing", p.signal));
    for (const SignalStore::Connection& c : signals.connections())
      if (c.from == *id) signals.add_filter(c.to, std::make_unique<StimulusFilter>(kernel, *profile));
    p.record->set_target(fmt::format("{} (output, to {})", p.signal, fed));
  } else if (const auto source = signals.source_of(*id)) {
    signals.add_filter(*id, std::make_unique<StimulusFilter>(kernel, *profile));
    p.record->set_target(fmt::format("{} (input, from {})", p.signal, signals.info(*source).name));
  } else {
    section.report().write_unconnected(*id, std::make_unique<StimulusFilter>(kernel, *profile));
    p.record->set_target(fmt::format("{} (input without source)", p.signal));
  }
  section.install(*p.record, std::move(profile));
}

template <class Read>
StimulusBuilder builder(StimulusSection& section, Read read) {
  return [&section, read](const StimulusEntry& e, BuildContext&) {
    Pending p = read(e);
    e.record.set_target(p.signal);
    section.when_connected([p = std::move(p), &section](BuildContext& ctx) { install(p, section, ctx); });
  };
}

}  // namespace

void register_signal_stimulus_kinds(StimulusSection& section) {
  section.add_kind("set", "signal reads `value` in the window (`at`, `from`, `until`; with `when`: `duration`)",
                   builder(section, [](const StimulusEntry& e) { return read_set(e, false); }));
  section.add_kind("step", "signal reads `value` from `at` (or the trigger) to the end of the run",
                   builder(section, [](const StimulusEntry& e) { return read_set(e, true); }));
  section.add_kind("ramp",
                   "signal goes linearly from `start_value` to `end_value` from `from` to `until` (with `when`: "
                   "`duration`), then holds `end_value`",
                   builder(section, read_ramp));
}

}  // namespace vecusim
