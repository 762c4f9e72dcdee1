// For the tests of the [[check]] kinds: a built system run to its stop time with its check
// records and summary, the build error of a scenario, and a [[check]] entry as text.
#pragma once

#include <functional>
#include <memory>
#include <ostream>
#include <stdexcept>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "vecusim/check_section.hpp"
#include "vecusim/error.hpp"
#include "vecusim/system.hpp"

namespace vecusim {
// Times print as seconds, verdicts as words in failure messages (found by ADL).
inline void PrintTo(TimePoint t, std::ostream* out) { *out << format_seconds(t) << " s"; }
inline void PrintTo(Verdict v, std::ostream* out) { *out << to_string(v); }
}  // namespace vecusim

namespace vecusim::check_test {

class CheckedRun {
 public:
  /// `before` sees the system before it initializes (to add an observer).
  CheckedRun(std::unique_ptr<System> system, TimePoint stop, const std::function<void(System&)>& before = {})
      : system_(std::move(system)) {
    if (before) before(*system_);
    system_->initialize();
    system_->run_until(stop);
    system_->finish();
    system_->report(summary_);
  }
  const CheckRecord& record(const std::string& name) const {
    for (const CheckRecord& r : report().records())
      if (r.name() == name) return r;
    throw std::runtime_error("no check " + name);
  }
  const CheckReport& report() const { return dynamic_cast<const CheckReport&>(*system_->find("checks")); }
  const nlohmann::json& summary() const { return summary_; }
  System& system() const { return *system_; }

 private:
  std::unique_ptr<System> system_;
  nlohmann::json summary_;
};

/// The message of the input error `build()` throws, or "no error".
template <class Build>
std::string error_of(Build&& build) {
  try {
    build();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), errc::bad_scenario) << e.what();
    return e.what();
  }
  return "no error";
}

inline std::string check(const std::string& name, const std::string& kind, const std::string& keys) {
  return fmt::format("[[check]]\nname = \"{}\"\nkind = \"{}\"\n{}\n", name, kind, keys);
}

}  // namespace vecusim::check_test
