#include "energy_dwa_local_planner/planning/obstacle_critic.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace edwa {

ObstacleCritic::ObstacleCritic(const PlannerParams& params, const Footprint& footprint, double weight)
    : Critic(weight), params_(params), footprint_(footprint) {}

void ObstacleCritic::score(const Rollouts& r, Eigen::Ref<Eigen::ArrayXf> cost) {
  if (clearance_.size() != r.batch) clearance_.resize(r.batch);  // once
  const float inf = std::numeric_limits<float>::infinity();
  const float radius = footprint_.radius_m;
  // A pose whose centre is farther from every obstacle than the footprint's bounding radius plus
  // the inflation radius is free and costs nothing: one look-up instead of one per circle.
  float reach = 0.0f;
  for (const FootprintCircle& fc : footprint_.circles) reach = std::max(reach, std::hypot(fc.x_m, fc.y_m) + radius);
  // dwa_local_planner's footprint scaling: a rollout faster than scaling_speed is checked with
  // its footprint (circle centres and radii) scaled by up to 1 + max_scaling_factor at max speed.
  const float max_factor = static_cast<float>(params_.max_scaling_factor);
  const float scaling_speed = static_cast<float>(params_.scaling_speed);
  const float scaling_span = std::max(static_cast<float>(params_.maxSpeed()) - scaling_speed, 1e-6f);
  const float far = reach * (1.0f + max_factor) + static_cast<float>(params_.inflation_radius);
  // The footprint's clearance at pose k of rollout b, scaled by `scale` (−1 when a circle's
  // centre is in an obstacle).
  const auto clearanceAt = [&](int b, int k, float scale) {
    const float c = r.cos_yaw(b, k) * scale, s = r.sin_yaw(b, k) * scale;
    const float px = r.x(b, k), py = r.y(b, k);
    if (field_->clearance(px, py) >= far) return inf;
    float worst = inf;
    for (const FootprintCircle& fc : footprint_.circles) {
      const float d = field_->clearance(px + c * fc.x_m - s * fc.y_m, py + s * fc.x_m + c * fc.y_m);
      worst = std::min(worst, d < 0.0f ? -1.0f : d - radius * scale);
    }
    return worst;
  };
  // Where the SGV stands now (its true footprint). Normally clear; but braking, noise or a late
  // lidar mark can leave the padded footprint touching an obstacle. Rejecting every rollout then
  // would stop the SGV for good, so from such a pose a rollout is rejected only if it gets closer
  // than it is now.
  const float start = r.batch > 0 ? clearanceAt(0, 0, 1.0f) : inf;
  const float limit = std::max(start, -0.5f) - 1e-4f;
  const auto collides = [&](float worst) { return start > 0.0f ? worst <= 0.0f : worst < limit; };
  // V_a of eq. 7, with what the lidar has not seen yet in mind: at every pose that passes closer
  // than stop_clearance to an obstacle the SGV must be able to stop within the arc it has run plus
  // the clearance it has there, so it passes close to an obstacle only as fast as it could stop if
  // the obstacle reached a little further than seen so far (a box face revealed as the SGV comes
  // round it; a gap that turns out closed). A pass with more clearance than that (a rack alongside
  // an aisle) keeps its speed: an obstacle seen along its length does not grow into the way. (Every
  // pose counted until 2026-12-19: passes at 0.15-0.3 m then ran at 0.5-0.7 m/s.)
  // stop_time_buffer adds a reaction time: the SGV covers v·stop_time_buffer before it brakes, and
  // a pass counts within stop_clearance plus that way.
  const float two_a = 2.0f * static_cast<float>(params_.acc_lim_x);
  const float stop_clearance = static_cast<float>(params_.stop_clearance);
  const float buffer_s = static_cast<float>(params_.stop_time_buffer);
  const float inflation = static_cast<float>(params_.inflation_radius);
  const float k_scaling = static_cast<float>(params_.cost_scaling_factor);
  for (int b = 0; b < r.batch; ++b) {
    const float v = r.v(b, r.end_step[b] - 1);  // the speed where it ends
    const float scale = std::abs(v) > scaling_speed ? 1.0f + max_factor * (std::abs(v) - scaling_speed) / scaling_span : 1.0f;
    float worst = inf, arc = 0.0f, stop_room = inf, summed = 0.0f;
    for (int k = 1; k <= r.check_step[b]; ++k) {  // as far as the SGV will go (an arrival: its stop)
      const float c = clearanceAt(b, k, scale);
      arc += std::abs(r.v(b, k - 1)) * r.dt;
      // (a reaction time widens the caution by the way run before braking)
      if (c < stop_clearance + std::abs(v) * buffer_s) stop_room = std::min(stop_room, arc + std::max(c, 0.0f));
      worst = std::min(worst, c);
      if (collides(worst)) break;  // collides (or leaves the window) at step k
      if (params_.sum_scores && c < inflation) summed += std::exp(-k_scaling * c);
    }
    clearance_[b] = worst;
    const bool can_stop = v * v <= two_a * std::min(stop_room - std::abs(v) * buffer_s, arc) + 1e-6f;  // V_a
    if (collides(worst) || !can_stop) {
      cost[b] = inf;
    } else if (params_.sum_scores) {
      cost[b] += static_cast<float>(weight() * 252.0) * summed;  // dwa's sum_scores: every pose's cost
    } else if (worst < params_.inflation_radius) {
      cost[b] += static_cast<float>(weight() * 252.0 * std::exp(-params_.cost_scaling_factor * worst));
    }
  }
}

}  // namespace edwa
