#include "energy_dwa_local_planner/dynamics/regressor.hpp"

#include <cmath>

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

ComSensitivity comTorqueSensitivity(const InertialParams& load, const DriveGeometry& drive, const BodyVelocity& u,
                                    const BodyAcceleration& a) {
  const InertialRegressor y = inertialRegressor(u, a);
  const double m = load.mass_kg;
  const Eigen::Vector4d dx(0.0, m, 0.0, 2.0 * m * load.com_x_m), dy(0.0, 0.0, m, 2.0 * m * load.com_y_m);
  // ∂[F, T] = Y ∂θ; ∂τ_r,l = (r/2)(∂F ± ∂T/b): the larger wheel's is (r/2)(|∂F| + |∂T|/b).
  const auto larger = [&](const Eigen::Vector4d& d) {
    const Eigen::Vector2d g = y * d;
    return 0.5 * drive.wheel_radius_m * (std::abs(g(0)) + std::abs(g(1)) / drive.half_track_m);
  };
  return {larger(dx), larger(dy)};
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

RollingRegressor rollingRegressor(const BodyVelocity& u, const VehicleSpec& vehicle, const Eigen::MatrixXd& map,
                                  const ResistanceParams& params) {
  const WheelPair phi = wheelSpeeds(u, vehicle.drive);
  const double b = vehicle.drive.half_track_m, g = params.gravity_mps2;
  RollingRegressor y = RollingRegressor::Zero();
  // Wheels: the loss torque C_rr,w N_k r sgn(φ̇_k), seen through (1/r)[1 1; b −b].
  const double cr = params.wheel_rolling_coeff * g;
  const double sr = smoothSign(phi.right, params.wheel_speed_smoothing_rps);
  const double sl = smoothSign(phi.left, params.wheel_speed_smoothing_rps);
  y.row(0) += cr * (sr * map.row(0) + sl * map.row(1));
  y.row(1) += cr * b * (sr * map.row(0) - sl * map.row(1));
  // Casters: drag C_rr,c N_i against the contact-point velocity (v − ω y_i, ω x_i).
  const double cc = params.caster_rolling_coeff * g;
  const double eps2 = params.caster_speed_smoothing_mps * params.caster_speed_smoothing_mps;
  for (std::size_t i = 0; i < vehicle.casters.size(); ++i) {
    const double x = vehicle.casters[i].x_m, yy = vehicle.casters[i].y_m;
    const double vx = u.v_mps - u.omega_rps * yy, vy = u.omega_rps * x;
    const double inv = 1.0 / std::sqrt(vx * vx + vy * vy + eps2);
    const auto row = map.row(static_cast<Eigen::Index>(2 + i));
    y.row(0) += cc * vx * inv * row;
    y.row(1) += cc * (x * vy - yy * vx) * inv * row;
  }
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
