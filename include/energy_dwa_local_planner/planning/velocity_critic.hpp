// γ·v_F of eq. 9: forward_velocity_scale × (1 − v / max_vel_x), preferring faster samples.
#pragma once

#include "energy_dwa_local_planner/planning/critic.hpp"

namespace edwa {

class VelocityCritic final : public Critic {
 public:
  VelocityCritic(double scale, double max_vel_x) : scale_(scale), max_v_(max_vel_x) {}
  const char* name() const override { return "velocity"; }
  void score(const Rollouts& r, Eigen::Ref<Eigen::ArrayXf> cost) override {
    if (scale_ > 0.0) cost += static_cast<float>(scale_) * (1.0f - r.v_sample / static_cast<float>(max_v_));
  }

 private:
  double scale_, max_v_;
};

}  // namespace edwa
