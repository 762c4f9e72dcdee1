#include "vecusim/signal_checks.hpp"

#include <algorithm>
#include <cmath>
#include <deque>

#include <fmt/format.h>

#include "vecusim/kind_section.hpp"
#include "vecusim/system.hpp"

namespace vecusim {

std::vector<std::string> signal_names(const SignalStore& signals,
                                      std::initializer_list<const Expression*> expressions) {
  std::vector<std::string> names;
  for (const Expression* e : expressions)
    for (SignalId id : e->reads())
      if (std::find(names.begin(), names.end(), signals.info(id).name) == names.end())
        names.push_back(signals.info(id).name);
  return names;
}

namespace {

std::string window_text(const TimeWindow& w) {
  const std::string until =
      w.until == TimePoint::max() ? "the end of the run" : fmt::format("{} s", format_seconds(w.until));
  return fmt::format("from {} s to {}", format_seconds(w.from), until);
}

// always (expected = true) and never (expected = false): every run of steps where the
// condition is not what it should be is one violation, at its first step.
class Invariant final : public SampledCheck {
 public:
  Invariant(TimeWindow window, CheckRecord& record, Expression condition, bool expected)
      : SampledCheck(window, record), condition_(std::move(condition)), expected_(expected) {}

 private:
  void step(TimePoint t) override {
    ++steps_;
    const bool bad = condition_.holds() != expected_;
    if (bad && !in_violation_) {
      record().violated(
          t, fmt::format("{} ({})", expected_ ? "does not hold" : "holds", condition_.expression().values()));
      since_ = t;
    }
    if (in_violation_ && !bad) violated_for_ += t - since_;
    in_violation_ = bad;
    last_ = t;
  }
  void settle(std::optional<TimePoint> /*last*/) override {
    if (in_violation_) violated_for_ += last_ - since_;
    if (record().violations() > 0)
      record().set_measured(fmt::format("in violation for {} in all", format(violated_for_)));
    else
      record().set_measured(fmt::format("{} at all {} steps", expected_ ? "held" : "did not hold", steps_));
  }

  CachedCondition condition_;
  bool expected_;
  bool in_violation_ = false;
  TimePoint since_{}, last_{};
  Duration violated_for_{0};
  std::uint64_t steps_ = 0;
};

class Eventually final : public SampledCheck {
 public:
  Eventually(TimeWindow window, CheckRecord& record, Expression condition)
      : SampledCheck(window, record), condition_(std::move(condition)) {}

 private:
  void step(TimePoint t) override {
    if (!held_ && condition_.holds()) {
      held_ = t;
      record().set_measured(fmt::format("first held at {} s", format_seconds(t)));
    }
  }
  void settle(std::optional<TimePoint> last) override {
    if (held_) return;
    if (!last || *last < window().from) {
      record().error(fmt::format("the run ended before its window began ({})", window_text(window())));
      return;
    }
    record().violated(std::min(*last, window().until), fmt::format("never held {}", window_text(window())));
  }

  CachedCondition condition_;
  std::optional<TimePoint> held_;
};

// at: one evaluation, at the first step at or after the time.
class AtTime final : public SampledCheck {
 public:
  struct Value {
    double expected;
    double tolerance;
  };
  AtTime(TimePoint at, CheckRecord& record, Expression expression, std::optional<Value> value)
      : SampledCheck(TimeWindow{at, TimePoint::max()}, record),
        expression_(std::move(expression)),
        value_(std::move(value)) {}

