#include "energy_dwa_local_planner/planning/obstacle_critic.hpp"

#include <cmath>
#include <limits>

namespace edwa {

ObstacleCritic::ObstacleCritic(const PlannerParams& params, const Footprint& footprint)
    : params_(params), footprint_(footprint) {}

void ObstacleCritic::score(const Rollouts& r, Eigen::Ref<Eigen::ArrayXf> cost) {
  if (clearance_.size() != r.batch) clearance_.resize(r.batch);  // once
  const float inf = std::numeric_limits<float>::infinity();
  const float radius = footprint_.radius_m;
  // A pose whose centre is farther from every obstacle than the footprint's bounding radius plus
  // the inflation radius is free and costs nothing: one look-up instead of one per circle.
  float reach = 0.0f;
  for (const FootprintCircle& fc : footprint_.circles) reach = std::max(reach, std::hypot(fc.x_m, fc.y_m) + radius);
  const float far = reach + static_cast<float>(params_.inflation_radius);
  for (int b = 0; b < r.batch; ++b) {
    float worst = inf;
    for (int k = 1; k <= r.steps; ++k) {
      const float c = r.cos_yaw(b, k), s = r.sin_yaw(b, k);
      const float px = r.x(b, k), py = r.y(b, k);
      if (field_->clearance(px, py) >= far) continue;
      for (const FootprintCircle& fc : footprint_.circles) {
        const float d = field_->clearance(px + c * fc.x_m - s * fc.y_m, py + s * fc.x_m + c * fc.y_m);
        worst = std::min(worst, d < 0.0f ? -1.0f : d - radius);
      }
      if (worst <= 0.0f) break;  // collides (or leaves the window) at step k
    }
    clearance_[b] = worst;
    const float v = r.v_sample[b];
    const bool can_stop = v * v <= 2.0f * static_cast<float>(params_.acc_lim_x) * r.arc_length[b] + 1e-6f;  // V_a
    if (worst <= 0.0f || !can_stop) {
      cost[b] = inf;
    } else if (worst < params_.inflation_radius) {
      cost[b] += static_cast<float>(params_.occdist_scale * 252.0 * std::exp(-params_.cost_scaling_factor * worst));
    }
  }
}

}  // namespace edwa
