#include "energy_dwa_local_planner/dynamics/inertial_params.hpp"

#include "energy_dwa_local_planner/common/invalid_input.hpp"

namespace edwa {

void InertialParams::validate(const std::string& prefix) const {
  requirePositive(mass_kg, prefix + ".mass_kg");
  requireFinite(com_x_m, prefix + ".com_x_m");
  requireFinite(com_y_m, prefix + ".com_y_m");
  requirePositive(inertia_com_kgm2, prefix + ".inertia_com_kgm2");
}

}  // namespace edwa
