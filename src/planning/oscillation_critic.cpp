#include "energy_dwa_local_planner/planning/oscillation_critic.hpp"

#include <cmath>
#include <limits>

namespace edwa {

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
