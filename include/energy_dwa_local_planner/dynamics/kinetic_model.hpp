// KineticModel: the SGV's kinetic model, paper eq. 6 (Appendix A eq. 46), with the CoM free to
// move in x and y:
//
//    m v̇ − m r_y ω̇ − m r_x ω²                      = (τ_r + τ_l)/r
//   −m r_y v̇ + (I_G + m(r_x² + r_y²)) ω̇ + m r_x ω v = b(τ_r − τ_l)/r
//
// optionally plus the losses of resistance.hpp (then τ are the motor torques and the losses are
// subtracted at each wheel). This is the one copy of the physics: the simulator checks, the
// energy critic, the identifier and the dataset generator all call it. Nothing here allocates.
#pragma once

#include <Eigen/Core>

#include "energy_dwa_local_planner/dynamics/body_motion.hpp"
#include "energy_dwa_local_planner/dynamics/drive_geometry.hpp"
#include "energy_dwa_local_planner/dynamics/inertial_params.hpp"
#include "energy_dwa_local_planner/dynamics/resistance.hpp"

namespace edwa {

class KineticModel {
 public:
  // Validates its inputs (InvalidInput names the field); a constructed model is always usable.
  KineticModel(const InertialParams& inertial, const DriveGeometry& drive,
               Resistance resistance = Resistance::none());

  const InertialParams& inertial() const { return inertial_; }
  const DriveGeometry& drive() const { return drive_; }
  const Resistance& resistance() const { return resistance_; }

  // M of eq. 6 and the velocity term C(u)·u = [−m r_x ω², m r_x ω v].
  const Eigen::Matrix2d& massMatrix() const { return mass_; }
  Eigen::Vector2d velocityTerm(const BodyVelocity& u) const;

  // Generalised force (F, T) of wheel torques: (1/r)[1 1; b −b] τ, and its inverse.
  Eigen::Vector2d generalizedForce(const WheelPair& torque_nm) const;
  WheelPair wheelTorques(const Eigen::Vector2d& force) const;

  // Loss torque each motor must supply at wheel speed φ̇ (rolling + drivetrain), and the
  // generalised force of the caster drags (opposing motion, so usually negative).
  WheelPair wheelLossTorque(const BodyVelocity& u) const;
  Eigen::Vector2d casterForce(const BodyVelocity& u) const;

  // Forward dynamics: motor torques → accelerations.
  BodyAcceleration forward(const BodyVelocity& u, const WheelPair& motor_torque_nm) const;
  // Inverse dynamics: motion → motor torques (losses included when the model has them).
  WheelPair inverse(const BodyVelocity& u, const BodyAcceleration& a) const;

  // ½ uᵀ M u: the kinetic energy of the vehicle (M is constant, so eq. 6 conserves it).
  double kineticEnergy(const BodyVelocity& u) const;

 private:
  InertialParams inertial_;
  DriveGeometry drive_;
  Resistance resistance_;
  Eigen::Matrix2d mass_;
  Eigen::Matrix2d mass_inverse_;
};

}  // namespace edwa
