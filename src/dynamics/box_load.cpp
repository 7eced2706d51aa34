#include "energy_dwa_local_planner/dynamics/box_load.hpp"

#include "energy_dwa_local_planner/common/invalid_input.hpp"

namespace edwa {

void BoxLoad::validate(const std::string& prefix) const {
  requirePositive(mass_kg, prefix + ".mass_kg");
  requirePositive(length_m, prefix + ".length_m");
  requirePositive(width_m, prefix + ".width_m");
  requirePositive(height_m, prefix + ".height_m");
  requireFinite(x_m, prefix + ".x_m");
  requireFinite(y_m, prefix + ".y_m");
  requireFinite(z_m, prefix + ".z_m");
  constexpr double kTolerance = 1e-6;
  if (z_m < 0.5 * height_m - kTolerance)
    throw InvalidInput(prefix + ".z_m", formatNumber(z_m),
                       ">= height/2 = " + formatNumber(0.5 * height_m) +
                           " (the box centre's height above the deck; less sinks it into the deck)");
}

}  // namespace edwa
