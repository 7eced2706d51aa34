#include "energy_dwa_local_planner/dynamics/regressor.hpp"

#include "energy_dwa_local_planner/dynamics/kinematics.hpp"
#include "energy_dwa_local_planner/dynamics/resistance.hpp"

namespace edwa {

InertialRegressor inertialRegressor(const BodyVelocity& u, const BodyAcceleration& a) {
  const double v = u.v_mps, w = u.omega_rps;
  InertialRegressor y;
  y << a.v_dot_mps2, -w * w, -a.omega_dot_rps2, 0.0,  //
      0.0, w * v, -a.v_dot_mps2, a.omega_dot_rps2;
  return y;
}

FrictionRegressor frictionRegressor(const BodyVelocity& u, const DriveGeometry& drive,
                                    double wheel_speed_smoothing_rps) {
  // Friction torques τ_f,k = c_v,k φ̇_k + c_c,k sgn(φ̇_k) absorb part of the motor torque, so
  // (1/r)[1 1; b −b] (τ_motor − τ_f) = Y θ, i.e. Y θ + (1/r)[1 1; b −b] τ_f = (1/r)[1 1; b −b] τ_motor.
  const WheelPair phi = wheelSpeeds(u, drive);
  const double sr = smoothSign(phi.right, wheel_speed_smoothing_rps);
  const double sl = smoothSign(phi.left, wheel_speed_smoothing_rps);
  const double inv_r = 1.0 / drive.wheel_radius_m;
  const double b = drive.half_track_m;
  FrictionRegressor y;
  y << inv_r * phi.right, inv_r * sr, inv_r * phi.left, inv_r * sl,  //
      b * inv_r * phi.right, b * inv_r * sr, -b * inv_r * phi.left, -b * inv_r * sl;
  return y;
}

Eigen::Vector4d parameterVector(const InertialParams& p) {
  return {p.mass_kg, p.mass_kg * p.com_x_m, p.mass_kg * p.com_y_m, p.inertiaAboutP()};
}

InertialParams inertialParams(const Eigen::Vector4d& theta) {
  InertialParams p;
  p.mass_kg = theta[0];
  p.com_x_m = theta[1] / theta[0];
  p.com_y_m = theta[2] / theta[0];
  p.inertia_com_kgm2 = theta[3] - p.mass_kg * (p.com_x_m * p.com_x_m + p.com_y_m * p.com_y_m);
  return p;
}

}  // namespace edwa
