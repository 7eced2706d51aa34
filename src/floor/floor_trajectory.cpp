#include "energy_dwa_local_planner/floor/floor_trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "energy_dwa_local_planner/common/invalid_input.hpp"

namespace edwa {

FloorTrajectory::FloorTrajectory(std::vector<PathSample> samples, const SpeedProfile& profile)
    : samples_(std::move(samples)), qdot_(profile.qdot), t_(profile.t_s) {
  if (!profile.feasible) throw InvalidInput("floor trajectory: profile", "infeasible (" + profile.reason + ")", "a feasible profile");
  if (samples_.empty() || qdot_.size() != samples_.size() || t_.size() != samples_.size())
    throw InvalidInput("floor trajectory: profile", std::to_string(qdot_.size()) + " speeds and " + std::to_string(t_.size()) +
                           " times for " + std::to_string(samples_.size()) + " samples",
                       "one speed and one time per sample, at least one sample");
  arc_.assign(samples_.size(), 0.0);
  for (std::size_t i = 1; i < samples_.size(); ++i) {
    if (!(t_[i] >= t_[i - 1])) throw InvalidInput("floor trajectory: t_s[" + std::to_string(i) + "]", formatNumber(t_[i]), "not decreasing");
    arc_[i] = arc_[i - 1] + std::hypot(samples_[i].x_m - samples_[i - 1].x_m, samples_[i].y_m - samples_[i - 1].y_m);
  }
}

TrajectoryPoint FloorTrajectory::at(double t_s) const {
  if (!(t_s > t_.front())) return {startPose(), {}};
  if (!(t_s < t_.back())) return {endPose(), {}};
  // The step i -> j that holds t (j the first sample later than t; stops take no time).
  const std::size_t j = static_cast<std::size_t>(std::upper_bound(t_.begin(), t_.end(), t_s) - t_.begin());
  const std::size_t i = j - 1;
  const PathSample &s0 = samples_[i], &s1 = samples_[j];
  const double a = qdot_[i], b = qdot_[j], dt = t_[j] - t_[i], tau = t_s - t_[i];
  const double qdd = (b - a) / dt;
  const double qd = a + qdd * tau;
  const double f = s1.dq > 0.0 ? std::clamp((a * tau + 0.5 * qdd * tau * tau) / s1.dq, 0.0, 1.0) : 1.0;
  const double cv = s0.drive_v + f * (s1.drive_v - s0.drive_v), cw = s0.drive_w + f * (s1.drive_w - s0.drive_w);
  TrajectoryPoint p;
  p.pose = {s0.x_m + f * (s1.x_m - s0.x_m), s0.y_m + f * (s1.y_m - s0.y_m),
            wrapAngle(s0.yaw_rad + f * wrapAngle(s1.yaw_rad - s0.yaw_rad))};
  p.velocity = {cv * qd, cw * qd};
  return p;
}

double FloorTrajectory::pathDistanceM(double x_m, double y_m, std::size_t& hint, double window_m) const {
  const std::size_t n = samples_.size();
  if (n == 1) return std::hypot(x_m - samples_[0].x_m, y_m - samples_[0].y_m);
  hint = std::min(hint, n - 2);
  const std::size_t first = hint > 0 ? hint - 1 : 0;
  double best = std::numeric_limits<double>::infinity();
  std::size_t best_i = hint;
  for (std::size_t i = first; i + 1 < n && arc_[i] <= arc_[hint] + window_m; ++i) {
    const double ax = samples_[i].x_m, ay = samples_[i].y_m;
    const double dx = samples_[i + 1].x_m - ax, dy = samples_[i + 1].y_m - ay;
    const double len2 = dx * dx + dy * dy;
    const double u = len2 > 0.0 ? std::clamp(((x_m - ax) * dx + (y_m - ay) * dy) / len2, 0.0, 1.0) : 0.0;
    const double d = std::hypot(ax + u * dx - x_m, ay + u * dy - y_m);
    if (d < best) best = d, best_i = i;
  }
  hint = best_i;
  return best;
}

}  // namespace edwa
