// Differential-drive kinematics: paper Appendix A eqs 1 and 12-14.
#pragma once

#include <cmath>

#include <Eigen/Core>

#include "energy_dwa_local_planner/dynamics/body_motion.hpp"
#include "energy_dwa_local_planner/dynamics/drive_geometry.hpp"

namespace edwa {

// Time derivative of the world pose (X, Y, θ) for body velocity (v, ω): Appendix A eq. 1.
struct PoseRate {
  double x_dot_mps;
  double y_dot_mps;
  double theta_dot_rps;
};
inline PoseRate poseRate(double theta_rad, const BodyVelocity& u) {
  return {std::cos(theta_rad) * u.v_mps, std::sin(theta_rad) * u.v_mps, u.omega_rps};
}

// Wheel angular speeds from body velocity, eq. 14: φ̇_r = (v + bω)/r, φ̇_l = (v − bω)/r.
inline WheelPair wheelSpeeds(const BodyVelocity& u, const DriveGeometry& g) {
  return {(u.v_mps + g.half_track_m * u.omega_rps) / g.wheel_radius_m,
          (u.v_mps - g.half_track_m * u.omega_rps) / g.wheel_radius_m};
}

// Body velocity from wheel speeds, eqs 12-13: v = r(φ̇_r + φ̇_l)/2, ω = r(φ̇_r − φ̇_l)/(2b).
inline BodyVelocity bodyVelocity(const WheelPair& wheel_speed_rps, const DriveGeometry& g) {
  return {0.5 * g.wheel_radius_m * (wheel_speed_rps.right + wheel_speed_rps.left),
          0.5 * g.wheel_radius_m * (wheel_speed_rps.right - wheel_speed_rps.left) / g.half_track_m};
}

// The input map of eq. 6: the generalised force (F, T) of the wheel torques, (1/r)[1 1; b −b] τ,
// and its inverse, τ = (r/2)(F ± T/b).
inline Eigen::Vector2d generalizedForce(const WheelPair& torque_nm, const DriveGeometry& g) {
  return {(torque_nm.right + torque_nm.left) / g.wheel_radius_m,
          g.half_track_m * (torque_nm.right - torque_nm.left) / g.wheel_radius_m};
}
inline WheelPair wheelTorques(const Eigen::Vector2d& force, const DriveGeometry& g) {
  const double half_r = 0.5 * g.wheel_radius_m;
  const double yaw = force.y() / g.half_track_m;
  return {half_r * (force.x() + yaw), half_r * (force.x() - yaw)};
}

}  // namespace edwa
