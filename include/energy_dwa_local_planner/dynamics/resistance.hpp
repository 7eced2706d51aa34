// Resistance: rolling resistance and drivetrain friction, the losses eq. 6 leaves out.
//
// Rolling resistance is where the load's side matters most (DESIGN.md §4.3): each wheel's rolling
// loss is proportional to its normal load, and the CoM decides the split. Per driven wheel k the
// motor must also overcome a loss torque
//     τ_loss,k = C_rr,w N_k r sgn(φ̇_k) + c_v φ̇_k + c_c sgn(φ̇_k)
// and each caster c pulls a drag force C_rr,c N_c against its contact-point velocity.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "energy_dwa_local_planner/dynamics/body_motion.hpp"
#include "energy_dwa_local_planner/dynamics/inertial_params.hpp"
#include "energy_dwa_local_planner/dynamics/vehicle_spec.hpp"

namespace edwa {

// The coefficients, as read from config/sgv.yaml (section `resistance`).
struct ResistanceParams {
  double gravity_mps2 = 9.81;
  double wheel_rolling_coeff = 0.0;    // C_rr of the driven wheels (dimensionless)
  double caster_rolling_coeff = 0.0;   // C_rr of the casters
  double viscous_nm_s_per_rad = 0.0;   // drivetrain viscous friction at the wheel, c_v
  double coulomb_nm = 0.0;             // drivetrain Coulomb friction at the wheel, c_c
  double wheel_speed_smoothing_rps = 0.05;  // ε of sgn(x) ≈ x/√(x²+ε²) at the wheel
  double caster_speed_smoothing_mps = 0.005;

  void validate(const std::string& prefix = "resistance") const;
};

// Smooth sign used by every friction term: keeps the dynamics differentiable at rest.
inline double smoothSign(double x, double eps) { return x / std::sqrt(x * x + eps * eps); }

// The drivetrain's friction torque at a wheel turning at φ̇ (rad/s): Coulomb c_c·sgn_ε(φ̇) plus
// viscous c_v·φ̇. The kinetic model's loss torque and the simulator's hinges both use it.
inline double drivetrainFrictionNm(double phi_dot_rps, double coulomb_nm, double viscous_nm_s_per_rad, double eps_rps) {
  return coulomb_nm * smoothSign(phi_dot_rps, eps_rps) + viscous_nm_s_per_rad * phi_dot_rps;
}

// Resistance for one load configuration: the static normal loads turned into forces, once.
struct Resistance {
  struct CasterDrag {
    double x_m;
    double y_m;
    double force_n;  // C_rr,c N_c
  };
  WheelPair rolling_torque_nm;  // C_rr,w N_k r per wheel (magnitude)
  double viscous_nm_s_per_rad = 0.0;
  double coulomb_nm = 0.0;
  double wheel_eps_rps = 0.05;
  double caster_eps_mps = 0.005;
  std::vector<CasterDrag> casters;

  // No losses at all: the ideal eq. 6.
  static Resistance none() { return Resistance(); }
  // From the static support loads of `loaded` on `vehicle` (see support_loads.hpp).
  static Resistance fromStaticLoads(const ResistanceParams& params, const VehicleSpec& vehicle,
                                    const InertialParams& loaded);
};

}  // namespace edwa
