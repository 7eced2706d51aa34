#include "energy_dwa_local_planner/dynamics/box_load.hpp"

#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/dynamics/physical_ranges.hpp"

namespace edwa {

void BoxLoad::validate(const std::string& prefix) const {
  using namespace physical_range;
  const auto inRange = [&](double v, double hi, const char* field, const char* unit) {
    if (!(v > 0.0 && v <= hi))
      throw InvalidInput(prefix + field, formatNumber(v), "a finite value in (0, " + formatNumber(hi) + "] " + unit);
  };
  inRange(mass_kg, kMaxPayloadKg, ".mass_kg", "kg");
  inRange(length_m, kMaxSizeM, ".length_m", "m");
  inRange(width_m, kMaxSizeM, ".width_m", "m");
  inRange(height_m, kMaxSizeM, ".height_m", "m");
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
