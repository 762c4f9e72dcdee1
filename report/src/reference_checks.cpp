#include "vecusim/report/reference_checks.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <variant>

#include <fmt/format.h>

#include "vecusim/error.hpp"
#include "vecusim/expression.hpp"
#include "vecusim/kind_section.hpp"
#include "vecusim/report/run_signals.hpp"
#include "vecusim/signal_checks.hpp"
#include "vecusim/system.hpp"

namespace vecusim::report {
namespace {

// One column of a recorded run, read forward in time.
class RecordedColumn {
 public:
  RecordedColumn(SignalTable table, std::size_t column, std::string name)
      : table_(std::move(table)), column_(column), name_(std::move(name)) {}

  /// The value at `t` (times only grow from call to call); nullopt past the last row.
  std::optional<double> at(TimePoint t) {
    const auto& time = table_.time;
    while (row_ + 1 < time.size() && time[row_ + 1] <= t) ++row_;
    if (time.empty() || t < time.front() || t > time.back()) return std::nullopt;
    const auto& v = table_.columns[column_];
    if (time[row_] == t || row_ + 1 == time.size()) return v[row_];
    const double f = to_seconds(t - time[row_]) / to_seconds(time[row_ + 1] - time[row_]);
    return v[row_] + f * (v[row_ + 1] - v[row_]);
  }
  const std::string& name() const noexcept { return name_; }
  const SignalTable& table() const noexcept { return table_; }

 private:
  SignalTable table_;
  std::size_t column_;
  std::string name_;
  std::size_t row_ = 0;
};

class Within final : public SampledCheck {
 public:
  using Reference = std::variant<Expression, RecordedColumn>;
  Within(TimeWindow window, CheckRecord& record, Expression value, Reference reference, double tolerance,
         double relative)
      : SampledCheck(window, record),
        value_(std::move(value)),
        reference_(std::move(reference)),
        tolerance_(tolerance),
        relative_(relative) {}

 private:
  void step(TimePoint t) override {
    if (failed_) return;
    const double v = value_.evaluate();
    std::optional<double> r;
    if (auto* e = std::get_if<Expression>(&reference_))
      r = e->evaluate();
    else
      r = std::get<RecordedColumn>(reference_).at(t);
    if (!r) {
      const SignalTable& table = std::get<RecordedColumn>(reference_).table();
      record().error(fmt::format("the reference run {} has no row at {} s (it ends at {} s)", table.file.string(),
                                 format_seconds(t), table.time.empty() ? "0" : format_seconds(table.time.back())));
      failed_ = true;
      return;
    }
    const double delta = std::abs(v - *r);
    const double band = tolerance_ + relative_ * std::abs(*r);
    if (!seen_ || !(delta <= worst_)) {  // NaN is the worst
      worst_ = delta;
      worst_at_ = t;
    }
    seen_ = true;
    const bool outside = !(delta <= band);
    if (outside && !outside_)
      record().violated(t, fmt::format("|{} - reference| = {:.6g} > {:.6g} (reference {:.6g}; {})", value_.text(),
                                       delta, band, *r, value_.values()));
    outside_ = outside;
  }
  void settle(std::optional<TimePoint> /*last*/) override {
    if (seen_) record().set_measured(fmt::format("max |difference| {:.6g} at {} s", worst_, format_seconds(worst_at_)));
  }

  Expression value_;
  Reference reference_;
  double tolerance_, relative_;
  bool outside_ = false, failed_ = false, seen_ = false;
  double worst_ = 0.0;
  TimePoint worst_at_{};
};

}  // namespace

void register_reference_check_kinds(CheckSection& section) {
  section.add_kind(
      "within", "signal stays within tolerance (+ relative) of a reference: an expression or a recorded run's column",
      [&section](const CheckEntry& e, BuildContext&) {
        const ConfigTable& t = e.table;
        const std::string signal = t.get<std::string>("signal");
        const double tolerance = t.get_or<double>("tolerance", 0.0);
        const double relative = t.get_or<double>("relative", 0.0);
        t.require(std::isfinite(tolerance) && tolerance >= 0.0, "tolerance", "must be finite and not negative");
        t.require(std::isfinite(relative) && relative >= 0.0, "relative", "must be finite and not negative");
        if (!t.has("tolerance") && !t.has("relative")) t.fail("needs 'tolerance', 'relative' or both: the band");
        const bool recorded = t.has("reference_run");
        if (recorded == t.has("reference"))
          t.fail(recorded ? "reference" : "signal",
                 recorded ? "and 'reference_run' exclude each other: name one"
                          : "needs 'reference' (an expression) or 'reference_run' (a run folder) to compare with");
        std::shared_ptr<RecordedColumn> column;  // shared: the step is copied, the table is not
        if (recorded) {
          const auto dir = t.get_path("reference_run");
          const std::string name = t.get_or<std::string>("reference_signal", signal);
          SignalTable table;
          try {
            table = read_run_signals(dir);
          } catch (const Error& error) {
            t.fail("reference_run", fmt::format("cannot be read: {}", error.what()));
          }
          const auto index = table.column(name);
          if (!index) {
            std::string hint;
            if (auto near = closest_match(name, table.names)) hint = fmt::format("; did you mean '{}'?", *near);
            t.fail(t.has("reference_signal") ? "reference_signal" : "signal",
                   fmt::format("'{}' is no signal of the reference run {}{}", name, table.file.string(), hint));
          }
          column = std::make_shared<RecordedColumn>(std::move(table), *index, name);
        } else {
          (void)t.get<std::string>("reference");
        }
        section.when_connected(
            [t, column, tolerance, relative, &record = e.record, window = e.window](BuildContext& ctx) {
              auto compiled = compile_unless_left_out(t, "signal", ctx);
              if (!compiled) return;  // it reads a vECU whose code was not loaded (`vecusim check --no-load`)
              Expression value = std::move(*compiled);
              std::vector<std::string> reads = signal_names(ctx.system.signals(), {&value});
              std::optional<Within::Reference> reference;
              if (column) {
                reads.push_back(fmt::format("reference {}", column->name()));
                reference.emplace(std::in_place_type<RecordedColumn>, std::move(*column));
              } else {
                auto compiled_reference = compile_unless_left_out(t, "reference", ctx);
                if (!compiled_reference) return;
                Expression r = std::move(*compiled_reference);
                for (std::string& n : signal_names(ctx.system.signals(), {&r}))
                  if (std::find(reads.begin(), reads.end(), n) == reads.end()) reads.push_back(std::move(n));
                reference.emplace(std::in_place_type<Expression>, std::move(r));
              }
              record.set_reads(std::move(reads));
              ctx.system.add_observer(std::make_unique<Within>(window, record, std::move(value), std::move(*reference),
                                                               tolerance, relative));
            });
      });
}

}  // namespace vecusim::report
