#include "energy_dwa_local_planner/dynamics/drive_geometry.hpp"

#include "energy_dwa_local_planner/common/invalid_input.hpp"

namespace edwa {

void DriveGeometry::validate(const std::string& prefix) const {
  requirePositive(wheel_radius_m, prefix + ".wheel_radius_m");
  requirePositive(half_track_m, prefix + ".half_track_m");
}

}  // namespace edwa
