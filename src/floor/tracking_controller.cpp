#include "energy_dwa_local_planner/floor/tracking_controller.hpp"

#include <algorithm>
#include <cmath>

#include "energy_dwa_local_planner/common/invalid_input.hpp"

namespace edwa {

void TrackingGains::validate(const std::string& prefix) const {
  requireNonNegative(k_along_per_s, prefix + ".k_along_per_s");
  requireNonNegative(k_lateral_per_m2, prefix + ".k_lateral_per_m2");
  requireNonNegative(k_heading_per_s, prefix + ".k_heading_per_s");
  requireInRange(lead_s, 0.0, 1.0, prefix + ".lead_s");
}

TrackingController::TrackingController(const TrackingGains& gains, double max_vel_x_mps, double max_vel_theta_rps)
    : gains_(gains), max_vel_x_mps_(max_vel_x_mps), max_vel_theta_rps_(max_vel_theta_rps) {
  gains_.validate();
  requirePositive(max_vel_x_mps_, "tracking: max_vel_x");
  requirePositive(max_vel_theta_rps_, "tracking: max_vel_theta");
}

TrackingError TrackingController::error(const Pose2D& reference, const Pose2D& pose) {
  const double dx = reference.x_m - pose.x_m, dy = reference.y_m - pose.y_m;
  const double c = std::cos(pose.yaw_rad), s = std::sin(pose.yaw_rad);
  return {c * dx + s * dy, -s * dx + c * dy, wrapAngle(reference.yaw_rad - pose.yaw_rad)};
}

BodyVelocity TrackingController::command(const FloorTrajectory& reference, double t_s, const Pose2D& pose) const {
  const TrackingError e = error(reference.at(t_s).pose, pose);
  const BodyVelocity ff = reference.at(t_s + gains_.lead_s).velocity;
  const double v = ff.v_mps * std::cos(e.heading_rad) + gains_.k_along_per_s * e.along_m;
  const double w = ff.omega_rps + gains_.k_lateral_per_m2 * ff.v_mps * e.lateral_m + gains_.k_heading_per_s * std::sin(e.heading_rad);
  return {std::clamp(v, 0.0, max_vel_x_mps_), std::clamp(w, -max_vel_theta_rps_, max_vel_theta_rps_)};
}

}  // namespace edwa
