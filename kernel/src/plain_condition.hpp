// The commonest shape of a check's condition, evaluated without muparser: comparisons of a
// signal or a number (with an added or subtracted number) joined by and / or,
//
//   brakes.request_fl_nm >= 0 and brakes.request_rl_nm >= 0
//   recuperation.request_nm <= recuperation.available_nm + 1e-9
//
// muparser evaluates any expression through its general bytecode loop, about 20 ns in a
// run; this shape takes a few. Its value is muparser's: a comparison is 1 or 0, `and`
// binds tighter than `or`, NaN compares false. Anything else (parentheses, functions,
// arithmetic between signals, not) is muparser's alone.
#pragma once

#include <functional>
#include <optional>
#include <string_view>
#include <vector>

namespace vecusim::detail {

class PlainCondition {
 public:
  /// The condition, when `text` has the plain shape; `read_of` gives the index of a signal's
  /// value for a name (nullopt: no signal of that name, so not this shape).
  static std::optional<PlainCondition> parse(std::string_view text,
                                             const std::function<std::optional<int>(std::string_view)>& read_of);

  /// Its value (1 or 0) with the signals' values `values`, by the indices read_of() gave.
  template <class Values>
  double evaluate(const Values& values) const noexcept {
    for (const auto& all : any_of_) {
      bool holds = true;
      for (const Comparison& c : all)
        if (!(holds = c.holds(c.a.value(values), c.b.value(values)))) break;
      if (holds) return 1.0;
    }
    return 0.0;
  }

 private:
  struct Operand {
    int read = -1;  // the value's index, or -1 for a number
    double number = 0.0;
    double offset = 0.0;
    template <class Values>
    double value(const Values& values) const noexcept {
      return (read >= 0 ? values[static_cast<std::size_t>(read)].value : number) + offset;
    }
  };
  enum class Compare : unsigned char { lt, le, gt, ge, eq, ne };
  struct Comparison {
    Operand a, b;
    Compare op;
    bool holds(double x, double y) const noexcept {
      switch (op) {
        case Compare::lt: return x < y;
        case Compare::le: return x <= y;
        case Compare::gt: return x > y;
        case Compare::ge: return x >= y;
        case Compare::eq: return x == y;
        case Compare::ne: return x != y;
      }
      return false;
    }
  };
  std::vector<std::vector<Comparison>> any_of_;  // or of ands
};

}  // namespace vecusim::detail
