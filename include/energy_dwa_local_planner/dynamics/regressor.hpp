// The linear-in-parameters form of eq. 6 (DESIGN.md §4.2), for identification.
//
//   [ v̇,  −ω²,  −ω̇,   0 ] θ = (τ_r + τ_l)/r
//   [ 0,   ω v, −v̇,   ω̇ ] θ = b(τ_r − τ_l)/r       θ = [m, m r_x, m r_y, I_P]
//
// Drivetrain friction adds per-wheel viscous and Coulomb columns with
// θ_f = [c_v,r, c_c,r, c_v,l, c_c,l], entering like the motor torques they oppose.
#pragma once

#include <Eigen/Core>

#include "energy_dwa_local_planner/dynamics/body_motion.hpp"
#include "energy_dwa_local_planner/dynamics/drive_geometry.hpp"
#include "energy_dwa_local_planner/dynamics/inertial_params.hpp"
#include "energy_dwa_local_planner/dynamics/resistance.hpp"
#include "energy_dwa_local_planner/dynamics/vehicle_spec.hpp"

namespace edwa {

using InertialRegressor = Eigen::Matrix<double, 2, 4>;
using FrictionRegressor = Eigen::Matrix<double, 2, 4>;

InertialRegressor inertialRegressor(const BodyVelocity& u, const BodyAcceleration& a);

// Columns so that Y_f θ_f is the generalised force the friction torques absorb; identification
// solves  Y θ + Y_f θ_f = (1/r)[1 1; b −b] τ_motor.
FrictionRegressor frictionRegressor(const BodyVelocity& u, const DriveGeometry& drive,
                                    double wheel_speed_smoothing_rps);

// Rolling resistance in the same form. Each support's normal load is linear in the first
// moments [m, m r_x, m r_y] while all supports touch (support_loads.hpp: N = g S [m, m r_x, m r_y]),
// so with known rolling coefficients the wheels' rolling torques and the casters' drags are
// columns for θ1..θ3:
//   (1/r)[1 1; b −b] τ_motor = (Y + [Y_rr, 0]) θ + Y_f θ_f
// reproduces KineticModel::inverse with Resistance::fromStaticLoads exactly.
using RollingRegressor = Eigen::Matrix<double, 2, 3>;
RollingRegressor rollingRegressor(const BodyVelocity& u, const VehicleSpec& vehicle, const Eigen::MatrixXd& support_map,
                                  const ResistanceParams& params);

// How much one sample's wheel torques show the CoM (issue 17, Table 1's excitation): the larger of
// the two wheels' |∂τ/∂r_x| and |∂τ/∂r_y| by eq. 6 (N·m per m of CoM offset), m and I_G held, from
// Y ∂θ/∂r (∂θ/∂r_x = [0, m, 0, 2 m r_x], ∂θ/∂r_y = [0, 0, m, 2 m r_y]) and τ_r,l = (r/2)(F ± T/b):
//   x: (r m / 2)(ω² + |ω v + 2 r_x ω̇| / b)    (the turning terms)
//   y: (r m / 2)(|ω̇| + |v̇ − 2 r_y ω̇| / b)     (the acceleration terms)
// Zero for a sample driving straight at constant speed: its torques are the same whatever the CoM
// (up to the rolling-resistance split, which eq. 6 leaves out).
struct ComSensitivity {
  double to_com_x_nm_per_m = 0.0;
  double to_com_y_nm_per_m = 0.0;
};
ComSensitivity comTorqueSensitivity(const InertialParams& load, const DriveGeometry& drive, const BodyVelocity& u,
                                    const BodyAcceleration& a);

// θ from physical parameters and back (m = θ1, r_x = θ2/θ1, r_y = θ3/θ1, I_G = θ4 − m|r|²).
Eigen::Vector4d parameterVector(const InertialParams& p);
InertialParams inertialParams(const Eigen::Vector4d& theta);

}  // namespace edwa
