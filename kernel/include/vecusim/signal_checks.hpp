// The [[check]] kinds over signals, evaluated at every macro step, in the commit phase, on
// the values every component sees at that step (an Observer each, observer.hpp):
//
//   always      condition                          holds at every step in the window
//   never       condition                          holds at no step in the window
//   eventually  condition                          holds at one step in the window at least
//   at          at, condition | value + expected (+ tolerance)   at the first step at or after `at`
//   response    trigger, response, within (+ hold) whenever the trigger becomes true, the
//                                                  response is true within `within` (and stays
//                                                  true for `hold`)
//
// A condition is an Expression (expression.hpp), compiled once when the scenario is built and
// evaluated only at the steps where a signal it reads changed: a check over slow signals
// costs a comparison of bits per step. A violation of `always` (`never`) is a run of steps
// where the condition does not hold (holds): it is counted once, at its first step, with the
// values read there. The keys and what each kind reports are in kernel/README.md, "Checks".
#pragma once

#include <memory>

#include "vecusim/check_section.hpp"
#include "vecusim/expression.hpp"
#include "vecusim/observer.hpp"

namespace vecusim {

/// always, never, eventually, at and response.
void register_signal_check_kinds(CheckSection& section);

/// A condition's value at a step, evaluated again only when a signal it reads changed.
class CachedCondition {
 public:
  explicit CachedCondition(Expression expression) : expression_(std::move(expression)) {}
  bool holds() {
    if (const auto v = expression_.evaluate_if_changed()) holds_ = *v != 0.0;
    return holds_;
  }
  const Expression& expression() const noexcept { return expression_; }

 private:
  Expression expression_;
  bool holds_ = false;
};

/// The names of the signals `expressions` read, each once, for CheckRecord::set_reads().
std::vector<std::string> signal_names(const SignalStore& signals, std::initializer_list<const Expression*> expressions);

}  // namespace vecusim
