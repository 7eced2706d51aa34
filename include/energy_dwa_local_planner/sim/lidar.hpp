// Lidar: a planar laser scanner simulated by ray casting through an OctoMap octree of the static
// map plus the unexpected obstacles, one voxel layer at the lidar's height.
//
// The octree is the model (built with OcTree::updateNode, the hit surface from
// OcTree::getRayIntersection); the voxels are walked over a flat copy of its occupied voxels at
// the lidar's height (Slice) instead of OcTree::castRay's 16-level search per voxel: the same
// voxel walk in the same arithmetic, so the same ranges to the bit (test_lidar checks it against
// castRay) at about a tenth of the cost.
#pragma once

#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "energy_dwa_local_planner/common/pose2d.hpp"
#include "energy_dwa_local_planner/map/laser_scan.hpp"
#include "energy_dwa_local_planner/map/occupancy_map.hpp"
#include "energy_dwa_local_planner/map/scenario.hpp"

namespace octomath {
class Vector3;
}
namespace octomap {
class OcTree;
typedef octomath::Vector3 point3d;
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
  // The same scan with OctoMap's OcTree::castRay doing the walk (how scan() worked before
  // issue 15): the reference scan() is tested against, bit for bit.
  void scanWithOctreeCastRay(const Pose2D& base_pose, double stamp_s, std::mt19937_64& rng, LaserScanData& out) const;
  const LidarParams& params() const { return params_; }
  std::size_t occupiedVoxels() const;

 private:
  // The occupied voxels of the layer at the lidar's height, one byte per voxel key (x, y) in
  // the smallest key rectangle holding them all; keys outside it are free (unknown, for castRay).
  struct Slice {
    std::uint16_t x0 = 0, y0 = 0, z = 0;
    int width = 0, height = 0;
    std::vector<std::uint8_t> occupied;
    bool at(std::uint16_t kx, std::uint16_t ky, std::uint16_t kz) const;
  };
  void rebuild(const std::string& section);
  template <bool kWithOctree>
  void scanImpl(const Pose2D& base_pose, double stamp_s, std::mt19937_64& rng, LaserScanData& out) const;
  // OcTree::castRay(origin, direction, end, ignoreUnknown = true, range_max_m) over slice_.
  bool castRay(const octomap::point3d& origin, const octomap::point3d& direction, octomap::point3d& end) const;
  LidarParams params_;
  const OccupancyMap* map_;
  std::vector<Obstacle> obstacles_;
  std::unique_ptr<octomap::OcTree> tree_;
  Slice slice_;
};

}  // namespace edwa
