// GridDistance: distances through free space from seed cells over the obstacle field's window —
// dwa_local_planner's path and goal grids. Cells where the footprint's inscribed circle would hit
// an obstacle cost kSoftWallFactor times as much to cross, so the distance to a plan blocked by
// an unexpected obstacle runs around it, and a rollout ending in front of the obstacle is not
// "closer to the goal"; but they are not impassable: an SGV that stands among such cells (braked
// next to an obstacle) still sees which way leads out, where hard walls made every rollout
// "unreachable" and equal, and it stood still. Obstacle cells themselves are impassable. Dial's
// bucket Dijkstra on the 8-connected grid with the 5-7 chamfer weights (7/5 ≈ √2 to 1 %); each
// bucket is a doubly linked list threaded through per-cell arrays, so a cell whose distance drops
// moves to its new bucket in O(1) and the buckets take 2 ints per cell in all. Buffers are sized
// with the window; no allocation after.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "energy_dwa_local_planner/common/pose2d.hpp"
#include "energy_dwa_local_planner/planning/obstacle_field.hpp"

namespace edwa {

class GridDistance {
 public:
  // Seeds: the cells of `points` (in the field's window) that are free. wall_clearance_m: cells
  // closer than this to a lethal cell are soft walls (see above). Cells closer than
  // near_clearance_m (but not soft walls) cost near_factor (≥ 1) times as much: where the SGV must
  // pass slower, the way takes longer. Returns the number of seeds used.
  int compute(const ObstacleField& field, const std::vector<Pose2D>& points, double wall_clearance_m,
              double near_clearance_m = 0.0, double near_factor = 1.0);
  // Distance (m) at a point, interpolated bilinearly between cell centres so that moves smaller
  // than a cell still count; `unreachable` outside the window or where no path leads.
  float at(float x_m, float y_m) const {
    const float gx = (x_m - origin_x_) * inv_res_ - 0.5f, gy = (y_m - origin_y_) * inv_res_ - 0.5f;
    if (!(gx >= 0.0f && gy >= 0.0f && gx < width_ - 1 && gy < height_ - 1)) return cell(x_m, y_m);
    const int i = static_cast<int>(gx), j = static_cast<int>(gy);
    const float fx = gx - i, fy = gy - j;
    const float* row0 = &dist_[static_cast<std::size_t>(j) * width_ + i];
    const float* row1 = row0 + width_;
    const float d00 = row0[0], d10 = row0[1], d01 = row1[0], d11 = row1[1];
    if (std::max(std::max(d00, d10), std::max(d01, d11)) >= unreachable_) return cell(x_m, y_m);
    return (1 - fy) * ((1 - fx) * d00 + fx * d10) + fy * ((1 - fx) * d01 + fx * d11);
  }
  // The value of the cell containing the point.
  float cell(float x_m, float y_m) const {
    int i, j;
    return index(x_m, y_m, i, j) ? dist_[static_cast<std::size_t>(j) * width_ + i] : unreachable_;
  }
  float unreachable() const { return unreachable_; }
  bool free(double x_m, double y_m) const;

 private:
  // The cell of a point, one rule for seeds, look-ups and free() (mixing float and double here
  // once put a seed one cell outside the grid while free() called it inside).
  bool index(double x_m, double y_m, int& i, int& j) const {
    const double gx = (x_m - origin_x_) * inv_res_, gy = (y_m - origin_y_) * inv_res_;
    if (!(gx >= 0.0 && gy >= 0.0)) return false;
    i = static_cast<int>(gx), j = static_cast<int>(gy);
    return i < width_ && j < height_;
  }
  void pushCell(int c, int d);
  void unlinkCell(int c, int d);

  int width_ = 0, height_ = 0;
  float origin_x_ = 0, origin_y_ = 0, inv_res_ = 20, res_ = 0.05f;
  float unreachable_ = 1e3f;
  std::vector<float> dist_;
  std::vector<int> steps_;  // chamfer distance in fifths of a cell
  // 0 obstacle, 1 closer than the wall clearance (soft wall), 2 closer than the near clearance, 3 free
  std::vector<std::uint8_t> passable_;
  static constexpr int kSoftWallFactor = 10;
  static constexpr int kBuckets = 128;  // > the largest edge weight, 7 × kSoftWallFactor
  int head_[kBuckets] = {};        // first cell of each bucket's list, −1 when empty
  std::vector<int> next_, prev_;   // per cell: its neighbours in its bucket's list, −1 at the ends
};

}  // namespace edwa
