#include "energy_dwa_local_planner/sim/velocity_controller.hpp"

#include <algorithm>
#include <cmath>

#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/dynamics/kinematics.hpp"
#include "energy_dwa_local_planner/dynamics/regressor.hpp"

namespace edwa {
namespace {

double sat(double x) { return std::clamp(x, -1.0, 1.0); }

}  // namespace

void AsmcGains::validate(const std::string& p) const {
  for (const auto& [v, n] : {std::pair{lambda_v, "lambda_v"}, {lambda_w, "lambda_w"}, {k_v, "k_v"}, {k_w, "k_w"},
                             {boundary_v, "boundary_v"}, {boundary_w, "boundary_w"}, {torque_limit_nm, "torque_limit_nm"}})
    requirePositive(v, p + "." + n);
  for (const auto& [v, n] : {std::pair{eta_v, "eta_v"}, {eta_w, "eta_w"}, {gamma_mass, "gamma_mass"},
                             {gamma_moment, "gamma_moment"}, {gamma_inertia, "gamma_inertia"},
                             {gamma_friction, "gamma_friction"}, {traction_mu, "traction_mu"}})
    requireNonNegative(v, p + "." + n);
}

AdaptiveSlidingModeController::AdaptiveSlidingModeController(const AsmcGains& gains, const InertialParams& nominal,
                                                             const DriveGeometry& drive, double wheel_speed_smoothing_rps,
                                                             const Eigen::Matrix<double, 2, 3>& wheel_loads)
    : gains_(gains), nominal_(nominal), drive_(drive), eps_(wheel_speed_smoothing_rps), wheel_loads_(wheel_loads) {
  setWheelLoad(nominal);
  gains_.validate();
  nominal_.validate("controller.nominal");
  drive_.validate();
  reset();
}

void AdaptiveSlidingModeController::setWheelLoad(const InertialParams& l) {
  wheel_normal_n_ = wheel_loads_ * Eigen::Vector3d(l.mass_kg, l.mass_kg * l.com_x_m, l.mass_kg * l.com_y_m);
}

void AdaptiveSlidingModeController::reset() {
  theta_.setZero();
  theta_.head<4>() = parameterVector(nominal_);
  integral_.setZero();
}

WheelPair AdaptiveSlidingModeController::torque(const BodyVelocity& u, const BodyVelocity& ref,
                                                const BodyAcceleration& ref_rate, double dt) {
  const Eigen::Vector2d e(ref.v_mps - u.v_mps, ref.omega_rps - u.omega_rps);
  const Eigen::Vector2d lambda(gains_.lambda_v, gains_.lambda_w);
  const Eigen::Vector2d s = e + lambda.cwiseProduct(integral_);
  const BodyAcceleration a_r{ref_rate.v_dot_mps2 + gains_.lambda_v * e.x(),
                             ref_rate.omega_dot_rps2 + gains_.lambda_w * e.y()};
  Eigen::Matrix<double, 2, 8> y;
  y << inertialRegressor(u, a_r), frictionRegressor(u, drive_, eps_);

  Eigen::Vector2d f = y * theta_;
  f.x() += gains_.k_v * s.x() + gains_.eta_v * sat(s.x() / gains_.boundary_v);
  f.y() += gains_.k_w * s.y() + gains_.eta_w * sat(s.y() / gains_.boundary_w);
  WheelPair tau = wheelTorques(f, drive_);
  double limit_r = gains_.torque_limit_nm, limit_l = gains_.torque_limit_nm;
  if (gains_.traction_mu > 0.0) {
    const double grip = gains_.traction_mu * drive_.wheel_radius_m;
    limit_r = std::clamp(grip * wheel_normal_n_.x(), 0.0, limit_r);
    limit_l = std::clamp(grip * wheel_normal_n_.y(), 0.0, limit_l);
  }
  const bool saturated = std::abs(tau.right) > limit_r || std::abs(tau.left) > limit_l;
  tau.right = std::clamp(tau.right, -limit_r, limit_r);
  tau.left = std::clamp(tau.left, -limit_l, limit_l);

  // Integrate and adapt only when the motors can deliver what was asked (anti-windup).
  if (!saturated) {
    integral_ += e * dt;
    Eigen::Matrix<double, 8, 1> rate = y.transpose() * s;
    const double g[8] = {gains_.gamma_mass,     gains_.gamma_moment,   gains_.gamma_moment,   gains_.gamma_inertia,
                         gains_.gamma_friction, gains_.gamma_friction, gains_.gamma_friction, gains_.gamma_friction};
    for (int i = 0; i < 8; ++i) theta_[i] += g[i] * rate[i] * dt;
    // Projection onto physical bounds.
    const double m0 = nominal_.mass_kg;
    theta_[0] = std::clamp(theta_[0], 0.5 * m0, 4.0 * m0);
    theta_[1] = std::clamp(theta_[1], -0.5 * theta_[0], 0.5 * theta_[0]);
    theta_[2] = std::clamp(theta_[2], -0.5 * theta_[0], 0.5 * theta_[0]);
    theta_[3] = std::clamp(theta_[3], 0.25 * nominal_.inertiaAboutP(), 20.0 * nominal_.inertiaAboutP());
    for (int i = 4; i < 8; ++i) theta_[i] = std::clamp(theta_[i], 0.0, 5.0);
  }
  return tau;
}

void PiGains::validate(const std::string& p) const {
  requirePositive(kp_nm_s_per_rad, p + ".kp_nm_s_per_rad");
  requireNonNegative(ki_nm_per_rad, p + ".ki_nm_per_rad");
  requirePositive(torque_limit_nm, p + ".torque_limit_nm");
}

WheelPiController::WheelPiController(const PiGains& gains, const DriveGeometry& drive) : gains_(gains), drive_(drive) {
  gains_.validate();
  drive_.validate();
}

WheelPair WheelPiController::torque(const BodyVelocity& u, const BodyVelocity& ref, const BodyAcceleration&, double dt) {
  const WheelPair want = wheelSpeeds(ref, drive_);
  const WheelPair have = wheelSpeeds(u, drive_);
  const auto loop = [&](double w, double h, double& integral) {
    const double e = w - h;
    const double raw = gains_.kp_nm_s_per_rad * e + gains_.ki_nm_per_rad * integral;
    const double limit = gains_.torque_limit_nm;
    if (std::abs(raw) < limit || raw * e < 0) integral += e * dt;  // conditional integration
    return std::clamp(raw, -limit, limit);
  };
  return {loop(want.right, have.right, integral_.right), loop(want.left, have.left, integral_.left)};
}

}  // namespace edwa
