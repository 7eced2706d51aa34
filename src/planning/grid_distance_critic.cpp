#include "energy_dwa_local_planner/planning/grid_distance_critic.hpp"

#include <cmath>

#include "energy_dwa_local_planner/planning/grid_distance.hpp"

namespace edwa {

const char* GridDistanceCritic::name() const {
  if (target_ == Target::kPlan) return forward_ > 0 ? "path_align" : "path_distance";
  return forward_ > 0 ? "goal_align" : "goal_distance";
}

void GridDistanceCritic::prepare(const PlanningContext& c) {
  grid_ = target_ == Target::kPlan ? c.path_distance : c.goal_distance;
  // dwa_local_planner switches its alignment terms off within forward_point_distance of the goal.
  active_ = forward_ <= 0.0 || std::hypot(c.local_goal.x_m - c.robot.x_m, c.local_goal.y_m - c.robot.y_m) > forward_;
  if (target_ == Target::kPlan && c.plan_blocked) active_ = false;
}

void GridDistanceCritic::score(const Rollouts& r, Eigen::Ref<Eigen::ArrayXf> cost) {
  if (term_.size() != r.batch) term_.resize(r.batch);
  if (!active_ || !grid_ || weight() == 0.0) {  // (the planner skips it at weight 0)
    term_.setZero();
    return;
  }
  // The point `forward` ahead of where each rollout comes to rest (the point itself when forward =
  // 0): its pose at the horizon, or for an arrival where its braking ends, heading as it arrives.
  const float f = static_cast<float>(forward_);
  for (int b = 0; b < r.batch; ++b) {
    const int k = r.end_step[b];
    term_[b] = grid_->at(r.end_x[b] + f * r.cos_yaw(b, k), r.end_y[b] + f * r.sin_yaw(b, k));
  }
  cost += static_cast<float>(weight()) * term_;
}

}  // namespace edwa
