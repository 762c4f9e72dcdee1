// Expressions: the value of conditions of the plain shape (evaluated without muparser) and of
// others (muparser's), against the same formula written in C++, over a grid of values with
// NaN among them; `and` binds tighter than `or` in both.
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "vecusim/expression.hpp"
#include "vecusim/signal.hpp"

namespace vecusim {
namespace {

struct Case {
  std::string text;
  std::function<bool(double, double, std::int64_t)> truth;
};

TEST(Expression, PlainAndGeneralShapesGiveTheFormulasValue) {
  SignalStore store;
  const SignalId a = store.add("m.a", SignalType::real, PortDirection::output, 0);
  const SignalId b = store.add("m.b", SignalType::real, PortDirection::output, 0);
  const SignalId n = store.add("m.n", SignalType::integer, PortDirection::output, 0);
  const std::vector<Case> cases = {
      // plain
      {"m.a >= 0", [](double x, double, std::int64_t) { return x >= 0; }},
      {"m.a <= m.b + 1e-9", [](double x, double y, std::int64_t) { return x <= y + 1e-9; }},
      {"m.a < -2.5", [](double x, double, std::int64_t) { return x < -2.5; }},
      {"m.a - 1 == m.b", [](double x, double y, std::int64_t) { return x - 1 == y; }},
      {"m.a != m.b and m.n > 2 or m.a > 3",
       [](double x, double y, std::int64_t k) { return (x != y && k > 2) || x > 3; }},
      {"m.a > 3 or m.b < 0 && m.n == 1", [](double x, double y, std::int64_t k) { return x > 3 || (y < 0 && k == 1); }},
      {"m.n >= true", [](double, double, std::int64_t k) { return k >= 1; }},
      // muparser's
      {"not (m.a > 1) and abs(m.b) <= 2",
       [](double x, double y, std::int64_t) { return !(x > 1) && std::abs(y) <= 2; }},
      {"m.a * 2 > m.b", [](double x, double y, std::int64_t) { return x * 2 > y; }},
      {"max(m.a, m.b) - min(m.a, m.b) < 1",
       [](double x, double y, std::int64_t) { return std::max(x, y) - std::min(x, y) < 1; }},
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<double> values = {-3.0, -2.5, 0.0, 1e-10, 1.0, 2.0, 3.0, 3.5, nan};
  for (const Case& c : cases) {
    const Expression e(c.text, store);
    for (double x : values)
      for (double y : values)
        for (std::int64_t k : {0, 1, 2, 3}) {
          store.write(a, x);
          store.write(b, y);
          store.write(n, k);
          // muparser's min/max of NaN differ from std's: its NaN cases are left out.
          if ((std::isnan(x) || std::isnan(y)) && c.text.find("max(") != std::string::npos) continue;
          EXPECT_EQ(e.holds(), c.truth(x, y, k)) << c.text << " with a = " << x << ", b = " << y << ", n = " << k;
        }
  }
}

TEST(Expression, EvaluatesAgainOnlyWhenASignalItReadsChanged) {
  SignalStore store;
  const SignalId a = store.add("m.a", SignalType::real, PortDirection::output, 0);
  store.add("m.other", SignalType::real, PortDirection::output, 0);
  const Expression e("m.a > 1", store);
  EXPECT_EQ(e.evaluate_if_changed(), std::optional<double>(0.0));  // the first time: a value
  EXPECT_EQ(e.evaluate_if_changed(), std::nullopt);
  store.write(*store.find("m.other"), 5.0);
  EXPECT_EQ(e.evaluate_if_changed(), std::nullopt);  // not read
  store.write(a, 2.0);
  EXPECT_EQ(e.evaluate_if_changed(), std::optional<double>(1.0));
  EXPECT_EQ(e.values(), "m.a = 2");
}

}  // namespace
}  // namespace vecusim
