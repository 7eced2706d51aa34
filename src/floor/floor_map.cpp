#include "energy_dwa_local_planner/floor/floor_map.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>

#include "energy_dwa_local_planner/common/invalid_input.hpp"

namespace edwa {

FloorMap::FloorMap(const OccupancyMap& map, const std::vector<Obstacle>& obstacles, const std::string& section,
                   const Footprint& footprint)
    : footprint_(footprint) {
  const double res = map.resolution();
  field_.resize(map.width(), map.height(), res);
  field_.setOrigin(map.originX(), map.originY());
  cv::Mat& lethal = field_.lethal();
  for (int j = 0; j < map.height(); ++j)
    for (int i = 0; i < map.width(); ++i) lethal.at<std::uint8_t>(j, i) = map.occupied(i, j) ? 255 : 0;
  for (const Obstacle& o : obstacles) {
    if (!o.presentOn(section)) continue;
    ++obstacles_;
    // Every cell the obstacle overlaps (a cell's centre within half a cell of it).
    const double reach = o.shape == Obstacle::Shape::kCylinder ? o.radius_m : 0.5 * std::hypot(o.length_m, o.width_m);
    const int i0 = std::max(0, map.cellX(o.x_m - reach) - 1), i1 = std::min(map.width() - 1, map.cellX(o.x_m + reach) + 1);
    const int j0 = std::max(0, map.cellY(o.y_m - reach) - 1), j1 = std::min(map.height() - 1, map.cellY(o.y_m + reach) + 1);
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i)
        if (o.contains(map.centerX(i), map.centerY(j), 0.5 * res)) lethal.at<std::uint8_t>(j, i) = 255;
  }
  // The map's edge is a wall, whether or not the map draws one.
  lethal.row(0).setTo(255), lethal.row(map.height() - 1).setTo(255);
  lethal.col(0).setTo(255), lethal.col(map.width() - 1).setTo(255);
  field_.recompute();
  for (const FootprintCircle& c : footprint_.circles)
    reach_ = std::max(reach_, std::hypot(c.x_m, c.y_m) + footprint_.radius_m);
}

bool FloorMap::poseFree(const Pose2D& p) const {
  const float centre = clearance(p.x_m, p.y_m);
  if (centre < 0.0f) return false;
  if (centre > reach_) return true;
  const float c = static_cast<float>(std::cos(p.yaw_rad)), s = static_cast<float>(std::sin(p.yaw_rad));
  const float x = static_cast<float>(p.x_m), y = static_cast<float>(p.y_m);
  for (const FootprintCircle& fc : footprint_.circles) {
    const float d = field_.clearance(x + c * fc.x_m - s * fc.y_m, y + s * fc.x_m + c * fc.y_m);
    if (d <= footprint_.radius_m) return false;  // as the obstacle critic: touching collides
  }
  return true;
}

RouteHeuristic::RouteHeuristic(const FloorMap& map, double resolution_m, const std::vector<RouteGate>& gates,
                               const Pose2D& goal, double goal_tolerance_m)
    : res_(resolution_m) {
  requirePositive(resolution_m, "floor.lattice.heuristic_resolution_m");
  const ObstacleField& f = map.field();
  origin_x_ = f.originX(), origin_y_ = f.originY();
  width_ = static_cast<int>(std::ceil(f.width() * f.resolution() / res_));
  height_ = static_cast<int>(std::ceil(f.height() * f.resolution() / res_));
  slack_ = res_ * M_SQRT1_2;
  const double need = map.inscribedRadiusM() - res_;
  free_.assign(static_cast<std::size_t>(width_) * height_, 0);
  for (int j = 0; j < height_; ++j)
    for (int i = 0; i < width_; ++i)
      free_[static_cast<std::size_t>(j) * width_ + i] =
          map.clearance(origin_x_ + (i + 0.5) * res_, origin_y_ + (j + 0.5) * res_) >= need;
  const float inf = std::numeric_limits<float>::infinity();
  // Cells within `radius` of a point (and free), for the seeds.
  const auto disc = [&](double x, double y, double radius, const std::function<void(int)>& each) {
    int n = 0;
    const int i0 = std::max(0, static_cast<int>((x - radius - origin_x_) / res_) - 1);
    const int i1 = std::min(width_ - 1, static_cast<int>((x + radius - origin_x_) / res_) + 1);
    const int j0 = std::max(0, static_cast<int>((y - radius - origin_y_) / res_) - 1);
    const int j1 = std::min(height_ - 1, static_cast<int>((y + radius - origin_y_) / res_) + 1);
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        const int c = j * width_ + i;
        if (free_[c] && std::hypot(origin_x_ + (i + 0.5) * res_ - x, origin_y_ + (j + 0.5) * res_ - y) <= radius) {
          each(c);
          ++n;
        }
      }
    return n;
  };
  dist_.assign(gates.size() + 1, std::vector<float>(free_.size(), inf));
  std::vector<float>& last = dist_.back();
  if (disc(goal.x_m, goal.y_m, goal_tolerance_m + slack_, [&](int c) { last[c] = 0.0f; }) == 0) {
    const int c = cell(goal.x_m, goal.y_m);
    if (c < 0) throw InvalidInput("floor goal", "(" + formatNumber(goal.x_m) + ", " + formatNumber(goal.y_m) + ")", "a point on the map");
    free_[c] = 1, last[c] = 0.0f;
  }
  dijkstra(last);
  for (std::size_t k = gates.size(); k-- > 0;) {
    const RouteGate& g = gates[k];
    std::vector<float>& d = dist_[k];
    const std::vector<float>& next = dist_[k + 1];
    const int seeds = disc(g.x_m, g.y_m, g.radius_m + slack_, [&](int c) { d[c] = next[c]; });
    if (seeds == 0) throw InvalidInput("floor route gate", g.name, "room for the SGV within " + formatNumber(g.radius_m) + " m of it");
    dijkstra(d);
  }
}

