#include "energy_dwa_local_planner/planning/energy_critic.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "energy_dwa_local_planner/dynamics/kinematics.hpp"

namespace edwa {

namespace {
constexpr double kMinProgressM = 0.05;  // per_metre: below this progress, energy per metre saturates
// 3-point Gauss–Legendre on [0, 1]: exact for a ramp's power up to degree 5 in time.
constexpr double kNode[3] = {0.5 - 0.3872983346207417, 0.5, 0.5 + 0.3872983346207417};
constexpr double kWeight[3] = {5.0 / 18.0, 8.0 / 18.0, 5.0 / 18.0};
// Evaluation points per candidate: 3 while both v and ω ramp, 3 while the longer ramp goes on
// alone, 1 for the held sample.
constexpr int kPer = 7;
}  // namespace

EnergyCritic::EnergyCritic(const PlannerParams& params, const PowerModel& power, const DriveGeometry& drive,
                           std::unique_ptr<TorquePredictor> predictor, const InertialParams& load, double weight)
    : Critic(weight), params_(params), power_(power), drive_(drive), predictor_(std::move(predictor)) {
  setLoad(load);
}

void EnergyCritic::setLoad(const InertialParams& load) {
  predictor_->setLoad(load);
  load_ = load;
  learnLoad();
}

double EnergyCritic::powerW(float v, float w, float v_dot, float w_dot) {
  float tr = 0.0f, tl = 0.0f;
  predictor_->predict(1, {&v, &w, &v_dot, &w_dot}, &tr, &tl);
  return power_.motorPowerW({tr, tl}, wheelSpeeds({v, w}, drive_)).sum();
}

void EnergyCritic::learnLoad() {
  // e_cruise: straight at max_vel_x. A(v): accelerating from v to max_vel_x at acc_lim_x costs
  // this much more than cruising the distance the ramp covers (the kinetic energy, which is not
  // recovered, and the copper loss of the accelerating torque).
  const double vmax = std::max(params_.max_vel_x, 1e-3), a = params_.acc_lim_x;
  cruise_j_per_m_ = powerW(static_cast<float>(vmax), 0.0f, 0.0f, 0.0f) / vmax;
  for (int i = 0; i < kSpeedTable; ++i) {
    const double v = vmax * i / (kSpeedTable - 1), t = (vmax - v) / a, dist = 0.5 * (v + vmax) * t;
    double e = 0.0;
    for (int q = 0; q < 3; ++q) e += kWeight[q] * t * powerW(static_cast<float>(v + a * kNode[q] * t), 0.0f, static_cast<float>(a), 0.0f);
    accel_j_[i] = static_cast<float>(std::max(0.0, e - cruise_j_per_m_ * dist));
  }
  // The stop at the goal: braking at a from v costs E_stop(v, a) (power clipped at zero: without
  // regeneration hard braking draws little, a long gentle stop draws idle power for longer).
  // S(v) = E_stop(v, a) − e_cruise v²/2a is what the stop costs beyond cruising its distance; the
  // deceleration is the one whose stop from cruising speed costs least, within acc_lim_x.
  const auto stopEnergy = [&](double v, double decel) {
    constexpr int kSteps = 24;  // midpoint rule: the clipping makes the integrand kinked
    const double t = v / decel;
    double e = 0.0;
    for (int q = 0; q < kSteps; ++q)
      e += t / kSteps * powerW(static_cast<float>(v - decel * t * (q + 0.5) / kSteps), 0.0f, static_cast<float>(-decel), 0.0f);
    return e;
  };
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < kDecelChoices; ++i) {
    const double decel = a * (0.25 + 0.75 * i / (kDecelChoices - 1));
    const double j = stopEnergy(vmax, decel) - cruise_j_per_m_ * vmax * vmax / (2.0 * decel);
    if (j < best) best = j, stop_decel_ = decel;
  }
  for (int i = 0; i < kSpeedTable; ++i) {
    const double v = vmax * i / (kSpeedTable - 1);
    stop_j_[i] = static_cast<float>(v > 0.0 ? stopEnergy(v, stop_decel_) - cruise_j_per_m_ * v * v / (2.0 * stop_decel_) : 0.0);
  }
  // T(ψ): turning in place by ψ at the goal (yaw rate up at acc_lim_theta to at most
  // max_vel_theta and down again), idle power included: what arriving misaligned costs.
  const double wmax = std::max(params_.max_vel_theta, 1e-3), aw = params_.acc_lim_theta;
  for (int i = 0; i < kSpeedTable; ++i) {
    const double psi = M_PI * i / (kSpeedTable - 1);
    const double wpeak = std::min(wmax, std::sqrt(aw * psi)), t_ramp = wpeak / aw;
    const double t_hold = wpeak > 0.0 ? std::max(0.0, psi - wpeak * t_ramp) / wpeak : 0.0;
    constexpr int kSteps = 24;
    double e = 0.0;
    for (int q = 0; q < kSteps; ++q) {  // up, hold, down
      const double u = (q + 0.5) / kSteps;
      e += t_ramp / kSteps * powerW(0.0f, static_cast<float>(wpeak * u), 0.0f, static_cast<float>(aw));
      e += t_ramp / kSteps * powerW(0.0f, static_cast<float>(wpeak * (1.0 - u)), 0.0f, static_cast<float>(-aw));
    }
    e += t_hold * powerW(0.0f, static_cast<float>(wpeak), 0.0f, 0.0f);
    turn_j_[i] = static_cast<float>(e);
  }
}

