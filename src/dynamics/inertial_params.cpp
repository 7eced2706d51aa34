#include "energy_dwa_local_planner/dynamics/inertial_params.hpp"

#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/dynamics/physical_ranges.hpp"

namespace edwa {

void InertialParams::validate(const std::string& prefix) const {
  // The loaded vehicle (or one load of it): within the physical ranges, so that a typo or a bad
  // estimate (1e9 kg, a CoM 1e300 m away) is refused here, not divided by later.
  namespace r = physical_range;
  requirePositive(mass_kg, prefix + ".mass_kg");
  requireInRange(mass_kg, 0.0, r::kMaxVehicleMassKg + r::kMaxPayloadKg, prefix + ".mass_kg");
  requireInRange(com_x_m, -r::kMaxSizeM, r::kMaxSizeM, prefix + ".com_x_m");
  requireInRange(com_y_m, -r::kMaxSizeM, r::kMaxSizeM, prefix + ".com_y_m");
  requirePositive(inertia_com_kgm2, prefix + ".inertia_com_kgm2");
  requireInRange(inertia_com_kgm2, 0.0, (r::kMaxVehicleMassKg + r::kMaxPayloadKg) * r::kMaxSizeM * r::kMaxSizeM,
                 prefix + ".inertia_com_kgm2");
}

}  // namespace edwa
