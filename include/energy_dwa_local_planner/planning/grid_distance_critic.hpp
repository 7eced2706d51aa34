// dwa_local_planner's path-following terms, batched, one mechanism for all four: the free-space
// distance (grid_distance.hpp) from where each rollout ends to the local plan or to the local goal,
//   path_distance_bias × to the plan    (path_distance)    goal_distance_bias × to the goal (goal_distance)
// and, from a point forward_point_distance ahead of the end, the alignment pair (path_align,
// goal_align: the heading term h of eq. 9, off within forward_point_distance of the goal as in
// DWA; its weights are set where the critics are made, critic_registry.cpp). Distances run through free space, so
// a plan blocked by an unexpected obstacle is measured around it, as dwa_local_planner's grids are;
// while the plan is blocked the plan terms stand aside (the goal leads round the obstacle).
#pragma once

#include "energy_dwa_local_planner/planning/critic.hpp"

namespace edwa {

class GridDistanceCritic final : public Critic {
 public:
  enum class Target { kPlan, kGoal };
  GridDistanceCritic(Target target, double weight, double forward_point_m)
      : Critic(weight), target_(target), forward_(forward_point_m) {}
  const char* name() const override;
  void prepare(const PlanningContext& context) override;
  void score(const Rollouts& r, Eigen::Ref<Eigen::ArrayXf> cost) override;
  const Eigen::ArrayXf& lastTerm() const override { return term_; }

 private:
  Target target_;
  double forward_;
  bool active_ = true;
  const GridDistance* grid_ = nullptr;
  Eigen::ArrayXf term_;
};

}  // namespace edwa
