// A scripted vehicle's speed over time: piecewise linear between breakpoints, held before
// the first and after the last one. The position is the exact integral of that speed
// (trapezoids between breakpoints), computed in closed form at any time: it accumulates no
// integration error and does not depend on the macro step.
#pragma once

#include <vector>

namespace vecusim::plants {

class SpeedProfile {
 public:
  /// A constant speed.
  explicit SpeedProfile(double speed_mps);
  /// `time_s` strictly increasing, as many speeds (>= 0) as times. Throws vecusim::Error
  /// (errc::bad_value) otherwise.
  SpeedProfile(std::vector<double> time_s, std::vector<double> speed_mps);

  // After the last breakpoint (for a constant speed: always) inline, as traffic models ask
  // every vehicle at every macro step.
  double speed_mps(double t) const noexcept {
    if (t >= t_.back()) return v_.back();
    return speed_before_end(t);
  }
  /// Distance travelled from t = 0 to `t` >= 0.
  double distance_m(double t) const noexcept {
    if (t >= t_.back()) return distance_.back() + v_.back() * (t - t_.back());
    return distance_before_end(t);
  }

 private:
  std::size_t segment(double t) const noexcept;  // last breakpoint <= t, or 0
  double speed_before_end(double t) const noexcept;
  double distance_before_end(double t) const noexcept;

  std::vector<double> t_;
  std::vector<double> v_;
  std::vector<double> distance_;  // distance from t = 0 to each breakpoint (negative before 0)
};

}  // namespace vecusim::plants