float EnergyCritic::turnEnergy(float turn_rad) const {
  const float x = std::min(std::abs(turn_rad) / static_cast<float>(M_PI), 1.0f) * (kSpeedTable - 1);
  const int i = std::min(static_cast<int>(x), kSpeedTable - 2);
  return turn_j_[i] + (x - i) * (turn_j_[i + 1] - turn_j_[i]);
}

float EnergyCritic::stopEnergy(float v) const {
  const float x = std::min(std::abs(v) / static_cast<float>(std::max(params_.max_vel_x, 1e-3)), 1.0f) * (kSpeedTable - 1);
  const int i = std::min(static_cast<int>(x), kSpeedTable - 2);
  return stop_j_[i] + (x - i) * (stop_j_[i + 1] - stop_j_[i]);
}

float EnergyCritic::accelerationEnergy(float v) const {
  const float x = std::min(std::abs(v) / static_cast<float>(std::max(params_.max_vel_x, 1e-3)), 1.0f) * (kSpeedTable - 1);
  const int i = std::min(static_cast<int>(x), kSpeedTable - 2);
  return accel_j_[i] + (x - i) * (accel_j_[i + 1] - accel_j_[i]);
}

void EnergyCritic::prepare(const PlanningContext& context) {
  goal_grid_ = context.goal_distance;
  start_distance_ = goal_grid_ ? goal_grid_->at(static_cast<float>(context.robot.x_m), static_cast<float>(context.robot.y_m)) : 0.0f;
  goal_final_ = context.goal_is_final;
  goal_yaw_ = static_cast<float>(context.goal_yaw_rad);
  yaw_tol_ = static_cast<float>(context.yaw_tolerance_rad);
  plan_turn_j_ = goal_final_ ? turnEnergy(static_cast<float>(context.plan_arrival_turn_rad)) : 0.0f;
}

