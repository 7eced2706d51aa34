#include "energy_dwa_local_planner/planning/path_critics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace edwa {

float distanceToPolyline(const std::vector<Pose2D>& plan, float x, float y) {
  float best = std::numeric_limits<float>::infinity();
  if (plan.size() == 1) return std::hypot(x - static_cast<float>(plan[0].x_m), y - static_cast<float>(plan[0].y_m));
  for (std::size_t i = 0; i + 1 < plan.size(); ++i) {
    const float ax = static_cast<float>(plan[i].x_m), ay = static_cast<float>(plan[i].y_m);
    const float dx = static_cast<float>(plan[i + 1].x_m) - ax, dy = static_cast<float>(plan[i + 1].y_m) - ay;
    const float len2 = dx * dx + dy * dy;
    const float t = len2 > 0.0f ? std::clamp(((x - ax) * dx + (y - ay) * dy) / len2, 0.0f, 1.0f) : 0.0f;
    const float ex = ax + t * dx - x, ey = ay + t * dy - y;
    best = std::min(best, ex * ex + ey * ey);
  }
  return std::sqrt(best);
}

namespace {

// The point `forward` ahead of where each rollout comes to rest (the point itself when forward =
// 0): its pose at the horizon, or for an arrival where its braking ends, heading as it arrives.
inline void endPoint(const Rollouts& r, int b, double forward, float& x, float& y) {
  const int k = r.end_step[b];
  x = r.end_x[b] + static_cast<float>(forward) * r.cos_yaw(b, k);
  y = r.end_y[b] + static_cast<float>(forward) * r.sin_yaw(b, k);
}

// dwa_local_planner switches its alignment terms off within forward_point_distance of the goal.
bool alignmentActive(const PlanningContext& c, double forward) {
  return forward <= 0.0 || std::hypot(c.local_goal.x_m - c.robot.x_m, c.local_goal.y_m - c.robot.y_m) > forward;
}

}  // namespace

namespace {

// Grid distance at each rollout's end (or forward point) into term, weighted into cost.
void scoreOnGrid(const Rollouts& r, const GridDistance* grid, double forward, double scale, bool active,
                 Eigen::ArrayXf& term, Eigen::Ref<Eigen::ArrayXf> cost) {
  if (term.size() != r.batch) term.resize(r.batch);
  if (!active || !grid || scale == 0.0) {  // weight 0: skipped, as dwa_local_planner does
    term.setZero();
    return;
  }
  for (int b = 0; b < r.batch; ++b) {
    float x, y;
    endPoint(r, b, forward, x, y);
    term[b] = grid->at(x, y);
  }
  cost += static_cast<float>(scale) * term;
}

}  // namespace

void PathDistanceCritic::prepare(const PlanningContext& context) {
  grid_ = context.path_distance;
  active_ = alignmentActive(context, forward_) && !context.plan_blocked;
}

void PathDistanceCritic::score(const Rollouts& r, Eigen::Ref<Eigen::ArrayXf> cost) {
  scoreOnGrid(r, grid_, forward_, scale_, active_, term_, cost);
}

void GoalDistanceCritic::prepare(const PlanningContext& context) {
  grid_ = context.goal_distance;
  active_ = alignmentActive(context, forward_);
}

void GoalDistanceCritic::score(const Rollouts& r, Eigen::Ref<Eigen::ArrayXf> cost) {
  scoreOnGrid(r, grid_, forward_, scale_, active_, term_, cost);
}

void VelocityCritic::score(const Rollouts& r, Eigen::Ref<Eigen::ArrayXf> cost) {
  if (scale_ > 0.0) cost += static_cast<float>(scale_) * (1.0f - r.v_sample / static_cast<float>(max_v_));
}

void TwirlingCritic::score(const Rollouts& r, Eigen::Ref<Eigen::ArrayXf> cost) {
  if (scale_ > 0.0) cost += static_cast<float>(scale_) * r.w_sample.abs();
}

void OscillationCritic::prepare(const PlanningContext& context) {
  robot_ = context.robot;
  const double moved = std::hypot(robot_.x_m - anchor_.x_m, robot_.y_m - anchor_.y_m);
  const double turned = std::abs(wrapAngle(robot_.yaw_rad - anchor_.yaw_rad));
  if (moved > params_.oscillation_reset_dist) drive_sign_ = 0, spin_sign_ = 0;
  if (turned > params_.oscillation_reset_angle) spin_sign_ = 0;
}

void OscillationCritic::score(const Rollouts& r, Eigen::Ref<Eigen::ArrayXf> cost) {
  if (spin_sign_ == 0 && drive_sign_ == 0) return;
  const float inf = std::numeric_limits<float>::infinity();
  const float stopped = static_cast<float>(params_.trans_stopped_vel);
  for (int b = 0; b < r.batch; ++b) {
    const float v = r.v_sample[b], w = r.w_sample[b];
    if (spin_sign_ != 0 && std::abs(v) < stopped && w * spin_sign_ < 0.0f) cost[b] = inf;
    if (drive_sign_ != 0 && v * drive_sign_ < -stopped) cost[b] = inf;
  }
}

void OscillationCritic::debrief(int chosen, const Rollouts& r) {
  if (chosen < 0) return;
  const float v = r.v_sample[chosen], w = r.w_sample[chosen];
  const bool was_free = spin_sign_ == 0 && drive_sign_ == 0;
  if (std::abs(v) < params_.trans_stopped_vel && std::abs(w) > params_.theta_stopped_vel) spin_sign_ = w > 0 ? 1 : -1;
  if (std::abs(v) > params_.trans_stopped_vel) drive_sign_ = v > 0 ? 1 : -1;
  if (was_free && (spin_sign_ != 0 || drive_sign_ != 0)) anchor_ = robot_;
}

}  // namespace edwa
