// Static normal loads on the wheels and casters for a given mass and CoM.
//
// Two driven wheels plus casters make the support statically indeterminate. We model the rigid
// chassis resting on equally stiff supports (what ODE's equal soft contacts give): the normal
// loads are then linear in the support position, N_i = λ0 + λx x_i + λy y_i, with λ fixed by
// force and moment balance. A support whose load would come out negative lifts off; it is removed
// and the rest re-solved until all loads are >= 0.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "energy_dwa_local_planner/dynamics/vehicle_spec.hpp"

namespace edwa {

struct SupportLoads {
  double right_wheel_n = 0.0;
  double left_wheel_n = 0.0;
  std::vector<double> caster_n;  // same order as VehicleSpec::casters
};

// While every support touches the ground the loads are linear in the first moments of the mass:
// N = g · S · [m, m r_x, m r_y]ᵀ, S = Aᵀ(AAᵀ)⁻¹ with A's columns [1, x_i, y_i]. Rows: right wheel,
// left wheel, then the casters. The identifier uses S to keep the regressor linear in θ.
Eigen::MatrixXd supportLoadMap(const VehicleSpec& vehicle);

// Throws InvalidInput when the CoM lies outside the support polygon (the vehicle would tip).
SupportLoads staticSupportLoads(const VehicleSpec& vehicle, double mass_kg, double com_x_m,
                                double com_y_m, double gravity_mps2);

}  // namespace edwa
