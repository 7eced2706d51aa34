// dwa_local_planner's twirling cost: weight (twirling_scale) × |ω| of the sample, preferring
// straight motion (0, the default, switches it off: the planner skips it).
#pragma once

#include "energy_dwa_local_planner/planning/critic.hpp"

namespace edwa {

class TwirlingCritic final : public Critic {
 public:
  explicit TwirlingCritic(double weight) : Critic(weight) {}
  const char* name() const override { return "twirling"; }
  void score(const Rollouts& r, Eigen::Ref<Eigen::ArrayXf> cost) override {
    cost += static_cast<float>(weight()) * r.w_sample.abs();
  }
};

}  // namespace edwa