void EnergyCritic::score(const Rollouts& r, Eigen::Ref<Eigen::ArrayXf> cost) {
  // Weight 0 (the general DWA, E0): the planner does not run it; called anyway, it adds nothing.
  if (weight() == 0.0) return;
  scored_ = true;
  const int n = r.batch * kPer;
  if (energy_.size() != r.batch) energy_.resize(r.batch), term_.resize(r.batch);
  if (pv_.size() != n)
    for (Eigen::ArrayXf* a : {&pv_, &pw_, &pvd_, &pwd_, &tr_, &tl_}) a->resize(n);  // once per configuration
  // Each rollout is counted up to its end (Rollouts::end_step: the goal, or the horizon).
  // Phase A: both ramps run, [0, t_a]; phase B: the longer one alone, [t_a, t_b]; then the hold.
  // Each phase is cut at the rollout's end (the goal, or the horizon).
  for (int b = 0; b < r.batch; ++b) {
    const float end_s = r.end_step[b] * r.dt;
    const float tv = std::min(r.ramp_v_s[b], end_s), tw = std::min(r.ramp_w_s[b], end_s);
    const float ta = std::min(tv, tw), tb = std::max(tv, tw);
    for (int q = 0; q < 3; ++q) {
      const int i = b * kPer + q, j = i + 3;
      const float t = static_cast<float>(kNode[q]) * ta;
      pv_[i] = r.v0 + r.v_accel[b] * t, pw_[i] = r.w0 + r.w_accel[b] * t;
      pvd_[i] = r.v_accel[b], pwd_[i] = r.w_accel[b];
      const float u = ta + static_cast<float>(kNode[q]) * (tb - ta);
      pv_[j] = r.v0 + r.v_accel[b] * std::min(u, tv), pw_[j] = r.w0 + r.w_accel[b] * std::min(u, tw);
      pvd_[j] = tv > ta ? r.v_accel[b] : 0.0f, pwd_[j] = tw > ta ? r.w_accel[b] : 0.0f;
    }
    const int i = b * kPer + 6;
    pv_[i] = r.v_sample[b], pw_[i] = r.w_sample[b], pvd_[i] = 0.0f, pwd_[i] = 0.0f;
  }
  fallbacks_ = predictor_->predict(n, {pv_.data(), pw_.data(), pvd_.data(), pwd_.data()}, tr_.data(), tl_.data());
  const EnergyNormalization norm = params_.energy_normalization;
  const float start_value = cruise_j_per_m_ * start_distance_ + accelerationEnergy(r.v0);
  for (int b = 0; b < r.batch; ++b) {
    const int end = r.end_step[b];
    const double end_s = end * r.dt;
    const double tv = std::min<double>(r.ramp_v_s[b], end_s), tw = std::min<double>(r.ramp_w_s[b], end_s);
    const double ta = std::min(tv, tw), tb = std::max(tv, tw), span[3] = {ta, tb - ta, end_s - tb};
    double e = 0.0;
    for (int q = 0; q < kPer; ++q) {
      const int i = b * kPer + q;
      const WheelPair speed = wheelSpeeds({pv_[i], pw_[i]}, drive_);
      const double p = power_.motorPowerW({tr_[i], tl_[i]}, speed).sum();
      e += p * (q < 6 ? kWeight[q % 3] * span[q / 3] : span[2]);
    }
    energy_[b] = static_cast<float>(e);
    double term = e;
    if (norm != EnergyNormalization::kPerHorizon) {
      // Progress toward the goal through free space, at most the arc driven either way (the grid
      // is a cell-resolution estimate; outside it, or from an unreachable start, it means little).
      // A rollout that arrives ends at its braking point: what is left is the stop.
      const float arc = r.arc_length[b], v_end = r.v(b, end - 1);
      const bool arrived = end < r.steps;
      const float left = arrived ? v_end * v_end / (2.0f * static_cast<float>(stop_decel_))
                                 : goal_grid_ ? goal_grid_->at(r.x(b, end), r.y(b, end)) : start_distance_ - arc;
      const float progress = std::clamp(start_distance_ - left, -arc, arc);
      if (norm == EnergyNormalization::kToGoal) {
        // The energy to the goal from here: this rollout's, then cruising what is left, after
        // getting back to cruising speed (or, arrived, the stop's beyond cruising its distance);
        // relative to the same estimate from the start.
        // At the goal the SGV turns in place to its yaw: an arrival pays for the turn it leaves;
        // the rest are assumed to arrive along the plan. (Judging the others by the straight line
        // on to the goal was tried: its jump where it starts to apply made standing still look
        // cheapest just outside it, and a curved way in needs no turn at all.)
        float value_after = plan_turn_j_ + accelerationEnergy(v_end);
        if (arrived) {
          const float turn = std::abs(wrapAngle(goal_yaw_ - r.yaw(b, end))) - yaw_tol_;
          value_after = stopEnergy(v_end) + turnEnergy(std::max(turn, 0.0f));
        }
        term = e + cruise_j_per_m_ * (start_distance_ - progress) + value_after - start_value;
      } else {
        term = e / std::max(static_cast<double>(progress), kMinProgressM);
      }
    }
    term_[b] = static_cast<float>(term);
    cost[b] += static_cast<float>(weight() * term);
  }
}

}  // namespace edwa
