#include "energy_dwa_local_planner/dynamics/drive_geometry.hpp"

#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/dynamics/physical_ranges.hpp"

namespace edwa {

void DriveGeometry::validate(const std::string& prefix) const {
  using namespace physical_range;
  requireInRange(wheel_radius_m, kMinWheelRadiusM, kMaxWheelRadiusM, prefix + ".wheel_radius_m");
  if (!(half_track_m > 0.0 && half_track_m <= kMaxHalfTrackM))
    throw InvalidInput(prefix + ".half_track_m", formatNumber(half_track_m),
                       "a finite value in (0, " + formatNumber(kMaxHalfTrackM) + "] m");
}

}  // namespace edwa
