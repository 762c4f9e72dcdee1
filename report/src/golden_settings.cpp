#include "vecusim/report/golden_settings.hpp"

#include <cmath>

#include <fmt/format.h>

namespace vecusim::report {

double GoldenSettings::tolerance_of(std::string_view signal) const {
  const auto it = signal_tolerances.find(signal);
  return it == signal_tolerances.end() ? tolerance : it->second;
}

GoldenSettings read_golden_settings(const ConfigTable& golden) {
  GoldenSettings s;
  s.tolerance = golden.get_or<double>("tolerance", 0.0);
  golden.require(s.tolerance >= 0 && std::isfinite(s.tolerance), "tolerance", "must be a number not below 0");
  const bool frames_given = golden.has("frames");
  s.compare_frames = golden.choice("frames", {"exact", "ignore"}, 0) == 0;
  if (const auto t = golden.get_optional<Duration>("frame_time_tolerance")) {
    golden.require(!frames_given, "frame_time_tolerance",
                   "and 'frames' exclude each other: frames are compared exactly, ignored, or with this tolerance "
                   "on their times");
    golden.require(*t >= Duration::zero(), "frame_time_tolerance", "must not be negative");
    s.frame_time_tolerance = *t;
  }
  if (const auto signals = golden.optional_table("signals")) {
    for (const auto& [key, value] : signals->raw()) {
      const std::string name(key.str());
      if (value.is_table())
        signals->fail(name, fmt::format("is a table: write a signal's name in quotes (\"{}.port\" = 0.01), as a "
                                        "bare dotted key makes tables",
                                        name));
      const double tolerance = signals->get<double>(name);
      signals->require(tolerance >= 0 && std::isfinite(tolerance), name, "must be a number not below 0");
      s.signal_tolerances.emplace(name, tolerance);
    }
    signals->finish();
  }
  golden.finish();
  return s;
}

GoldenSettings read_golden_settings(const Scenario& scenario) {
  const ConfigTable root = scenario.root();
  const auto golden = root.optional_table("golden");
  return golden ? read_golden_settings(*golden) : GoldenSettings{};
}

namespace {

class GoldenSection final : public SectionBuilder {
 public:
  std::string_view key() const override { return "golden"; }
  void build(const ConfigTable& entry, BuildContext& /*ctx*/) override { (void)read_golden_settings(entry); }
};

}  // namespace

std::unique_ptr<SectionBuilder> golden_section() { return std::make_unique<GoldenSection>(); }

}  // namespace vecusim::report
