#include "energy_dwa_local_planner/estimation/least_squares_estimator.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <Eigen/Eigenvalues>

#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/dynamics/kinematics.hpp"
#include "energy_dwa_local_planner/dynamics/regressor.hpp"
#include "energy_dwa_local_planner/dynamics/support_loads.hpp"

namespace edwa {

const char* toString(EstimateQuality q) {
  return q == EstimateQuality::kGood ? "good" : (q == EstimateQuality::kWeak ? "weak" : "bad");
}

void LeastSquaresParams::validate(const std::string& p) const {
  requireInRange(sample_period_s, 1e-3, 1.0, p + ".sample_period_s");
  requireInRange(window_s, 2.0 * sample_period_s, 10.0, p + ".window_s");
  requirePositive(force_noise_std_n, p + ".force_noise_std_n");
  requireNonNegative(min_wheel_speed_rps, p + ".min_wheel_speed_rps");
  requirePositive(prior_mass_std_kg, p + ".prior_mass_std_kg");
  requirePositive(prior_com_std_m, p + ".prior_com_std_m");
  requirePositive(prior_inertia_std_kgm2, p + ".prior_inertia_std_kgm2");
  requirePositive(prior_viscous_std_nm_s_per_rad, p + ".prior_viscous_std_nm_s_per_rad");
  requirePositive(prior_coulomb_std_nm, p + ".prior_coulomb_std_nm");
  requirePositive(target_mass_rel_std, p + ".target_mass_rel_std");
  requirePositive(target_com_std_m, p + ".target_com_std_m");
  requireInRange(identified_std_ratio, 1e-6, 1.0, p + ".identified_std_ratio");
  requireNonNegative(model_com_std_m, p + ".model_com_std_m");
  requireNonNegative(model_mass_rel_std, p + ".model_mass_rel_std");
}

LeastSquaresEstimator::LeastSquaresEstimator(const LeastSquaresParams& params, const VehicleSpec& vehicle,
                                             const ResistanceParams& resistance)
    : params_(params), vehicle_(vehicle), resistance_(resistance),
      support_map_(supportLoadMap(vehicle)) {
  params_.validate();
  vehicle_.validate();
  resistance_.validate();
  window_samples_ = static_cast<int>(std::lround(params_.window_s / params_.sample_period_s)) + 1;
  ring_.assign(static_cast<std::size_t>(window_samples_), MotionSample{});
  // Prior: the unloaded vehicle, loose.
  const InertialParams& own = vehicle_.own;
  theta0_ << own.mass_kg, own.mass_kg * own.com_x_m, own.mass_kg * own.com_y_m, own.inertiaAboutP(),
      resistance_.viscous_nm_s_per_rad, resistance_.coulomb_nm, resistance_.viscous_nm_s_per_rad, resistance_.coulomb_nm;
  const double sm = params_.prior_mass_std_kg, sr = params_.prior_com_std_m * (own.mass_kg + sm);
  Eigen::Matrix<double, 8, 1> sd;
  const double cv = params_.prior_viscous_std_nm_s_per_rad, cc = params_.prior_coulomb_std_nm;
  sd << sm, sr, sr, params_.prior_inertia_std_kgm2, cv, cc, cv, cc;
  p0_ = sd.array().square().matrix().asDiagonal();
  reset();
}

void LeastSquaresEstimator::reset() {
  theta_ = theta0_;
  p_ = p0_;
  info_.setZero();
  count_ = used_ = rows_ = 0;
  nis_sum_ = 0.0;
}

void LeastSquaresEstimator::update(const Eigen::Matrix<double, 8, 1>& phi, double y) {
  // Scalar RLS step with measurement variance R (no forgetting: the load is constant).
  const double r = params_.force_noise_std_n * params_.force_noise_std_n;
  const Eigen::Matrix<double, 8, 1> pphi = p_ * phi;
  const double s = r + phi.dot(pphi);
  const Eigen::Matrix<double, 8, 1> k = pphi / s;
  const double e = y - phi.dot(theta_);
  theta_ += k * e;
  p_ -= k * pphi.transpose();
  p_ = 0.5 * (p_ + p_.transpose());
  nis_sum_ += e * e / s;  // normalised innovation: averages 1 when R and the model are right
  ++rows_;
}

void LeastSquaresEstimator::add(const MotionSample& sample) {
  const int n = window_samples_;
  ring_[static_cast<std::size_t>(count_ % n)] = sample;
  if (count_ == 0) first_t_ = sample.t_s;
  last_t_ = sample.t_s;
  ++count_;
  if (count_ < n) return;

  // One row pair for the window ending now: ∫ over its n − 1 intervals by the trapezoid rule.
  const double b = vehicle_.drive.half_track_m;
  Eigen::Matrix<double, 2, 8> y = Eigen::Matrix<double, 2, 8>::Zero();
  Eigen::Vector2d out = Eigen::Vector2d::Zero();
  const MotionSample* prev = nullptr;
  for (int i = 0; i < n; ++i) {
    const MotionSample& s = ring_[static_cast<std::size_t>((count_ + i) % n)];
    const WheelPair phi = wheelSpeeds(s.velocity, vehicle_.drive);
    if (std::min(std::abs(phi.right), std::abs(phi.left)) < params_.min_wheel_speed_rps) return;
    if (prev && std::abs(s.t_s - prev->t_s - params_.sample_period_s) > 0.25 * params_.sample_period_s)
      return;  // a gap or a jump in time: this window is not equally spaced
    const double w = (i == 0 || i == n - 1 ? 0.5 : 1.0) * params_.sample_period_s;
    // Velocity-dependent terms of the regressor (u̇ = 0 part), integrated.
    Eigen::Matrix<double, 2, 8> yi = Eigen::Matrix<double, 2, 8>::Zero();
    yi.leftCols<4>() = inertialRegressor(s.velocity, {});
    if (params_.rolling_model) yi.leftCols<3>() += rollingRegressor(s.velocity, vehicle_, support_map_, resistance_);
    yi.rightCols<4>() = frictionRegressor(s.velocity, vehicle_.drive, resistance_.wheel_speed_smoothing_rps);
    y += w * yi;
    // Efforts are the torque held over the period ending at their stamp (a drive reports its
    // period's mean current): the window's impulse is Σ τ_i dt over the samples after the first.
    if (i > 0) out += params_.sample_period_s * generalizedForce(s.torque_nm, vehicle_.drive);
    prev = &s;
  }
  // The acceleration terms integrate exactly to the change of velocity over the window.
  const MotionSample& first = ring_[static_cast<std::size_t>(count_ % n)];
  const MotionSample& last = sample;
  const BodyAcceleration delta{last.velocity.v_mps - first.velocity.v_mps,
                               last.velocity.omega_rps - first.velocity.omega_rps};
  y.leftCols<4>() += inertialRegressor({0.0, 0.0}, delta);
  // Rows in N·s; the second divided by b so both carry the same noise.
  const double scale = 1.0 / params_.window_s;  // keep the rows in newtons (mean force over the window)
  update(scale * y.row(0).transpose(), scale * out.x());
  update(scale * y.row(1).transpose() / b, scale * out.y() / b);

  // Excitation of the inertial parameters, columns scaled by the prior so units do not matter.
  Eigen::Matrix<double, 2, 4> ys = scale * y.leftCols<4>();
  ys.row(1) /= b;
  for (int j = 0; j < 4; ++j) ys.col(j) *= std::sqrt(p0_(j, j));
  info_ += ys.transpose() * ys;
  ++used_;
}

Eigen::Matrix4d LeastSquaresEstimator::physicalCovariance(bool scaled) const {
  // Delta method: (m, r_x, r_y, I_G) = (θ1, θ2/θ1, θ3/θ1, θ4 − (θ2² + θ3²)/θ1).
  const double t1 = theta_[0], t2 = theta_[1], t3 = theta_[2];
  Eigen::Matrix4d j = Eigen::Matrix4d::Zero();
  j(0, 0) = 1.0;
  j(1, 0) = -t2 / (t1 * t1);
  j(1, 1) = 1.0 / t1;
  j(2, 0) = -t3 / (t1 * t1);
  j(2, 2) = 1.0 / t1;
  j(3, 0) = (t2 * t2 + t3 * t3) / (t1 * t1);
  j(3, 1) = -2.0 * t2 / t1;
  j(3, 2) = -2.0 * t3 / t1;
  j(3, 3) = 1.0;
  // R is a guess; scale the spread by the normalised innovations, which average 1 when R (and the
  // model) are right, so the reported σ follows the data. (Overlapping windows share samples, but
  // the dominant error, velocity noise, enters through Δu, whose endpoints no two windows share.)
  const double scale = scaled && rows_ > 0 ? nis_sum_ / rows_ : 1.0;
  return scale * j * p_.topLeftCorner<4, 4>() * j.transpose();
}

bool LeastSquaresEstimator::converged() const {
  if (used_ < window_samples_ || theta_[0] <= 0.0) return false;
  const Eigen::Matrix4d c = physicalCovariance();
  const bool rx_identified = std::sqrt(physicalCovariance(false)(1, 1)) < params_.identified_std_ratio * params_.prior_com_std_m;
  return rx_identified && std::sqrt(c(0, 0)) < params_.target_mass_rel_std * theta_[0] &&
         std::sqrt(c(1, 1)) < params_.target_com_std_m && std::sqrt(c(2, 2)) < params_.target_com_std_m;
}

LoadEstimate LeastSquaresEstimator::estimate() const {
  LoadEstimate out;
  out.method = method();
  out.samples = used_;
  out.window_s = count_ > 0 ? last_t_ - first_t_ : 0.0;
  if (used_ < window_samples_ || !(theta_[0] > 0.0)) {
    out.quality = EstimateQuality::kBad;
    out.outcome = EstimateOutcome::kTooLittleData;
    out.status = "too little data: " + std::to_string(used_) + " windows of motion";
    out.inertial = vehicle_.own;
    return out;
  }
  out.inertial = inertialParams(theta_.head<4>());
  out.covariance = physicalCovariance();
  out.covariance(0, 0) += std::pow(params_.model_mass_rel_std * out.inertial.mass_kg, 2);
  out.covariance(1, 1) += params_.model_com_std_m * params_.model_com_std_m;
  out.covariance(2, 2) += params_.model_com_std_m * params_.model_com_std_m;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eig(info_);
  const double lo = std::max(eig.eigenvalues().minCoeff(), 1e-300);
  out.condition_number = eig.eigenvalues().maxCoeff() / lo;

  // r_x is identified once the data, not the prior, fix it: its posterior σ for the assumed noise
  // R (not rescaled by the residuals, which vanish on clean data) well below its prior σ.
  const double prior_rx_std = params_.prior_com_std_m;
  out.com_x_identified = std::sqrt(physicalCovariance(false)(1, 1)) < params_.identified_std_ratio * prior_rx_std;
  std::string notes;
  if (!out.com_x_identified) {
    out.inertial.com_x_m = vehicle_.own.com_x_m;  // say so rather than guess: keep the prior's value
    out.covariance(1, 1) = prior_rx_std * prior_rx_std;
    notes += "r_x not identifiable (no turning while moving yet); ";
  }
  // Physical bounds: m > 0, CoM on the deck, I_G > 0.
  bool clipped = false;
  const double half_l = 0.5 * vehicle_.body_length_m, half_w = 0.5 * vehicle_.body_width_m;
  const auto clip = [&](double& value, double lo_v, double hi_v) {
    const double c = std::clamp(value, lo_v, hi_v);
    clipped |= c != value;
    value = c;
  };
  clip(out.inertial.mass_kg, 0.5 * vehicle_.own.mass_kg, 20.0 * vehicle_.own.mass_kg);
  clip(out.inertial.com_x_m, -half_l, half_l);
  clip(out.inertial.com_y_m, -half_w, half_w);
  clip(out.inertial.inertia_com_kgm2, 0.1 * vehicle_.own.inertia_com_kgm2, 1e4);
  if (clipped) notes += "a parameter hit its physical bound; ";

  const bool mass_ok = out.massStd() < 3.0 * params_.target_mass_rel_std * out.inertial.mass_kg;
  const bool com_ok = out.comYStd() < 3.0 * params_.target_com_std_m + params_.model_com_std_m;
  if (clipped || !mass_ok || !com_ok) out.quality = (mass_ok || com_ok) && !clipped ? EstimateQuality::kWeak : EstimateQuality::kBad;
  else out.quality = out.com_x_identified ? EstimateQuality::kGood : EstimateQuality::kWeak;
  char buf[200];
  std::snprintf(buf, sizeof(buf), "m %.1f +/- %.1f kg, r_x %.3f +/- %.3f m, r_y %.3f +/- %.3f m from %d windows (%.1f s)",
                out.inertial.mass_kg, out.massStd(), out.inertial.com_x_m, out.comXStd(), out.inertial.com_y_m,
                out.comYStd(), used_, out.window_s);
  out.status = notes + buf;
  return out;
}

}  // namespace edwa
