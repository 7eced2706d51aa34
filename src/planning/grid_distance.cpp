#include "energy_dwa_local_planner/planning/grid_distance.hpp"

#include <algorithm>
#include <cmath>

namespace edwa {

namespace {
constexpr int kCoarsen = 2;
}

bool GridDistance::free(double x_m, double y_m) const {
  int i, j;
  return index(x_m, y_m, i, j) && passable_[static_cast<std::size_t>(j) * width_ + i] >= 2;
}

int GridDistance::compute(const ObstacleField& field, const std::vector<Pose2D>& points, double wall_clearance_m,
                          double near_clearance_m, double near_factor) {
  // On cells of kCoarsen × kCoarsen field cells (4× fewer): the grids shape costs, they need not
  // resolve 5 cm; a coarse cell is passable when all its fine cells are.
  const int fw = field.width(), fh = field.height();
  const int w = (fw + kCoarsen - 1) / kCoarsen, h = (fh + kCoarsen - 1) / kCoarsen;
  const std::size_t n = static_cast<std::size_t>(w) * h;
  if (dist_.size() != n) {  // only when the window changes size
    dist_.resize(n);
    steps_.resize(n);
    passable_.resize(n);
    next_.resize(n);
    prev_.resize(n);
  }
  width_ = w, height_ = h;
  res_ = static_cast<float>(field.resolution() * kCoarsen);
  inv_res_ = 1.0f / res_;
  origin_x_ = static_cast<float>(field.originX()), origin_y_ = static_cast<float>(field.originY());
  unreachable_ = 4.0f * (w + h) * res_;
  constexpr int kInf = 1 << 30;
  const float wall = static_cast<float>(wall_clearance_m), near = static_cast<float>(near_clearance_m);
  const cv::Mat& clearance = field.distance();
  std::fill(passable_.begin(), passable_.end(), std::uint8_t{3});
  for (int fj = 0; fj < fh; ++fj) {
    const float* row = clearance.ptr<float>(fj);
    std::uint8_t* out = &passable_[static_cast<std::size_t>(fj / kCoarsen) * w];
    for (int fi = 0; fi < fw; ++fi) {
      std::uint8_t& o = out[fi / kCoarsen];
      const float c = row[fi];
      o = std::min<std::uint8_t>(o, c <= 0.0f ? 0 : c < wall ? 1 : c < near ? 2 : 3);
    }
  }
  std::fill(steps_.begin(), steps_.end(), kInf);
  std::fill(std::begin(head_), std::end(head_), -1);
  int seeds = 0;
  for (const Pose2D& p : points) {
    int i, j;
    if (!index(p.x_m, p.y_m, i, j)) continue;
    const int c = j * w + i;
    if (passable_[static_cast<std::size_t>(c)] < 2 || steps_[static_cast<std::size_t>(c)] == 0) continue;
    steps_[static_cast<std::size_t>(c)] = 0;
    pushCell(c, 0);
    ++seeds;
  }
  // Dial: process distances in increasing order; weights 5 and 7 (times kSoftWallFactor into a
  // soft wall) land in later buckets only, fewer than kBuckets ahead.
  static constexpr int kDi[8] = {1, -1, 0, 0, 1, 1, -1, -1};
  static constexpr int kDj[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  static constexpr int kW[8] = {5, 5, 5, 5, 7, 7, 7, 7};
  // Edge weights by the passability of the cell entered: soft wall, near, free.
  const double f = std::clamp(near_factor, 1.0, static_cast<double>(kSoftWallFactor));
  const int weight[4][2] = {{0, 0}, {5 * kSoftWallFactor, 7 * kSoftWallFactor},
                            {static_cast<int>(std::lround(5 * f)), static_cast<int>(std::lround(7 * f))}, {5, 7}};
  std::size_t pending = static_cast<std::size_t>(seeds);  // cells in the buckets
  for (int d = 0; pending > 0; ++d) {
    int& head = head_[d % kBuckets];
    while (head >= 0) {  // new entries go to later buckets only (0 < weight < kBuckets)
      const int c = head;
      unlinkCell(c, d);
      --pending;
      const int ci = c % w, cj = c / w;
      for (int e = 0; e < 8; ++e) {
        const int ni = ci + kDi[e], nj = cj + kDj[e];
        if (ni < 0 || nj < 0 || ni >= w || nj >= h) continue;
        const std::size_t nc = static_cast<std::size_t>(nj) * w + ni;
        if (passable_[nc] == 0) continue;
        const int nd = d + weight[passable_[nc]][kW[e] == 7];
        if (nd < steps_[nc]) {
          if (steps_[nc] != kInf) unlinkCell(static_cast<int>(nc), steps_[nc]);  // reached sooner
          else ++pending;
          steps_[nc] = nd;
          pushCell(static_cast<int>(nc), nd);
        }
      }
    }
  }
  const float scale = res_ / 5.0f;
  for (std::size_t c = 0; c < n; ++c) dist_[c] = steps_[c] == kInf ? unreachable_ : steps_[c] * scale;
  return seeds;
}

void GridDistance::pushCell(int c, int d) {
  int& head = head_[d % kBuckets];
  prev_[static_cast<std::size_t>(c)] = -1;
  next_[static_cast<std::size_t>(c)] = head;
  if (head >= 0) prev_[static_cast<std::size_t>(head)] = c;
  head = c;
}

void GridDistance::unlinkCell(int c, int d) {
  const int p = prev_[static_cast<std::size_t>(c)], q = next_[static_cast<std::size_t>(c)];
  if (p >= 0) next_[static_cast<std::size_t>(p)] = q;
  else head_[d % kBuckets] = q;
  if (q >= 0) prev_[static_cast<std::size_t>(q)] = p;
}

}  // namespace edwa