 private:
  void step(TimePoint t) override {
    if (done_) return;
    done_ = true;
    if (!value_) {
      if (!expression_.holds()) record().violated(t, fmt::format("does not hold ({})", expression_.values()));
      return;
    }
    const double v = expression_.evaluate();
    const std::string measured =
        fmt::format("{} = {} (expected {} ± {})", expression_.text(), v, value_->expected, value_->tolerance);
    if (!(std::abs(v - value_->expected) <= value_->tolerance))
      record().violated(t, fmt::format("{}; {}", measured, expression_.values()));
    else
      record().set_measured(measured);
  }
  void settle(std::optional<TimePoint> last) override {
    if (!done_)
      record().error(fmt::format("the run ended{} before {} s",
                                 last ? fmt::format(" at {} s", format_seconds(*last)) : "",
                                 format_seconds(window().from)));
  }

  Expression expression_;
  std::optional<Value> value_;
  bool done_ = false;
};

// response: every step where the trigger becomes true starts a wait for the response;
// the response's first true step ends every wait pending then.
class Response final : public SampledCheck {
 public:
  Response(TimeWindow window, CheckRecord& record, Expression trigger, Expression response, Duration within,
           Duration hold)
      : SampledCheck(window, record),
        trigger_(std::move(trigger)),
        response_(std::move(response)),
        within_(within),
        hold_(hold) {}

 private:
  void step(TimePoint t) override {
    const bool triggered = trigger_.holds();
    if (triggered && !was_triggered_) {
      pending_.push_back({t, trigger_.expression().values()});
      ++triggers_;
    }
    was_triggered_ = triggered;
    // The response matters only to a trigger waiting for it or to a hold: not looked at else.
    if (pending_.empty() && !holding_since_) return;
    const bool responds = response_.holds();

    if (holding_since_ && !responds) {
      if (t - *holding_since_ < hold_)
        record().violated(t, fmt::format("the response held for {} only, not {} ({})", format(t - *holding_since_),
                                         format(hold_), response_.expression().values()));
      holding_since_.reset();
    }
    if (holding_since_ && t - *holding_since_ >= hold_) holding_since_.reset();

    // A wait longer than `within` is a violation, at its trigger, whether or not the
    // response comes now.
    while (!pending_.empty() && t - pending_.front().at > within_) {
      record().violated(pending_.front().at, fmt::format("no response within {} (at the trigger: {})", format(within_),
                                                         pending_.front().values));
      pending_.pop_front();
    }
    if (responds) {
      if (!pending_.empty() && hold_ > Duration::zero() && !holding_since_) holding_since_ = t;
      for (const Pending& p : pending_) {
        const Duration reaction = t - p.at;
        if (!worst_ || reaction > *worst_) {
          worst_ = reaction;
          worst_at_ = p.at;
        }
      }
      pending_.clear();
    }
  }

  void settle(std::optional<TimePoint> /*last*/) override {
    std::string text = fmt::format("{} trigger{}", triggers_, triggers_ == 1 ? "" : "s");
    if (worst_) text += fmt::format(", max reaction {} (trigger at {} s)", format(*worst_), format_seconds(worst_at_));
    if (!pending_.empty())
      text += fmt::format(", {} still waiting at the end of the run (first at {} s)", pending_.size(),
                          format_seconds(pending_.front().at));
    record().set_measured(std::move(text));
  }

