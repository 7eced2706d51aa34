#include "energy_dwa_local_planner/planning/local_grid.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include <opencv2/imgproc.hpp>

#include "energy_dwa_local_planner/common/invalid_input.hpp"

namespace edwa {

void LocalGridParams::validate(const std::string& p) const {
  requireInRange(window_m, 1.0, 100.0, p + ".window_m");
  requirePositive(obstacle_range_m, p + ".obstacle_range_m");
  requirePositive(raytrace_range_m, p + ".raytrace_range_m");
}

LocalGrid::LocalGrid(std::shared_ptr<const OccupancyMap> map, const LocalGridParams& params)
    : map_(std::move(map)), params_(params) {
  if (!map_) throw InvalidInput("local_grid.map", "null", "a static map");
  params_.validate();
  static_.create(map_->height(), map_->width(), CV_8U);
  for (int j = 0; j < map_->height(); ++j)
    for (int i = 0; i < map_->width(); ++i) static_.at<std::uint8_t>(j, i) = map_->occupied(i, j) ? 255 : 0;
  marks_ = cv::Mat::zeros(map_->height(), map_->width(), CV_8U);
  guard_ = cv::Mat::zeros(map_->height(), map_->width(), CV_8U);
  window_cells_ = static_cast<int>(std::ceil(params_.window_m / map_->resolution()));
  field_.resize(window_cells_, window_cells_, map_->resolution());
}

void LocalGrid::clearObstacles() { marks_.setTo(0); }

void LocalGrid::clearFootprint(const Pose2D& robot, double length_m, double width_m) {
  // The cells whose centres lie within the body grown by half a cell: every cell the body covers
  // more than a sliver of. A loop over the body's bounding box (cv::fillConvexPoly allocates).
  const OccupancyMap& m = *map_;
  const double c = std::cos(robot.yaw_rad), s = std::sin(robot.yaw_rad), res = m.resolution();
  const double hx = 0.5 * length_m + 0.5 * res, hy = 0.5 * width_m + 0.5 * res;
  const double ex = std::abs(c) * hx + std::abs(s) * hy, ey = std::abs(s) * hx + std::abs(c) * hy;
  const int i0 = std::max(m.cellX(robot.x_m - ex), 0), i1 = std::min(m.cellX(robot.x_m + ex), m.width() - 1);
  const int j0 = std::max(m.cellY(robot.y_m - ey), 0), j1 = std::min(m.cellY(robot.y_m + ey), m.height() - 1);
  for (int j = j0; j <= j1; ++j) {
    std::uint8_t* row = marks_.ptr<std::uint8_t>(j);
    const double dy = m.originY() + (j + 0.5) * res - robot.y_m;
    for (int i = i0; i <= i1; ++i) {
      const double dx = m.originX() + (i + 0.5) * res - robot.x_m;
      if (std::abs(c * dx + s * dy) <= hx && std::abs(-s * dx + c * dy) <= hy) row[i] = 0;
    }
  }
}

void LocalGrid::addScan(const Pose2D& sensor, const LaserScanData& scan) {
  const OccupancyMap& m = *map_;
  const int si = m.cellX(sensor.x_m), sj = m.cellY(sensor.y_m);
  if (!m.inside(si, sj)) return;
  // The end cell of ray k, and whether it is a hit that marks.
  const auto end = [&](std::size_t k, int& ei, int& ej) {
    const float r = scan.ranges[k];
    const double reach = std::min(std::isfinite(r) ? static_cast<double>(r) : params_.raytrace_range_m, params_.raytrace_range_m);
    const double a = sensor.yaw_rad + scan.angle_min_rad + k * scan.angle_increment_rad;
    ei = m.cellX(sensor.x_m + reach * std::cos(a)), ej = m.cellY(sensor.y_m + reach * std::sin(a));
    return std::isfinite(r) && r <= params_.obstacle_range_m && m.inside(ei, ej);
  };
  // A ray that grazes a face crosses cells of that face that its neighbours hit: the cells
  // around this scan's hits are guarded from clearing, so faces seen at a shallow angle stay.
  const auto guard = [&](int ei, int ej, std::uint8_t value) {
    for (int dj = -1; dj <= 1; ++dj)
      for (int di = -1; di <= 1; ++di)
        if (m.inside(ei + di, ej + dj)) guard_.at<std::uint8_t>(ej + dj, ei + di) = value;
  };
  int ei = 0, ej = 0;
  for (std::size_t k = 0; k < scan.ranges.size(); ++k)
    if (!std::isnan(scan.ranges[k]) && end(k, ei, ej)) guard(ei, ej, 255);
  for (std::size_t k = 0; k < scan.ranges.size(); ++k) {
    if (std::isnan(scan.ranges[k])) continue;
    const bool hit = end(k, ei, ej);
    // Clear the unguarded cells the ray crossed (not the hit cell). LineIterator clips the ray
    // to the grid.
    cv::LineIterator line(marks_, cv::Point(si, sj), cv::Point(ei, ej), 8);
    cv::LineIterator guarded(guard_, cv::Point(si, sj), cv::Point(ei, ej), 8);
    for (int n = 0; n < line.count - (hit ? 1 : 0); ++n, ++line, ++guarded)
      if (**guarded == 0) **line = 0;
  }
  for (std::size_t k = 0; k < scan.ranges.size(); ++k)
    if (!std::isnan(scan.ranges[k]) && end(k, ei, ej)) {
      marks_.at<std::uint8_t>(ej, ei) = 255;
      guard(ei, ej, 0);
    }
}

void LocalGrid::update(double robot_x_m, double robot_y_m) {
  const OccupancyMap& m = *map_;
  const int i0 = m.cellX(robot_x_m) - window_cells_ / 2, j0 = m.cellY(robot_y_m) - window_cells_ / 2;
  field_.setOrigin(m.originX() + i0 * m.resolution(), m.originY() + j0 * m.resolution());
  // Outside the map is lethal; inside, the static map's cells or the lidar's marks. Loops:
  // cv::Mat::setTo and cv::bitwise_or allocate, and this runs every cycle.
  cv::Mat& out = field_.lethal();
  for (int j = 0; j < window_cells_; ++j) {
    std::uint8_t* row = out.ptr<std::uint8_t>(j);
    const int mj = j0 + j;
    if (mj < 0 || mj >= m.height()) {
      std::fill(row, row + window_cells_, std::uint8_t{255});
      continue;
    }
    const std::uint8_t* fixed = static_.ptr<std::uint8_t>(mj);
    const std::uint8_t* marked = marks_.ptr<std::uint8_t>(mj);
    for (int i = 0; i < window_cells_; ++i) {
      const int mi = i0 + i;
      row[i] = mi < 0 || mi >= m.width() ? 255 : (fixed[mi] | marked[mi]);
    }
  }
  field_.recompute();
}

}  // namespace edwa
