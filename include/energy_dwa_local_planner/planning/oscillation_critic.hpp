// Oscillation guard (as dwa_local_planner's): once the SGV turns in place one way, samples
// turning in place the other way are rejected until it has moved oscillation_reset_dist or
// turned oscillation_reset_angle; likewise forward/backward. A new plan frees both (reset, as
// dwa_local_planner's setPlan does).
#pragma once

#include "energy_dwa_local_planner/planning/critic.hpp"
#include "energy_dwa_local_planner/planning/planner_params.hpp"

namespace edwa {

class OscillationCritic final : public Critic {
 public:
  explicit OscillationCritic(const PlannerParams& params) : params_(params) {}
  const char* name() const override { return "oscillation"; }
  bool guard() const override { return true; }  // rejects only; its weight is unused
  void prepare(const PlanningContext& context) override;
  void score(const Rollouts& r, Eigen::Ref<Eigen::ArrayXf> cost) override;
  void debrief(int chosen, const Rollouts& r) override;
  void reset() override { spin_sign_ = 0, drive_sign_ = 0; }

 private:
  PlannerParams params_;
  Pose2D robot_, anchor_;
  int spin_sign_ = 0;   // +1 turning in place left, −1 right, 0 free
  int drive_sign_ = 0;  // +1 forward, −1 backward, 0 free
};

}  // namespace edwa
