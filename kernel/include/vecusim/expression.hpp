// Expressions over signals, for the conditions of checks and stimuli:
//
//   brakes.friction_torque_demand_nm >= 0
//   abs(sil.brake_torque_fl_nm - mil.brake_torque_fl_nm) <= 0.2 and not ego.standstill
//
// Names are signals ("component.port", as the SignalStore knows them), `true` and `false`;
// numbers; + - * / ^, comparisons (< <= > >= == !=), `and` / `&&`, `or` / `||`, `not` / `!`,
// `?:`; functions abs, min, max, sign, sqrt, exp, log, sin, cos and the others of muparser
// (the library that compiles and evaluates them, muparser.beltoforion.de). A boolean signal
// reads 1 or 0, an integer one its value as a double; a condition holds when its value is
// not 0.
//
// Compiled once, when the scenario is built. Comparisons of signals and numbers joined by
// and / or are evaluated directly, any other expression by muparser's bytecode. It reads the signals' values from the
// store when asked, so an expression is bound to the store it was compiled against.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "vecusim/config.hpp"
#include "vecusim/signal.hpp"

namespace vecusim {

class Expression {
 public:
  /// Why an expression cannot be compiled, and where in its text (a byte offset).
  struct Problem {
    std::size_t offset = 0;
    std::string message;  ///< "no signal 'x'; did you mean 'y'?", "unexpected end of the expression"
  };

  /// Compiles `text` against the signals of `signals`. Throws Error (bad_value) with the
  /// problem's message; compile_at() says where.
  Expression(std::string_view text, const SignalStore& signals);
  ~Expression();
  Expression(Expression&&) noexcept;
  Expression& operator=(Expression&&) noexcept;

  /// Names that are no signal of the store but stand for one whose ports are not known
  /// (a vECU's, when its code is not loaded): accepted, so that the rest is still checked.
  using NameFilter = std::function<bool(std::string_view name)>;

  /// The problem of `text`, if it has one: every name must be a signal of `signals` (or
  /// one that `stands_for_signal` accepts).
  static std::optional<Problem> problem(std::string_view text, const SignalStore& signals,
                                        const NameFilter& stands_for_signal = {});

  /// The value with the signals' values now.
  double evaluate() const {
    update();
    return value();
  }
  bool holds() const { return evaluate() != 0.0; }

  /// The value, when a signal it reads holds other bits than at the last evaluation (and
  /// at the first); nullopt otherwise. For a check that evaluates only when its inputs change:
  /// inline, so that a step where nothing changed costs a comparison per signal read.
  std::optional<double> evaluate_if_changed() const {
    if (!update()) return std::nullopt;
    return value();
  }

  /// The signals it reads, each once, in the order they first appear.
  std::span<const SignalId> reads() const noexcept;

  const std::string& text() const noexcept;
  /// The values it reads now, for a message: "brakes.x = 12.5 Nm, ego.v = 3".
  std::string values() const;

 private:
  // One signal it reads, all that an evaluation touches together: muparser reads `value`.
  struct Read {
    std::uint32_t slot;
    SignalType type;
    std::uint64_t bits;  // what `value` was made of
    double value;
  };
  struct Impl;

  // Reads the signals; whether any differs from what the values were made of.
  bool update() const noexcept {
    bool changed = !seen_;
    seen_ = true;
    const auto all = signals_->all_bits();
    for (Read& r : reads_) {
      const std::uint64_t b = all[r.slot];
      if (b != r.bits) [[unlikely]] {
        r.bits = b;
        r.value = r.type == SignalType::real      ? from_bits<double>(b)
                  : r.type == SignalType::integer ? static_cast<double>(from_bits<std::int64_t>(b))
                                                  : (b != 0 ? 1.0 : 0.0);
        changed = true;
      }
    }
    return changed;
  }
  double value() const;

  mutable std::vector<Read> reads_;  // sized once: muparser keeps the values' addresses
  const SignalStore* signals_ = nullptr;
  mutable bool seen_ = false;  // the values are those of the signals at some time
  std::unique_ptr<Impl> impl_;
};

/// Compiles the expression of `entry`'s key `key` (a string). A problem is a located error
/// (bad_scenario) that points into the string where it can (at its first character
/// otherwise): "file:12:17: error: [[check]] 'x': key 'condition': no signal ...".
Expression compile_at(const ConfigTable& entry, std::string_view key, const SignalStore& signals);
/// The same, for a build that left components out: a name `stands_for_signal` accepts is
/// taken as a signal, and an expression that reads one is checked but not compiled (nullopt).
std::optional<Expression> compile_at(const ConfigTable& entry, std::string_view key, const SignalStore& signals,
                                     const Expression::NameFilter& stands_for_signal);

}  // namespace vecusim
