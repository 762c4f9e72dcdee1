#include "vecusim/plants/speed_profile.hpp"

#include <cmath>

#include "check.hpp"

namespace vecusim::plants {

SpeedProfile::SpeedProfile(double speed_mps) : t_{0.0}, v_{speed_mps}, distance_{0.0} {
  detail::check(std::isfinite(speed_mps) && speed_mps >= 0.0, "speed_mps", "must be finite and not negative");
}

SpeedProfile::SpeedProfile(std::vector<double> time_s, std::vector<double> speed_mps)
    : t_(std::move(time_s)), v_(std::move(speed_mps)) {
  using detail::check;
  check(!t_.empty(), "profile_time_s", "needs at least one point");
  check(t_.size() == v_.size(), "profile_speed_mps", "needs as many values as profile_time_s");
  for (std::size_t i = 0; i < t_.size(); ++i) {
    check(std::isfinite(t_[i]), "profile_time_s", "must hold finite numbers");
    check(std::isfinite(v_[i]) && v_[i] >= 0.0, "profile_speed_mps", "must hold finite speeds >= 0");
    if (i > 0) check(t_[i] > t_[i - 1], "profile_time_s", "must be strictly increasing");
  }
  // Distances from the first breakpoint, then shifted so that t = 0 is the origin.
  distance_.resize(t_.size());
  distance_[0] = 0.0;
  for (std::size_t i = 1; i < t_.size(); ++i)
    distance_[i] = distance_[i - 1] + 0.5 * (v_[i - 1] + v_[i]) * (t_[i] - t_[i - 1]);
  const double at_zero = distance_m(0.0);
  for (double& d : distance_) d -= at_zero;
}

std::size_t SpeedProfile::segment(double t) const noexcept {
  std::size_t i = 0;
  while (i + 1 < t_.size() && t_[i + 1] <= t) ++i;
  return i;
}

double SpeedProfile::speed_before_end(double t) const noexcept {
  if (t <= t_.front()) return v_.front();
  const std::size_t i = segment(t);
  return v_[i] + (v_[i + 1] - v_[i]) * (t - t_[i]) / (t_[i + 1] - t_[i]);
}

double SpeedProfile::distance_before_end(double t) const noexcept {
  if (t <= t_.front()) return distance_.front() + v_.front() * (t - t_.front());
  const std::size_t i = segment(t);
  return distance_[i] + 0.5 * (v_[i] + speed_mps(t)) * (t - t_[i]);
}

}  // namespace vecusim::plants
