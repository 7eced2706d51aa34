// TrackingController: follows a reference trajectory in time with (v, ω) commands, for driving the
// energy floor in the simulator (floor_drive.hpp). Kanayama's law (Kanayama et al., "A stable
// tracking control method for an autonomous mobile robot", ICRA 1990), with the heading term not
// scaled by the reference speed so that it also holds the yaw through turns on the spot:
//
//   error in the vehicle's frame:  e_x, e_y = R(−θ) (p_ref − p),  e_θ = θ_ref − θ
//   v = v_ff cos e_θ + k_x e_x
//   ω = ω_ff + k_y v_ff e_y + k_θ sin e_θ
//
// p_ref, θ_ref: the reference pose now; v_ff, ω_ff: the reference velocity lead_s ahead (the
// command is held for a control period and the simulator's velocity loop follows it with a lag:
// half a period ahead puts the held command on the period's mean). Linearised about the path at
// speed v the lateral error obeys ë_y + k_θ ė_y + k_y v² e_y = 0: the defaults are damped
// (ζ ≈ 0.9) at max_vel_x 0.8 m/s. The command is clipped to the planner's limits (0 ≤ v ≤
// max_vel_x: no reversing, as the floor; |ω| ≤ max_vel_theta); the simulator's reference shaping
// keeps acc_lim_x and acc_lim_theta.
#pragma once

#include <string>

#include "energy_dwa_local_planner/common/pose2d.hpp"
#include "energy_dwa_local_planner/dynamics/body_motion.hpp"
#include "energy_dwa_local_planner/floor/floor_trajectory.hpp"

namespace edwa {

struct TrackingGains {
  double k_along_per_s = 1.5;      // k_x: along-track error to speed
  double k_lateral_per_m2 = 4.0;   // k_y: lateral error to turn rate, per m/s of reference speed
  double k_heading_per_s = 3.0;    // k_θ: heading error to turn rate
  double lead_s = 0.025;           // the feed-forward's lead on the pose reference
  void validate(const std::string& prefix = "tracking") const;
};

struct TrackingError {
  double along_m = 0.0;    // e_x: the reference ahead (+) or behind (−) the vehicle, along its heading
  double lateral_m = 0.0;  // e_y: the reference to the left (+) or right (−)
  double heading_rad = 0.0;
};

class TrackingController {
 public:
  TrackingController(const TrackingGains& gains, double max_vel_x_mps, double max_vel_theta_rps);

  BodyVelocity command(const FloorTrajectory& reference, double t_s, const Pose2D& pose) const;
  static TrackingError error(const Pose2D& reference, const Pose2D& pose);

  const TrackingGains& gains() const { return gains_; }

 private:
  TrackingGains gains_;
  double max_vel_x_mps_, max_vel_theta_rps_;
};

}  // namespace edwa
