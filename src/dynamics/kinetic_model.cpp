#include "energy_dwa_local_planner/dynamics/kinetic_model.hpp"

#include <cmath>

#include <Eigen/LU>

#include "energy_dwa_local_planner/dynamics/kinematics.hpp"

namespace edwa {

KineticModel::KineticModel(const InertialParams& inertial, const DriveGeometry& drive,
                           Resistance resistance)
    : inertial_(inertial), drive_(drive), resistance_(std::move(resistance)) {
  inertial_.validate();
  drive_.validate();
  const double m = inertial_.mass_kg;
  // eq. 6 mass matrix; det = m (I_G + m r_x²) > 0 for any valid parameters.
  mass_ << m, -m * inertial_.com_y_m, -m * inertial_.com_y_m, inertial_.inertiaAboutP();
  mass_inverse_ = mass_.inverse();
}

Eigen::Vector2d KineticModel::velocityTerm(const BodyVelocity& u) const {
  const double mrx = inertial_.mass_kg * inertial_.com_x_m;
  return {-mrx * u.omega_rps * u.omega_rps, mrx * u.omega_rps * u.v_mps};
}

Eigen::Vector2d KineticModel::generalizedForce(const WheelPair& torque_nm) const {
  return edwa::generalizedForce(torque_nm, drive_);
}

WheelPair KineticModel::wheelTorques(const Eigen::Vector2d& force) const { return edwa::wheelTorques(force, drive_); }

WheelPair KineticModel::wheelLossTorque(const BodyVelocity& u) const {
  const Resistance& res = resistance_;
  const WheelPair speed = wheelSpeeds(u, drive_);
  const auto loss = [&](double phi_dot, double rolling_nm) {
    return rolling_nm * smoothSign(phi_dot, res.wheel_eps_rps) +
           drivetrainFrictionNm(phi_dot, res.coulomb_nm, res.viscous_nm_s_per_rad, res.wheel_eps_rps);
  };
  return {loss(speed.right, res.rolling_torque_nm.right), loss(speed.left, res.rolling_torque_nm.left)};
}

Eigen::Vector2d KineticModel::casterForce(const BodyVelocity& u) const {
  Eigen::Vector2d q(0.0, 0.0);
  const double eps2 = resistance_.caster_eps_mps * resistance_.caster_eps_mps;
  for (const Resistance::CasterDrag& c : resistance_.casters) {
    // Contact-point velocity of a caster at (x, y): (v − ω y, ω x); the drag opposes it.
    const double vx = u.v_mps - u.omega_rps * c.y_m;
    const double vy = u.omega_rps * c.x_m;
    const double scale = -c.force_n / std::sqrt(vx * vx + vy * vy + eps2);
    const double fx = scale * vx;
    const double fy = scale * vy;
    q.x() += fx;
    q.y() += c.x_m * fy - c.y_m * fx;  // moment about P
  }
  return q;
}

BodyAcceleration KineticModel::forward(const BodyVelocity& u, const WheelPair& motor_torque_nm) const {
  const WheelPair loss = wheelLossTorque(u);
  const WheelPair net{motor_torque_nm.right - loss.right, motor_torque_nm.left - loss.left};
  const Eigen::Vector2d rhs = generalizedForce(net) + casterForce(u) - velocityTerm(u);
  const Eigen::Vector2d acc = mass_inverse_ * rhs;
  return {acc.x(), acc.y()};
}

WheelPair KineticModel::inverse(const BodyVelocity& u, const BodyAcceleration& a) const {
  const Eigen::Vector2d acc(a.v_dot_mps2, a.omega_dot_rps2);
  const Eigen::Vector2d force = mass_ * acc + velocityTerm(u) - casterForce(u);
  const WheelPair body = wheelTorques(force);
  const WheelPair loss = wheelLossTorque(u);
  return {body.right + loss.right, body.left + loss.left};
}

double KineticModel::kineticEnergy(const BodyVelocity& u) const {
  const Eigen::Vector2d vel(u.v_mps, u.omega_rps);
  return 0.5 * vel.dot(mass_ * vel);
}

}  // namespace edwa
