// Critic: one term of the DWA cost G (eq. 9), with the life cycle of DWB's critics — prepare once
// per cycle with what all candidates share, score the whole batch at once, debrief with the
// chosen one. A critic reads the rollouts and adds its weighted cost to the planner's cost buffer
// (one entry per rollout, separate from the rollouts), and rejects a candidate by setting its
// entry to +inf. Each critic owns its weight and an enabled flag: the planner runs a critic only
// while runs() (enabled, and with a weight, or a guard), and skips the rest entirely (no prepare,
// score or debrief), as dwa_local_planner skips a critic of scale 0. score() never throws and
// never allocates.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "energy_dwa_local_planner/common/pose2d.hpp"
#include "energy_dwa_local_planner/dynamics/body_motion.hpp"
#include "energy_dwa_local_planner/dynamics/inertial_params.hpp"
#include "energy_dwa_local_planner/planning/grid_distance.hpp"
#include "energy_dwa_local_planner/planning/obstacle_field.hpp"
#include "energy_dwa_local_planner/planning/rollouts.hpp"

namespace edwa {

// What every critic may read in one planning cycle (all poses in the planning frame).
struct PlanningContext {
  Pose2D robot;
  BodyVelocity velocity;
  const ObstacleField* field = nullptr;
  // The local plan: the global plan from the robot's closest point to where it leaves the
  // window, thinned to ≥ 0.1 m spacing; its last point is the local goal.
  const std::vector<Pose2D>* local_plan = nullptr;
  Pose2D local_goal;
  // The local goal is the plan's goal (not just where the plan leaves the window); a rollout that
  // comes within goal_tolerance_m of it has arrived there.
  bool goal_is_final = false;
  double goal_tolerance_m = 0.1;
  // The goal's yaw (the local goal's when final), its tolerance, and the turn in place that
  // arriving along the plan's last stretch leaves (rad, ≥ 0).
  double goal_yaw_rad = 0.0;
  double yaw_tolerance_rad = 0.1;
  double plan_arrival_turn_rad = 0.0;
  // Distances through free space to the local plan and to the local goal (dwa's path/goal grids).
  const GridDistance* path_distance = nullptr;
  const GridDistance* goal_distance = nullptr;
  // An obstacle the plan does not know blocks it before the local goal: then the path critics
  // stand aside and the free-space goal distance leads round it (either side; energy may choose).
  bool plan_blocked = false;
};

class Critic {
 public:
  explicit Critic(double weight = 1.0) : weight_(weight) {}
  virtual ~Critic() = default;
  virtual const char* name() const = 0;
  // The weight of this critic's term in the cost (what its score() multiplies its term by).
  double weight() const { return weight_; }
  void setWeight(double weight) { weight_ = weight; }
  bool enabled() const { return enabled_; }
  void setEnabled(bool enabled) { enabled_ = enabled; }
  // A guard rejects candidates whatever its weight (the obstacle critic's collisions and V_a, the
  // oscillation guard): its weight scales only the cost it adds, so weight 0 does not switch it off.
  // (dwa_local_planner skips even its obstacle critic at occdist_scale 0, and then drives through
  // obstacles; here only `enabled` or leaving it out of the critics list does that.)
  virtual bool guard() const { return false; }
  // Whether the planner runs this critic: enabled, and a weight other than 0 or a guard.
  bool runs() const { return enabled_ && (weight_ != 0.0 || guard()); }
  virtual void prepare(const PlanningContext& context) { (void)context; }
  virtual void score(const Rollouts& rollouts, Eigen::Ref<Eigen::ArrayXf> cost) = 0;
  virtual void debrief(int chosen, const Rollouts& rollouts) { (void)chosen, (void)rollouts; }
  // A new plan (DwaPlanner::setPlan): forget what the last one left (dwa_local_planner resets its
  // oscillation flags there too).
  virtual void reset() {}
  // This critic's last unweighted term per candidate (for markers and tests); may be empty.
  virtual const Eigen::ArrayXf& lastTerm() const { return empty_; }

 private:
  double weight_;
  bool enabled_ = true;
  Eigen::ArrayXf empty_;
};

}  // namespace edwa
