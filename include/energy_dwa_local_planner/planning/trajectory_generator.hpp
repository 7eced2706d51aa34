// TrajectoryGenerator: the velocity search space V_r = V_s ∩ V_a ∩ V_d of eq. 7 and the rollouts.
//   V_s: the robot's limits (min/max_vel_x, max_vel_trans, max_vel_theta; a sample slower than
//        min_vel_trans that also turns slower than min_vel_theta starts with cost +inf,
//        startingCost(), as dwa_local_planner leaves it out);
//   V_d: the dynamic window, velocities reachable from the current one at the acceleration
//        limits within one control period (use_dwa, dwa_local_planner's default) or within the
//        horizon (use_dwa false, base_local_planner's trajectory rollout);
//   V_a: admissible velocities, those from which the robot can brake to a stop before the first
//        collision on their arc; applied by the obstacle critic, which knows the collisions.
// vx_samples × vth_samples samples span the window (ω = 0 included whenever it is inside it);
// each trajectory ramps from the current velocity to its sample at constant acceleration — v and ω
// each at its own limit, over at least one control period, as the velocity controller's reference
// follows a command — then holds it (Fox et al.), integrated as circular arcs (exact once held). The planner commands the profile's velocity one
// period ahead, so the robot drives what was scored.
#pragma once

#include "energy_dwa_local_planner/common/pose2d.hpp"
#include "energy_dwa_local_planner/dynamics/body_motion.hpp"
#include "energy_dwa_local_planner/planning/planner_params.hpp"
#include "energy_dwa_local_planner/planning/rollouts.hpp"

namespace edwa {

class TrajectoryGenerator {
 public:
  explicit TrajectoryGenerator(const PlannerParams& params);
  void reconfigure(const PlannerParams& params);  // resizes only if the batch or steps change
  // Fills `out` (sized by reconfigure) for the robot at `pose` moving at `velocity`.
  void generate(const Pose2D& pose, const BodyVelocity& velocity, Rollouts& out) const;
  // The cost each rollout of `r` starts from, before the critics add theirs (`cost` has r.batch
  // entries): 0, or +inf for a sample below dwa_local_planner's minimum velocities.
  void startingCost(const Rollouts& r, Eigen::Ref<Eigen::ArrayXf> cost) const;
  const PlannerParams& params() const { return params_; }

 private:
  PlannerParams params_;
};

}  // namespace edwa
