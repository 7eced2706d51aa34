// Composition of an SGV and its box loads into the parameters of eq. 6 (paper eqs 1-5).
#pragma once

#include <vector>

#include "energy_dwa_local_planner/dynamics/box_load.hpp"
#include "energy_dwa_local_planner/dynamics/inertial_params.hpp"
#include "energy_dwa_local_planner/dynamics/vehicle_spec.hpp"

namespace edwa {

struct LoadedVehicle {
  InertialParams inertial;    // m_g, CoM_g (r_x, r_y), I_zg about CoM_g
  double com_height_m = 0.0;  // CoM_g height above the ground
  double load_mass_kg = 0.0;  // Σ of the loads only
  // CoM of the loads alone (CoM_l of Tables 2 and 3); zero when there is no load.
  double load_com_x_m = 0.0;
  double load_com_y_m = 0.0;
};

// m_g = Σ m_k, r_g = Σ m_k r_k / m_g (eqs 1-2), I_zg = Σ [I_zk + m_k |r_k − r_g|²] (eqs 3-5 in
// their correct parallel-axis form). Validates the vehicle and every load first: a load must lie
// on the deck (footprint inside the body outline) and loads must not overlap; errors name
// "loads[i].<field>". Nothing is returned half-built: either a full result or InvalidInput.
LoadedVehicle composeLoads(const VehicleSpec& vehicle, const std::vector<BoxLoad>& loads);

}  // namespace edwa
