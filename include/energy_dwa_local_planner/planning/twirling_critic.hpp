// dwa_local_planner's twirling cost: twirling_scale × |ω| of the sample, preferring straight
// motion (0, the default, switches it off).
#pragma once

#include "energy_dwa_local_planner/planning/critic.hpp"

namespace edwa {

class TwirlingCritic final : public Critic {
 public:
  explicit TwirlingCritic(double scale) : scale_(scale) {}
  const char* name() const override { return "twirling"; }
  void score(const Rollouts& r, Eigen::Ref<Eigen::ArrayXf> cost) override {
    if (scale_ > 0.0) cost += static_cast<float>(scale_) * r.w_sample.abs();
  }

 private:
  double scale_;
};

}  // namespace edwa
