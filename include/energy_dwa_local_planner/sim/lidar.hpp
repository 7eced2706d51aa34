// Lidar: a planar laser scanner simulated by ray casting with OctoMap (OcTree::castRay) through
// an octree of the static map plus the unexpected obstacles, one voxel layer at the lidar's height.
#pragma once

#include <memory>
#include <random>
#include <string>
#include <vector>

#include "energy_dwa_local_planner/common/pose2d.hpp"
#include "energy_dwa_local_planner/sim/occupancy_map.hpp"
#include "energy_dwa_local_planner/sim/scenario.hpp"

namespace octomap {
class OcTree;
}

namespace edwa {

struct LidarParams {
  bool enabled = true;
  double x_m = 0.80;  // mount in base_link
  double y_m = 0.0;
  double z_m = 0.20;  // above the ground
  double yaw_rad = 0.0;
  double fov_rad = 4.712389;  // 270°
  int rays = 181;
  double range_min_m = 0.05;
  double range_max_m = 10.0;
  double rate_hz = 10.0;
  double noise_std_m = 0.01;
  void validate(const std::string& prefix = "lidar") const;
  double angleIncrement() const { return rays > 1 ? fov_rad / (rays - 1) : 0.0; }
};

struct LaserScanData {
  double stamp_s = 0.0;
  double angle_min_rad = 0.0;
  double angle_increment_rad = 0.0;
  double range_min_m = 0.0;
  double range_max_m = 0.0;
  std::vector<float> ranges;  // +inf where nothing is within range (REP-117)
};

class Lidar {
 public:
  Lidar(const LidarParams& params, const OccupancyMap* map, const std::vector<Obstacle>& obstacles);
  ~Lidar();
  Lidar(const Lidar&) = delete;
  Lidar& operator=(const Lidar&) = delete;

  // Rebuilds the octree with the obstacles present on `section` (all when empty).
  void setSection(const std::string& section);
  // One scan from the vehicle pose (base_link in the world); fills `out` (sized once).
  void scan(const Pose2D& base_pose, double stamp_s, std::mt19937_64& rng, LaserScanData& out) const;
  const LidarParams& params() const { return params_; }
  std::size_t occupiedVoxels() const;

 private:
  void rebuild(const std::string& section);
  LidarParams params_;
  const OccupancyMap* map_;
  std::vector<Obstacle> obstacles_;
  std::unique_ptr<octomap::OcTree> tree_;
};

}  // namespace edwa
