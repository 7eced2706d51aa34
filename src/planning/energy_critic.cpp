#include "energy_dwa_local_planner/planning/energy_critic.hpp"

#include <algorithm>

#include "energy_dwa_local_planner/dynamics/kinematics.hpp"

namespace edwa {

namespace {
constexpr double kMinProgressM = 0.05;  // below this progress, energy per metre saturates
}

EnergyCritic::EnergyCritic(const PlannerParams& params, const PowerModel& power, const DriveGeometry& drive,
                           std::unique_ptr<TorquePredictor> predictor)
    : params_(params), power_(power), drive_(drive), predictor_(std::move(predictor)) {}

void EnergyCritic::prepare(const PlanningContext& context) {
  goal_grid_ = context.goal_distance;
  start_distance_ = goal_grid_ ? goal_grid_->at(static_cast<float>(context.robot.x_m), static_cast<float>(context.robot.y_m)) : 0.0f;
  const InertialParams& l = context.load;
  if (!have_load_ || l.mass_kg != load_.mass_kg || l.com_x_m != load_.com_x_m || l.com_y_m != load_.com_y_m ||
      l.inertia_com_kgm2 != load_.inertia_com_kgm2) {
    predictor_->setLoad(l);  // a new load (a station): may allocate, rarely
    load_ = l;
    have_load_ = true;
  }
}

void EnergyCritic::score(const Rollouts& r, Eigen::Ref<Eigen::ArrayXf> cost) {
  const int per = r.ramp_steps + 1;  // ramp points, then the held sample
  const int n = r.batch * per;
  if (energy_.size() != r.batch) energy_.resize(r.batch);
  if (pv_.size() != n)
    for (Eigen::ArrayXf* a : {&pv_, &pw_, &pvd_, &pwd_, &tr_, &tl_}) a->resize(n);  // once per configuration
  for (int b = 0; b < r.batch; ++b) {
    for (int k = 0; k < r.ramp_steps; ++k) {
      const int i = b * per + k;
      pv_[i] = r.v(b, k), pw_[i] = r.w(b, k), pvd_[i] = r.v_accel[b], pwd_[i] = r.w_accel[b];
    }
    const int i = b * per + r.ramp_steps;
    pv_[i] = r.v_sample[b], pw_[i] = r.w_sample[b], pvd_[i] = 0.0f, pwd_[i] = 0.0f;
  }
  fallbacks_ = predictor_->predict(n, {pv_.data(), pw_.data(), pvd_.data(), pwd_.data()}, tr_.data(), tl_.data());
  const double dt = r.dt, hold_s = (r.steps - r.ramp_steps) * r.dt;
  const bool per_metre = params_.energy_normalization == EnergyNormalization::kPerMetre;
  for (int b = 0; b < r.batch; ++b) {
    double e = 0.0;
    for (int k = 0; k <= r.ramp_steps; ++k) {
      const int i = b * per + k;
      const WheelPair speed = wheelSpeeds({pv_[i], pw_[i]}, drive_);
      const double p = power_.motorPowerW({tr_[i], tl_[i]}, speed).sum();
      e += p * (k < r.ramp_steps ? dt : hold_s);
    }
    energy_[b] = static_cast<float>(e);
    double normalised = e;
    if (per_metre) {  // J per metre of progress toward the goal, through free space
      const float progress = goal_grid_ ? start_distance_ - goal_grid_->at(r.x(b, r.steps), r.y(b, r.steps)) : r.arc_length[b];
      normalised = e / std::max(static_cast<double>(progress), kMinProgressM);
    }
    cost[b] += static_cast<float>(params_.energy_scale * normalised);
  }
}

}  // namespace edwa
