#include "energy_dwa_local_planner/sim/lidar.hpp"

#include <algorithm>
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

  // The slice: every occupied leaf that covers the lidar's layer (leaves are single voxels, as
  // updateNode(..., lazy_eval = true) prunes nothing, but a pruned one would cover its block).
  const octomap::key_type kz = tree_->coordToKey(static_cast<double>(z));
  const unsigned depth = tree_->getTreeDepth();
  unsigned x0 = ~0u, y0 = ~0u, x1 = 0, y1 = 0;
  struct Block { unsigned x, y, size; };
  std::vector<Block> blocks;
  for (auto it = tree_->begin_leafs(), e = tree_->end_leafs(); it != e; ++it) {
    if (!tree_->isNodeOccupied(*it)) continue;
    const octomap::OcTreeKey k = it.getIndexKey();  // the block's lowest key
    const unsigned size = 1u << (depth - it.getDepth());
    if (kz < k[2] || kz >= k[2] + size) continue;
    blocks.push_back({k[0], k[1], size});
    x0 = std::min(x0, static_cast<unsigned>(k[0]));
    y0 = std::min(y0, static_cast<unsigned>(k[1]));
    x1 = std::max(x1, k[0] + size - 1);
    y1 = std::max(y1, k[1] + size - 1);
  }
  slice_ = {};
  slice_.z = kz;
  if (blocks.empty()) return;
  slice_.x0 = static_cast<std::uint16_t>(x0);
  slice_.y0 = static_cast<std::uint16_t>(y0);
  slice_.width = static_cast<int>(x1 - x0 + 1);
  slice_.height = static_cast<int>(y1 - y0 + 1);
  slice_.occupied.assign(static_cast<std::size_t>(slice_.width) * slice_.height, 0);
  for (const Block& b : blocks)
    for (unsigned y = b.y; y < b.y + b.size; ++y)
      for (unsigned x = b.x; x < b.x + b.size; ++x)
        slice_.occupied[static_cast<std::size_t>(y - y0) * slice_.width + (x - x0)] = 1;
}

bool Lidar::Slice::at(std::uint16_t kx, std::uint16_t ky, std::uint16_t kz) const {
  const int i = static_cast<int>(kx) - x0, j = static_cast<int>(ky) - y0;
  return kz == z && i >= 0 && j >= 0 && i < width && j < height &&
         occupied[static_cast<std::size_t>(j) * width + i] != 0;
}

// OcTree::castRay (OctoMap 1.9, OccupancyOcTreeBase.hxx) with ignoreUnknown = true, its
// per-voxel OcTree::search replaced by the slice: the same voxel walk (Amanatides and Woo's), the
// same float and double arithmetic in the same order, so the same voxel and end point. Keep the
// two in step: test_lidar compares whole scans bit for bit across the worlds.
bool Lidar::castRay(const octomap::point3d& origin, const octomap::point3d& direction_in, octomap::point3d& end) const {
  const octomap::OcTree& t = *tree_;
  octomap::OcTreeKey key;
  if (!t.coordToKeyChecked(origin, key)) return false;  // outside the tree (castRay warns)
  if (slice_.at(key[0], key[1], key[2])) {
    end = t.keyToCoord(key);
    return true;
  }
  const octomap::point3d direction = direction_in.normalized();
  const double max_range = params_.range_max_m;
  int step[3];
  double t_max[3], t_delta[3];
  for (unsigned i = 0; i < 3; ++i) {
    step[i] = direction(i) > 0.0 ? 1 : (direction(i) < 0.0 ? -1 : 0);
    if (step[i] != 0) {
      double border = t.keyToCoord(key[i]);
      border += double(step[i] * t.getResolution() * 0.5);
      t_max[i] = (border - origin(i)) / direction(i);
      t_delta[i] = t.getResolution() / std::fabs(direction(i));
    } else {
      t_max[i] = std::numeric_limits<double>::max();
      t_delta[i] = std::numeric_limits<double>::max();
    }
  }
  if (step[0] == 0 && step[1] == 0 && step[2] == 0) return false;
  const double max_range_sq = max_range * max_range;
  if (step[2] != 0) return tree_->castRay(origin, direction_in, end, true, max_range);  // (scans are planar)
  // The walk in the lidar's plane: castRay picks the axis of least t_max among three, and the
  // third's is the largest double, so x when t_max x < t_max y, else y. Its squared distance of
  // the voxel centre, sum_j float((end_j - origin_j)^2) summed in double, is kept per axis: a
  // step changes one key, so one term.
  const int key_max = (1 << t.getTreeDepth()) - 1;  // 2 tree_max_val - 1
  const int sx = step[0], sy = step[1];
  const double dx = t_delta[0], dy = t_delta[1];
  const float ox = origin(0), oy = origin(1);
  double tx = t_max[0], ty = t_max[1];
  int kx = key[0], ky = key[1];
  const auto term = [&](int k, float o) {
    const float d = static_cast<float>(t.keyToCoord(static_cast<octomap::key_type>(k))) - o;
    return static_cast<double>(d * d);
  };
  const float dz = static_cast<float>(t.keyToCoord(key[2])) - origin(2);
  const double term_z = dz * dz;
  double term_x = term(kx, ox), term_y = term(ky, oy);
  const bool layer = key[2] == slice_.z;  // (else nothing is occupied on the way)
  const int x0 = slice_.x0, y0 = slice_.y0, w = slice_.width, h = slice_.height;
  const std::uint8_t* const cells = slice_.occupied.data();
  while (true) {
    if (tx < ty) {
      if ((sx < 0 && kx == 0) || (sx > 0 && kx == key_max)) break;  // the tree's edge (castRay warns)
      kx += sx;
      tx += dx;
      term_x = term(kx, ox);
    } else {
      if ((sy < 0 && ky == 0) || (sy > 0 && ky == key_max)) break;
      ky += sy;
      ty += dy;
      term_y = term(ky, oy);
    }
    double dist_sq = 0.0;
    dist_sq += term_x;
    dist_sq += term_y;
    dist_sq += term_z;
    if (dist_sq > max_range_sq) break;
    const unsigned i = static_cast<unsigned>(kx - x0), j = static_cast<unsigned>(ky - y0);
    if (layer && i < static_cast<unsigned>(w) && j < static_cast<unsigned>(h) && cells[static_cast<std::size_t>(j) * w + i]) {
      end = t.keyToCoord(octomap::OcTreeKey(static_cast<octomap::key_type>(kx), static_cast<octomap::key_type>(ky), key[2]));
      return true;
    }
  }
  end = t.keyToCoord(octomap::OcTreeKey(static_cast<octomap::key_type>(kx), static_cast<octomap::key_type>(ky), key[2]));
  return false;
}

void Lidar::scan(const Pose2D& base, double stamp_s, std::mt19937_64& rng, LaserScanData& out) const {
  scanImpl<false>(base, stamp_s, rng, out);
}

void Lidar::scanWithOctreeCastRay(const Pose2D& base, double stamp_s, std::mt19937_64& rng, LaserScanData& out) const {
  scanImpl<true>(base, stamp_s, rng, out);
}

template <bool kWithOctree>
void Lidar::scanImpl(const Pose2D& base, double stamp_s, std::mt19937_64& rng, LaserScanData& out) const {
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
    const bool hit_voxel = kWithOctree ? tree_->castRay(origin, dir, end, true, p.range_max_m) : castRay(origin, dir, end);
    if (hit_voxel) {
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
