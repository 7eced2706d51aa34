// LaserScanData: one planar scan, as the simulator's lidar makes it and the planner's LocalGrid
// marks it (below both, with the map they share: map/occupancy_map.hpp).
#pragma once

#include <vector>

namespace edwa {

struct LaserScanData {
  double stamp_s = 0.0;
  double angle_min_rad = 0.0;
  double angle_increment_rad = 0.0;
  double range_min_m = 0.0;
  double range_max_m = 0.0;
  std::vector<float> ranges;  // +inf where nothing is within range (REP-117)
};

}  // namespace edwa
