// ObstacleCritic: β·d of eq. 9 and the admissible set V_a of eq. 7. For every pose of every
// rollout, the footprint's circles look up their clearance in the obstacle field. A rollout whose
// footprint touches a lethal cell within the horizon, or leaves the known window, is rejected;
// of the rest, V_a keeps those that can brake to a stop (at acc_lim_x) within their checked,
// collision-free arc (v² / 2a ≤ arc length), so nothing beyond the horizon can surprise them.
// The cost is weight (occdist_scale) × c(d_min), with c the costmap-style inflation 252·exp(−k d) for
// d < inflation_radius: dwa_local_planner's occdist term on the same 0-254 scale (with
// sum_scores, the sum of c over the poses, as dwa's). dwa_local_planner's stop_time_buffer (a
// reaction time before braking) and footprint scaling with speed (scaling_speed,
// max_scaling_factor) apply as their names say; both are off by default.
#pragma once

#include "energy_dwa_local_planner/planning/critic.hpp"
#include "energy_dwa_local_planner/planning/footprint.hpp"
#include "energy_dwa_local_planner/planning/planner_params.hpp"

namespace edwa {

class ObstacleCritic final : public Critic {
 public:
  // weight: the obstacle cost's (occdist_scale); a guard, it rejects at weight 0 too.
  ObstacleCritic(const PlannerParams& params, const Footprint& footprint, double weight);
  const char* name() const override { return "obstacle"; }
  bool guard() const override { return true; }
  void prepare(const PlanningContext& context) override { field_ = context.field; }
  void score(const Rollouts& r, Eigen::Ref<Eigen::ArrayXf> cost) override;
  const Eigen::ArrayXf& lastTerm() const override { return clearance_; }  // min clearance, m (−1 collision)

 private:
  PlannerParams params_;
  Footprint footprint_;
  const ObstacleField* field_ = nullptr;
  Eigen::ArrayXf clearance_;
};

}  // namespace edwa
