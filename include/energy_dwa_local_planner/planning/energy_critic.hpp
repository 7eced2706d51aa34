// EnergyCritic: δ·E of eq. 9, the paper's addition to DWA. Each candidate's velocity profile
// (current velocity → sample over the ramp, then held) goes through the torque predictor (model 2
// or the inverse dynamics) and the power model to the electrical energy over the horizon:
//   E = Σ_ramp P(τ(u_k, u̇), φ̇(u_k)) dt + (steps − ramp) dt · P(τ(u_s, 0), φ̇(u_s))
// — exact for DWA's piecewise-constant profiles, with 2 predictions per candidate instead of one
// per step. Normalised per horizon (J) or per metre of progress toward the local goal (J/m, the
// free-space goal distance gained; at least 5 cm, so standing still is not free). δ = 0 is the
// general DWA.
#pragma once

#include <memory>

#include "energy_dwa_local_planner/energy/power_model.hpp"
#include "energy_dwa_local_planner/planning/critic.hpp"
#include "energy_dwa_local_planner/planning/planner_params.hpp"
#include "energy_dwa_local_planner/planning/torque_predictor.hpp"

namespace edwa {

class EnergyCritic final : public Critic {
 public:
  EnergyCritic(const PlannerParams& params, const PowerModel& power, const DriveGeometry& drive,
               std::unique_ptr<TorquePredictor> predictor);
  const char* name() const override { return "energy"; }
  void prepare(const PlanningContext& context) override;
  void score(const Rollouts& r, Eigen::Ref<Eigen::ArrayXf> cost) override;
  const Eigen::ArrayXf& lastTerm() const override { return energy_; }  // J (before normalisation)
  const TorquePredictor& predictor() const { return *predictor_; }
  std::unique_ptr<TorquePredictor> releasePredictor() { return std::move(predictor_); }
  int lastFallbacks() const { return fallbacks_; }

 private:
  PlannerParams params_;
  PowerModel power_;
  DriveGeometry drive_;
  std::unique_ptr<TorquePredictor> predictor_;
  InertialParams load_;
  bool have_load_ = false;
  const GridDistance* goal_grid_ = nullptr;
  float start_distance_ = 0.0f;
  Eigen::ArrayXf energy_;
  Eigen::ArrayXf pv_, pw_, pvd_, pwd_, tr_, tl_;  // evaluation points, batch × (ramp + 1)
  int fallbacks_ = 0;
};

}  // namespace edwa