  CachedCondition trigger_, response_;
  Duration within_, hold_;
  bool was_triggered_ = false;
  struct Pending {
    TimePoint at;
    std::string values;  // what the trigger read then, for the message
  };
  std::deque<Pending> pending_;  // triggers waiting for the response, oldest first
  std::optional<TimePoint> holding_since_;
  std::uint64_t triggers_ = 0;
  std::optional<Duration> worst_;
  TimePoint worst_at_{};
};

// Reads the entry's expression keys now (marking them), compiles them once the signals exist.
template <class Install>
void when_signals(CheckSection& section, const CheckEntry& entry, std::vector<std::string> keys, Install install) {
  for (const std::string& key : keys) (void)entry.table.get<std::string>(key);
  section.when_connected([table = entry.table, keys = std::move(keys), install, &record = entry.record,
                          window = entry.window](BuildContext& ctx) {
    std::vector<Expression> compiled;
    for (const std::string& key : keys) {
      auto e = compile_unless_left_out(table, key, ctx);
      if (!e) return;  // it reads a vECU whose code was not loaded (`vecusim check --no-load`)
      compiled.push_back(std::move(*e));
    }
    std::vector<std::string> reads;
    for (const Expression& e : compiled)
      for (std::string& name : signal_names(ctx.system.signals(), {&e}))
        if (std::find(reads.begin(), reads.end(), name) == reads.end()) reads.push_back(std::move(name));
    record.set_reads(std::move(reads));
    ctx.system.add_observer(install(window, record, std::move(compiled)));
  });
}

}  // namespace

void register_signal_check_kinds(CheckSection& section) {
  section.add_kind(
      "always", "condition holds at every step in the window", [&section](const CheckEntry& e, BuildContext&) {
        when_signals(section, e, {"condition"}, [](TimeWindow w, CheckRecord& r, std::vector<Expression> x) {
          return std::make_unique<Invariant>(w, r, std::move(x[0]), true);
        });
      });
  section.add_kind("never", "condition holds at no step in the window", [&section](const CheckEntry& e, BuildContext&) {
    when_signals(section, e, {"condition"}, [](TimeWindow w, CheckRecord& r, std::vector<Expression> x) {
      return std::make_unique<Invariant>(w, r, std::move(x[0]), false);
    });
  });
  section.add_kind("eventually", "condition holds at one step in the window at least",
                   [&section](const CheckEntry& e, BuildContext&) {
                     when_signals(section, e, {"condition"},
                                  [](TimeWindow w, CheckRecord& r, std::vector<Expression> x) {
                                    return std::make_unique<Eventually>(w, r, std::move(x[0]));
                                  });
                   });
  section.add_kind(
      "at", "at time `at`: condition holds, or value is expected ± tolerance",
      [&section](const CheckEntry& e, BuildContext&) {
        const ConfigTable& t = e.table;
        for (const char* key : {"from", "until"})
          if (t.has(key)) t.fail(key, "is no key of an 'at' check, which looks at one time: 'at'");
        const Duration at = t.get<Duration>("at");
        t.require(at >= Duration::zero(), "at", "must not be negative");
        const bool by_value = t.has("value");
        if (by_value == t.has("condition"))
          t.fail(by_value ? "condition" : "at",
                 by_value ? "and 'value' exclude each other" : "needs 'condition', or 'value' and 'expected'");
        std::optional<std::pair<double, double>> expected;
        if (by_value) {
          expected.emplace(t.get<double>("expected"), t.get_or<double>("tolerance", 0.0));
          t.require(std::isfinite(expected->first), "expected", "must be finite");
          t.require(expected->second >= 0.0, "tolerance", "must not be negative");
        }
        when_signals(section, e, {by_value ? "value" : "condition"},
                     [at, expected](TimeWindow, CheckRecord& r, std::vector<Expression> x) {
                       std::optional<AtTime::Value> value;
                       if (expected) value = AtTime::Value{expected->first, expected->second};
                       return std::make_unique<AtTime>(time_zero + at, r, std::move(x[0]), std::move(value));
                     });
      });
  section.add_kind("response", "whenever trigger becomes true, response is true within `within` (for `hold`)",
                   [&section](const CheckEntry& e, BuildContext&) {
                     const Duration within = e.table.get<Duration>("within");
                     e.table.require(within >= Duration::zero(), "within", "must not be negative");
                     const Duration hold = e.table.get_or<Duration>("hold", Duration::zero());
                     e.table.require(hold >= Duration::zero(), "hold", "must not be negative");
                     when_signals(section, e, {"trigger", "response"},
                                  [within, hold](TimeWindow w, CheckRecord& r, std::vector<Expression> x) {
                                    return std::make_unique<Response>(w, r, std::move(x[0]), std::move(x[1]), within,
                                                                      hold);
                                  });
                   });
}

}  // namespace vecusim
