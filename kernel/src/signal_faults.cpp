#include "vecusim/signal_faults.hpp"

#include <cmath>
#include <cstdint>
#include <memory>

#include <fmt/format.h>

#include "vecusim/error.hpp"
#include "vecusim/system.hpp"

namespace vecusim {
namespace {

// What a fault makes of its source's value while it is active.
struct Change {
  enum class Op : std::uint8_t { set, add, scale, noise };
  Op op;
  double a = 0;  // set: the value; add: the offset; scale: the gain; noise: the mean
  double b = 0;  // noise: the standard deviation

  double operator()(double v, RandomStream* random) const noexcept {
    switch (op) {
      case Op::set: return a;
      case Op::add: return v + a;
      case Op::scale: return v * a;
      case Op::noise: return v + random->normal(a, b);
    }
    return v;
  }
};

class SignalFault final : public ConnectionFilter {
 public:
  SignalFault(const Kernel& kernel, Duration macro_step, FaultWindow window, SignalType type, Change change,
              RandomStream* random, FaultRecord& record)
      : kernel_(kernel),
        macro_step_(macro_step),
        window_(window),
        type_(type),
        change_(change),
        random_(random),
        record_(record) {}

  std::uint64_t deliver(std::uint64_t bits) noexcept override {
    const TimePoint now = kernel_.now();
    if (!window_.contains(now)) return bits;
    const std::uint64_t changed =
        type_ == SignalType::real
            ? to_bits(change_(from_bits<double>(bits), random_))
            : to_bits(round_to_integer(change_(static_cast<double>(from_bits<std::int64_t>(bits)), random_)));
    if (changed != bits) count(now);
    return changed;
  }

 private:
  // Once per macro step: under Gauss-Seidel a step can deliver several times.
  void count(TimePoint now) noexcept {
    const std::int64_t step = now.time_since_epoch() / macro_step_;
    if (step == last_step_) return;
    last_step_ = step;
    record_.fired(now);
  }

  const Kernel& kernel_;
  Duration macro_step_;
  FaultWindow window_;
  SignalType type_;
  Change change_;
  RandomStream* random_;  // signal-noise only: the fault's own stream
  FaultRecord& record_;
  std::int64_t last_step_ = -1;
};

double finite(const ConfigTable& entry, std::string_view key, double value) {
  entry.require(std::isfinite(value), key, "must be a finite number");
  return value;
}

struct SignalKind {
  const char* name;
  const char* description;
  Change (*read)(const ConfigTable& entry);  // the kind's own keys
};

const SignalKind signal_kinds[] = {
    {"signal-stuck", "signal reads `value`",
     [](const ConfigTable& e) {
       return Change{Change::Op::set, e.get<double>("value")};
     }},
    {"signal-offset", "signal reads its source's value plus `offset`",
     [](const ConfigTable& e) {
       return Change{Change::Op::add, finite(e, "offset", e.get<double>("offset"))};
     }},
    {"signal-gain", "signal reads its source's value times `gain`",
     [](const ConfigTable& e) {
       return Change{Change::Op::scale, finite(e, "gain", e.get<double>("gain"))};
     }},
    {"signal-noise", "signal reads its source's value plus a normal draw (`stddev`, `mean` = 0)",
     [](const ConfigTable& e) {
       const double stddev = finite(e, "stddev", e.get<double>("stddev"));
       e.require(stddev >= 0, "stddev", "must not be negative");
       return Change{Change::Op::noise, finite(e, "mean", e.get_or<double>("mean", 0.0)), stddev};
     }},
    {"signal-dropout", "signal reads `value` (default 0), as from a lost line",
     [](const ConfigTable& e) {
       return Change{Change::Op::set, e.get_or<double>("value", 0.0)};
     }},
};

struct Pending {
  ConfigTable table;  // a view of the scenario's document, which outlives the build
  std::string signal;
  Change change;
  FaultWindow window;
  std::string stream;
  FaultRecord* record;
};

// Puts the fault on the connection into its input, once every connection is made.
void install(const Pending& p, BuildContext& ctx) {
  if (ctx.names_left_out(p.signal)) return;  // its ports are not known
  SignalStore& signals = ctx.system.signals();
  const auto id = signals.find(p.signal);
  if (!id) p.table.fail("signal", fmt::format("cannot be faulted: {}", signals.why_not_a_signal(p.signal)));
  const PortInfo& port = signals.info(*id);
  if (port.direction == PortDirection::output) {
    std::string fed;
    for (const SignalStore::Connection& c : signals.connections())
      if (c.from == *id) fed += fmt::format("{}'{}'", fed.empty() ? "" : ", ", signals.info(c.to).name);
    p.table.fail("signal",
                 fmt::format("is '{}', an output; a signal fault changes what an input receives: name {}", p.signal,
                             fed.empty() ? "a connected input" : "an input it feeds (" + fed + ")"));
  }
  const auto source = signals.source_of(*id);
  if (!source)
    p.table.fail("signal",
                 fmt::format("is '{}', an input that nothing is connected to: there is no value to change", p.signal));
  if (port.type == SignalType::boolean)
    p.table.fail("signal",
                 fmt::format("is '{}', a boolean signal; signal faults change real and integer signals", p.signal));
  if (port.type == SignalType::integer && p.change.op == Change::Op::set && !std::isfinite(p.change.a))
    p.table.fail("value", fmt::format("must be a finite number for the integer signal '{}'", p.signal));

  p.record->set_target(fmt::format("{} (from {})", p.signal, signals.info(*source).name));
  RandomStream* random = p.change.op == Change::Op::noise ? &ctx.system.kernel().random(p.stream) : nullptr;
  signals.add_filter(*id, std::make_unique<SignalFault>(ctx.system.kernel(), ctx.system.options().macro_step, p.window,
                                                        port.type, p.change, random, *p.record));
}

}  // namespace

void register_signal_fault_kinds(FaultSection& section) {
  for (const SignalKind& kind : signal_kinds)
    section.add_kind(kind.name, kind.description, [&section, read = kind.read](const FaultEntry& e, BuildContext&) {
      Pending p{e.table, e.table.get<std::string>("signal"), {}, e.window, e.stream, &e.record};
      p.change = read(e.table);
      e.record.set_target(p.signal);
      section.when_connected([p = std::move(p)](BuildContext& ctx) { install(p, ctx); });
    });
}

}  // namespace vecusim
