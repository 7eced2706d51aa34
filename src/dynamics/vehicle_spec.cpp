#include "energy_dwa_local_planner/dynamics/vehicle_spec.hpp"

#include "energy_dwa_local_planner/common/invalid_input.hpp"

namespace edwa {

void VehicleSpec::validate(const std::string& prefix) const {
  own.validate(prefix);
  drive.validate(prefix);
  requireNonNegative(com_height_m, prefix + ".com_height_m");
  requirePositive(body_length_m, prefix + ".body_length_m");
  requirePositive(body_width_m, prefix + ".body_width_m");
  requirePositive(body_height_m, prefix + ".body_height_m");
  requirePositive(deck_height_m, prefix + ".deck_height_m");
  if (casters.empty())
    throw InvalidInput(prefix + ".casters", "[]", "at least one caster off the wheel axis");
  for (std::size_t i = 0; i < casters.size(); ++i) {
    const std::string c = prefix + ".casters[" + std::to_string(i) + "]";
    requireInRange(casters[i].x_m, -0.5 * body_length_m, 0.5 * body_length_m, c + ".x_m");
    requireInRange(casters[i].y_m, -0.5 * body_width_m, 0.5 * body_width_m, c + ".y_m");
  }
}

}  // namespace edwa
