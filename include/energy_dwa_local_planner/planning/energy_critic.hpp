// EnergyCritic: δ·E of eq. 9, the paper's addition to DWA. Each candidate's velocity profile
// (v and ω each ramp from the current velocity to the sample, then hold) goes through the torque
// predictor (model 2 or the inverse dynamics) and the power model to the electrical energy of the
// rollout:
//   E = T_a Σ_q w_q P(u(t_q)) + (T_b − T_a) Σ_q w_q P(u(T_a + ...)) + (T − T_b) P(u_s)
// with 3-point Gauss–Legendre over the phase where both ramp ([0, T_a]) and over the phase where
// the longer ramp goes on alone ([T_a, T_b]) (constant accelerations in each: exact for
// polynomial power up to degree 5), and one point for the hold: 7 predictions per candidate
// instead of one per step. A rollout is counted up to its end (Rollouts::end_step): the horizon,
// or its braking point for the goal.
// The term the cost adds (energy_normalization):
//  - to_goal (default): the energy still to spend to reach the goal, estimated as
//      E + e_cruise · d_left + A(v_end)      (minus the same estimate from the start)
//    where d_left is the free-space distance left after the rollout (the goal grid), e_cruise the
//    J/m of the loaded SGV cruising straight at max_vel_x, and A(v) what getting back from v to
//    cruising speed costs beyond cruising (without regeneration a stop loses the kinetic energy).
//    So standing still costs its idle energy and gains nothing, braking costs what re-starting
//    will, and an energy-hungry path or profile costs what it costs. A rollout that arrives at the
//    goal ends at its braking point (Rollouts::end_step): d_left is then its braking distance
//    v²/2a and A is replaced by S(v), what the stop costs beyond cruising that distance, with a
//    the deceleration of the cheapest stop for the load (stopDeceleration(); the planner brakes
//    at it from there). At the goal the SGV turns in place to the goal's yaw: an arrival adds
//    T(ψ), the energy of that turn for the heading it arrives with; the others add the turn that
//    arriving along the plan would leave. So arriving aligned is worth what the turn costs.
//  - per_metre: E per metre of progress (at least 5 cm). Kept for comparison: where no candidate
//    can make progress within the horizon (an obstacle ahead, a turn first) standing still has
//    the lowest J/m and the robot stalls.
//  - per_horizon: E alone, which favours slow motion.
// The weight is δ (energy_scale); δ = 0 is the general DWA (the planner then skips the critic).
#pragma once

#include <memory>

#include "energy_dwa_local_planner/energy/power_model.hpp"
#include "energy_dwa_local_planner/planning/critic.hpp"
#include "energy_dwa_local_planner/planning/planner_params.hpp"
#include "energy_dwa_local_planner/planning/torque_predictor.hpp"

namespace edwa {

class EnergyCritic final : public Critic {
 public:
  // `load`: the loaded SGV it starts with (setLoad changes it).
  EnergyCritic(const PlannerParams& params, const PowerModel& power, const DriveGeometry& drive,
               std::unique_ptr<TorquePredictor> predictor, const InertialParams& load, double weight);
  const char* name() const override { return "energy"; }
  // A new load (at a station; DwaPlanner::setLoad checked it): the predictor's and the critic's
  // per-load tables. May allocate; not called from the control cycle.
  void setLoad(const InertialParams& load);
  const InertialParams& load() const { return load_; }
  void prepare(const PlanningContext& context) override;
  void score(const Rollouts& r, Eigen::Ref<Eigen::ArrayXf> cost) override;
  // J (before normalisation); empty while the critic does not run (weight 0 or disabled).
  const Eigen::ArrayXf& lastTerm() const override { return scored_ && runs() ? energy_ : none_; }
  // What each candidate's cost got per unit of energy_scale: the term of energy_normalization
  // (to_goal, per_horizon: J; per_metre: J/m). RViz colours the candidates by it.
  const Eigen::ArrayXf& lastNormalizedTerm() const { return scored_ && runs() ? term_ : none_; }
  const TorquePredictor& predictor() const { return *predictor_; }
  std::unique_ptr<TorquePredictor> releasePredictor() { return std::move(predictor_); }
  int lastFallbacks() const { return fallbacks_; }
  double cruiseEnergyPerMetre() const { return cruise_j_per_m_; }  // e_cruise (J/m) for the current load
  float accelerationEnergy(float v) const;  // A(v) (J) for the current load
  // The deceleration of the cheapest stop at the goal for the current load (m/s², within
  // acc_lim_x), and S(v): that stop from v beyond cruising its distance (J).
  double stopDeceleration() const { return stop_decel_; }
  float stopEnergy(float v) const;
  // T(ψ): turning in place by ψ (rad) at the goal, for the current load (J).
  float turnEnergy(float turn_rad) const;

 private:
  static constexpr int kSpeedTable = 17;
  static constexpr int kDecelChoices = 7;
  double powerW(float v, float w, float v_dot, float w_dot);  // one prediction (set-up only)
  void learnLoad();  // e_cruise and A(v) for the predictor's load

  PlannerParams params_;
  PowerModel power_;
  DriveGeometry drive_;
  std::unique_ptr<TorquePredictor> predictor_;
  InertialParams load_;
  const GridDistance* goal_grid_ = nullptr;
  float start_distance_ = 0.0f;
  float cruise_j_per_m_ = 0.0f;
  float accel_j_[kSpeedTable] = {};
  float stop_j_[kSpeedTable] = {};
  float turn_j_[kSpeedTable] = {};
  bool goal_final_ = false;
  float goal_yaw_ = 0.0f, yaw_tol_ = 0.1f, plan_turn_j_ = 0.0f;
  double stop_decel_ = 1.0;
  Eigen::ArrayXf energy_, term_;
  Eigen::ArrayXf none_;   // what lastTerm() gives while skipped
  bool scored_ = false;   // it has scored since it was made
  Eigen::ArrayXf pv_, pw_, pvd_, pwd_, tr_, tl_;  // evaluation points, batch × kPer
  int fallbacks_ = 0;
};

}  // namespace edwa
