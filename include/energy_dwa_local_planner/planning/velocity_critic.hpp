// γ·v_F of eq. 9: weight (forward_velocity_scale) × (1 − v / max_vel_x), preferring faster samples.
#pragma once

#include "energy_dwa_local_planner/planning/critic.hpp"

namespace edwa {

class VelocityCritic final : public Critic {
 public:
  VelocityCritic(double weight, double max_vel_x) : Critic(weight), max_v_(max_vel_x) {}
  const char* name() const override { return "velocity"; }
  void score(const Rollouts& r, Eigen::Ref<Eigen::ArrayXf> cost) override {
    cost += static_cast<float>(weight()) * (1.0f - r.v_sample / static_cast<float>(max_v_));
  }

 private:
  double max_v_;
};

}  // namespace edwa
