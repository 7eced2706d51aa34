#include "energy_dwa_local_planner/sim/lidar.hpp"

#include <cmath>
#include <limits>

#include <octomap/OcTree.h>

#include "energy_dwa_local_planner/common/invalid_input.hpp"

namespace edwa {

void LidarParams::validate(const std::string& p) const {
  requireFinite(x_m, p + ".x_m");
  requireFinite(y_m, p + ".y_m");
  requirePositive(z_m, p + ".z_m");
  requireFinite(yaw_rad, p + ".yaw_rad");
  requireInRange(fov_rad, 1e-3, 2.0 * M_PI, p + ".fov_rad");
  if (rays < 1 || rays > 10000) throw InvalidInput(p + ".rays", std::to_string(rays), "1..10000");
  requirePositive(range_min_m, p + ".range_min_m");
  if (!(range_max_m > range_min_m)) throw InvalidInput(p + ".range_max_m", formatNumber(range_max_m), "> range_min_m");
  requirePositive(rate_hz, p + ".rate_hz");
  requireNonNegative(noise_std_m, p + ".noise_std_m");
}

Lidar::Lidar(const LidarParams& params, const OccupancyMap* map, const std::vector<Obstacle>& obstacles)
    : params_(params), map_(map), obstacles_(obstacles) {
  params_.validate();
  rebuild("");
}

Lidar::~Lidar() = default;

void Lidar::setSection(const std::string& section) { rebuild(section); }

std::size_t Lidar::occupiedVoxels() const { return tree_ ? tree_->getNumLeafNodes() : 0; }

void Lidar::rebuild(const std::string& section) {
  const double res = map_ ? map_->resolution() : 0.05;
  tree_ = std::make_unique<octomap::OcTree>(res);
  const float z = static_cast<float>(params_.z_m);
  if (map_) {
    for (int j = 0; j < map_->height(); ++j)
      for (int i = 0; i < map_->width(); ++i)
        if (map_->occupied(i, j))
          tree_->updateNode(octomap::point3d(map_->centerX(i), map_->centerY(j), z), true, true);
  }
  for (const Obstacle& o : obstacles_) {
    if (!o.presentOn(section) || o.height_m < params_.z_m) continue;
    const double reach = o.shape == Obstacle::Shape::kCylinder ? o.radius_m : 0.5 * std::hypot(o.length_m, o.width_m);
    // Rasterise the footprint voxel by voxel (the tree's own keys, so no voxel is skipped by
    // rounding): a voxel is occupied when its centre lies within half a voxel of the footprint.
    const octomap::OcTreeKey lo = tree_->coordToKey(o.x_m - reach - res, o.y_m - reach - res, z);
    const octomap::OcTreeKey hi = tree_->coordToKey(o.x_m + reach + res, o.y_m + reach + res, z);
    for (unsigned kx = lo[0]; kx <= hi[0]; ++kx)
      for (unsigned ky = lo[1]; ky <= hi[1]; ++ky) {
        const octomap::OcTreeKey key(static_cast<octomap::key_type>(kx), static_cast<octomap::key_type>(ky), lo[2]);
        const octomap::point3d c = tree_->keyToCoord(key);
        if (o.contains(c.x(), c.y(), 0.5 * res)) tree_->updateNode(key, true, true);
      }
  }
  tree_->updateInnerOccupancy();
}

void Lidar::scan(const Pose2D& base, double stamp_s, std::mt19937_64& rng, LaserScanData& out) const {
  const LidarParams& p = params_;
  out.stamp_s = stamp_s;
  out.angle_min_rad = -0.5 * p.fov_rad;
  out.angle_increment_rad = p.angleIncrement();
  out.range_min_m = p.range_min_m;
  out.range_max_m = p.range_max_m;
  out.ranges.resize(static_cast<std::size_t>(p.rays));
  const double c = std::cos(base.yaw_rad), s = std::sin(base.yaw_rad);
  const octomap::point3d origin(base.x_m + c * p.x_m - s * p.y_m, base.y_m + s * p.x_m + c * p.y_m, p.z_m);
  std::normal_distribution<double> noise(0.0, 1.0);
  for (int k = 0; k < p.rays; ++k) {
    const double a = base.yaw_rad + p.yaw_rad + out.angle_min_rad + k * out.angle_increment_rad;
    const octomap::point3d dir(std::cos(a), std::sin(a), 0.0);
    octomap::point3d end, hit;
    float range = std::numeric_limits<float>::infinity();
    if (tree_->castRay(origin, dir, end, true, p.range_max_m)) {
      // The surface the ray enters, not the hit voxel's centre.
      const octomap::point3d at = tree_->getRayIntersection(origin, dir, end, hit, 0.0) ? hit : end;
      double r = (at - origin).norm();
      if (p.noise_std_m > 0.0) r += p.noise_std_m * noise(rng);
      if (r >= p.range_min_m && r <= p.range_max_m) range = static_cast<float>(r);
    }
    out.ranges[static_cast<std::size_t>(k)] = range;
  }
}

}  // namespace edwa
