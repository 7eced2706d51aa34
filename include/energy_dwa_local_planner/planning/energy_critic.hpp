// EnergyCritic: δ·E of eq. 9, the paper's addition to DWA. Each candidate's velocity profile
// (current velocity → sample over the ramp, then held) goes through the torque predictor (model 2
// or the inverse dynamics) and the power model to the electrical energy of the rollout:
//   E = T_r Σ_q w_q P(τ(u(t_q), u̇), φ̇(u(t_q))) + (T − T_r) P(τ(u_s, 0), φ̇(u_s))
// with 3-point Gauss–Legendre over the ramp (duration T_r, constant acceleration: exact for
// polynomial power up to degree 5) and one point for the hold: 4 predictions per candidate
// instead of one per step. A rollout that can stop inside the goal tolerance is counted only up
// to there: the section ends at the goal.
// The term the cost adds (energy_normalization):
//  - to_goal (default): the energy still to spend to reach the goal, estimated as
//      E + e_cruise · d_left + A(v_end)      (minus the same estimate from the start)
//    where d_left is the free-space distance left after the rollout (the goal grid), e_cruise the
//    J/m of the loaded SGV cruising straight at max_vel_x, and A(v) what getting back from v to
//    cruising speed costs beyond cruising (without regeneration a stop loses the kinetic energy).
//    So standing still costs its idle energy and gains nothing, braking costs what re-starting
//    will, and an energy-hungry path or profile costs what it costs.
//  - per_metre: E per metre of progress (at least 5 cm). Kept for comparison: where no candidate
//    can make progress within the horizon (an obstacle ahead, a turn first) standing still has
//    the lowest J/m and the robot stalls.
//  - per_horizon: E alone, which favours slow motion.
// δ = 0 is the general DWA.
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
  // What each candidate's cost got per unit of energy_scale: the term of energy_normalization
  // (to_goal, per_horizon: J; per_metre: J/m). RViz colours the candidates by it.
  const Eigen::ArrayXf& lastNormalizedTerm() const { return term_; }
  const TorquePredictor& predictor() const { return *predictor_; }
  std::unique_ptr<TorquePredictor> releasePredictor() { return std::move(predictor_); }
  int lastFallbacks() const { return fallbacks_; }
  double cruiseEnergyPerMetre() const { return cruise_j_per_m_; }  // e_cruise (J/m) for the current load
  float accelerationEnergy(float v) const;  // A(v) (J) for the current load
  int lastArrivals() const { return arrived_; }  // candidates that reached the goal last cycle

 private:
  static constexpr int kSpeedTable = 17;
  double powerW(float v, float w, float v_dot, float w_dot);  // one prediction (set-up only)
  void learnLoad();  // e_cruise and A(v) for the predictor's load

  PlannerParams params_;
  PowerModel power_;
  DriveGeometry drive_;
  std::unique_ptr<TorquePredictor> predictor_;
  InertialParams load_;
  bool have_load_ = false;
  const GridDistance* goal_grid_ = nullptr;
  float start_distance_ = 0.0f;
  bool goal_final_ = false;
  float goal_x_ = 0.0f, goal_y_ = 0.0f, goal_tol_ = 0.1f;
  float cruise_j_per_m_ = 0.0f;
  float accel_j_[kSpeedTable] = {};
  int arrived_ = 0;
  Eigen::ArrayXf energy_, term_;
  Eigen::ArrayXi end_step_;  // step where each rollout ends (the goal, or the horizon)
  Eigen::ArrayXf pv_, pw_, pvd_, pwd_, tr_, tl_;  // evaluation points, batch × (ramp + 1)
  int fallbacks_ = 0;
};

}  // namespace edwa