int RouteHeuristic::cell(double x, double y) const {
  const double gx = (x - origin_x_) / res_, gy = (y - origin_y_) / res_;
  if (!(gx >= 0.0 && gy >= 0.0 && gx < width_ && gy < height_)) return -1;
  return static_cast<int>(gy) * width_ + static_cast<int>(gx);
}

double RouteHeuristic::distanceM(double x, double y, std::size_t k) const {
  const int c = cell(x, y);
  if (c < 0 || k >= dist_.size()) return std::numeric_limits<double>::infinity();
  const float d = dist_[k][c];
  return std::isfinite(d) ? std::max(0.0, d - slack_) : std::numeric_limits<double>::infinity();
}

void RouteHeuristic::dijkstra(std::vector<float>& dist) const {
  // 16 neighbours; a knight's move needs both cells it crosses free.
  struct Move {
    int di, dj;
    float len;
    int ci0, cj0, ci1, cj1;  // cells crossed (relative)
  };
  std::vector<Move> moves;
  for (int di = -2; di <= 2; ++di)
    for (int dj = -2; dj <= 2; ++dj) {
      const int a = std::abs(di), b = std::abs(dj);
      if ((a == 0 && b == 0) || a + b > 3 || (a == 2 && b == 2) || (a + b == 2 && (a == 0 || b == 0))) continue;
      Move m{di, dj, static_cast<float>(std::hypot(di, dj) * res_), 0, 0, 0, 0};
      if (a + b == 3) {  // (±1, ±2) or (±2, ±1): crosses the two cells beside its midpoint
        m.ci0 = a == 2 ? di / 2 : 0, m.cj0 = b == 2 ? dj / 2 : 0;
        m.ci1 = a == 2 ? di / 2 : di, m.cj1 = b == 2 ? dj / 2 : dj;
      }
      moves.push_back(m);
    }
  using Item = std::pair<float, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  for (std::size_t c = 0; c < dist.size(); ++c)
    if (std::isfinite(dist[c])) open.push({dist[c], static_cast<int>(c)});
  while (!open.empty()) {
    const auto [d, c] = open.top();
    open.pop();
    if (d > dist[c]) continue;
    const int i = c % width_, j = c / width_;
    for (const Move& m : moves) {
      const int ni = i + m.di, nj = j + m.dj;
      if (ni < 0 || nj < 0 || ni >= width_ || nj >= height_) continue;
      const int nc = nj * width_ + ni;
      if (!free_[nc]) continue;
      if (m.ci0 != 0 || m.cj0 != 0 || m.ci1 != 0 || m.cj1 != 0)
        if (!free_[(j + m.cj0) * width_ + i + m.ci0] || !free_[(j + m.cj1) * width_ + i + m.ci1]) continue;
      const float nd = d + m.len;
      if (nd < dist[nc]) {
        dist[nc] = nd;
        open.push({nd, nc});
      }
    }
  }
}

}  // namespace edwa
