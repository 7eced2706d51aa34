#include "energy_dwa_local_planner/planning/energy_critic.hpp"

#include <algorithm>
#include <cmath>

#include "energy_dwa_local_planner/dynamics/kinematics.hpp"

namespace edwa {

namespace {
constexpr double kMinProgressM = 0.05;  // per_metre: below this progress, energy per metre saturates
// 3-point Gauss–Legendre on [0, 1]: exact for a ramp's power up to degree 5 in time.
constexpr double kNode[3] = {0.5 - 0.3872983346207417, 0.5, 0.5 + 0.3872983346207417};
constexpr double kWeight[3] = {5.0 / 18.0, 8.0 / 18.0, 5.0 / 18.0};
constexpr int kPer = 4;  // evaluation points per candidate: 3 on the ramp, 1 for the held sample
}  // namespace

EnergyCritic::EnergyCritic(const PlannerParams& params, const PowerModel& power, const DriveGeometry& drive,
                           std::unique_ptr<TorquePredictor> predictor)
    : params_(params), power_(power), drive_(drive), predictor_(std::move(predictor)) {}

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
  goal_x_ = static_cast<float>(context.local_goal.x_m), goal_y_ = static_cast<float>(context.local_goal.y_m);
  goal_tol_ = static_cast<float>(context.goal_tolerance_m);
  const InertialParams& l = context.load;
  if (!have_load_ || l.mass_kg != load_.mass_kg || l.com_x_m != load_.com_x_m || l.com_y_m != load_.com_y_m ||
      l.inertia_com_kgm2 != load_.inertia_com_kgm2) {
    predictor_->setLoad(l);  // a new load (a station): may allocate, rarely
    load_ = l;
    have_load_ = true;
    learnLoad();
  }
}

void EnergyCritic::score(const Rollouts& r, Eigen::Ref<Eigen::ArrayXf> cost) {
  const int n = r.batch * kPer;
  if (energy_.size() != r.batch) energy_.resize(r.batch), term_.resize(r.batch), end_step_.resize(r.batch);
  if (pv_.size() != n)
    for (Eigen::ArrayXf* a : {&pv_, &pw_, &pvd_, &pwd_, &tr_, &tl_}) a->resize(n);  // once per configuration
  // Where each rollout ends: where it can stop inside the goal tolerance, if it gets there while
  // the goal is the plan's, else after the horizon.
  end_step_.setConstant(r.steps);
  arrived_ = 0;
  const float tol = goal_tol_, two_a = 2.0f * static_cast<float>(params_.acc_lim_x);
  if (goal_final_ && std::hypot(r.x(0, 0) - goal_x_, r.y(0, 0) - goal_y_) <= r.arc_length.maxCoeff() + tol)
    for (int b = 0; b < r.batch; ++b)
      for (int k = 1; k <= r.steps; ++k) {
        const float v = r.v(b, k - 1);
        if (std::hypot(r.x(b, k) - goal_x_, r.y(b, k) - goal_y_) + v * v / two_a <= tol) {
          end_step_[b] = k, ++arrived_;
          break;
        }
      }
  for (int b = 0; b < r.batch; ++b) {
    const float ramp = std::min(r.ramp_s[b], end_step_[b] * r.dt);  // the part of the ramp before the end
    for (int q = 0; q < 3; ++q) {
      const int i = b * kPer + q;
      const float t = static_cast<float>(kNode[q]) * ramp;
      pv_[i] = r.v0 + r.v_accel[b] * t, pw_[i] = r.w0 + r.w_accel[b] * t;
      pvd_[i] = r.v_accel[b], pwd_[i] = r.w_accel[b];
    }
    const int i = b * kPer + 3;
    pv_[i] = r.v_sample[b], pw_[i] = r.w_sample[b], pvd_[i] = 0.0f, pwd_[i] = 0.0f;
  }
  fallbacks_ = predictor_->predict(n, {pv_.data(), pw_.data(), pvd_.data(), pwd_.data()}, tr_.data(), tl_.data());
  const EnergyNormalization norm = params_.energy_normalization;
  const float start_value = cruise_j_per_m_ * start_distance_ + accelerationEnergy(r.v0);
  for (int b = 0; b < r.batch; ++b) {
    const int end = end_step_[b];
    const double end_s = end * r.dt, ramp = std::min<double>(r.ramp_s[b], end_s), hold = end_s - ramp;
    double e = 0.0;
    for (int q = 0; q < kPer; ++q) {
      const int i = b * kPer + q;
      const WheelPair speed = wheelSpeeds({pv_[i], pw_[i]}, drive_);
      const double p = power_.motorPowerW({tr_[i], tl_[i]}, speed).sum();
      e += p * (q < 3 ? kWeight[q] * ramp : hold);
    }
    energy_[b] = static_cast<float>(e);
    double term = e;
    if (norm != EnergyNormalization::kPerHorizon) {
      // Progress toward the goal through free space, at most the arc driven either way (the grid
      // is a cell-resolution estimate; outside it, or from an unreachable start, it means little).
      const float arc = r.arc_length[b];
      const float left = end < r.steps ? 0.0f : goal_grid_ ? goal_grid_->at(r.x(b, end), r.y(b, end)) : start_distance_ - arc;
      const float progress = std::clamp(start_distance_ - left, -arc, arc);
      if (norm == EnergyNormalization::kToGoal) {
        // The energy to the goal from here: this rollout's, then cruising what is left, after
        // getting back to cruising speed; relative to the same estimate from the start.
        const float value_after = end < r.steps ? 0.0f : accelerationEnergy(r.v(b, r.steps - 1));
        term = e + cruise_j_per_m_ * (start_distance_ - progress) + value_after - start_value;
      } else {
        term = e / std::max(static_cast<double>(progress), kMinProgressM);
      }
    }
    term_[b] = static_cast<float>(term);
    cost[b] += static_cast<float>(params_.energy_scale * term);
  }
}

}  // namespace edwa
