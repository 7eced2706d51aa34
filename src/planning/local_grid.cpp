#include "energy_dwa_local_planner/planning/local_grid.hpp"

#include <cmath>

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
  const OccupancyMap& m = *map_;
  const double c = std::cos(robot.yaw_rad), s = std::sin(robot.yaw_rad);
  cv::Point corners[4];
  const double hx[4] = {0.5, 0.5, -0.5, -0.5}, hy[4] = {0.5, -0.5, -0.5, 0.5};
  for (int k = 0; k < 4; ++k) {
    const double x = hx[k] * length_m, y = hy[k] * width_m;
    corners[k] = cv::Point(m.cellX(robot.x_m + c * x - s * y), m.cellY(robot.y_m + s * x + c * y));
  }
  cv::fillConvexPoly(marks_, corners, 4, cv::Scalar(0));  // clipped to the grid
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
  cv::Mat& out = field_.lethal();
  out.setTo(255);  // outside the map is lethal
  const cv::Rect window(i0, j0, window_cells_, window_cells_);
  const cv::Rect inside = window & cv::Rect(0, 0, m.width(), m.height());
  if (inside.area() > 0) {
    const cv::Rect dst(inside.x - i0, inside.y - j0, inside.width, inside.height);
    cv::bitwise_or(static_(inside), marks_(inside), out(dst));
  }
  field_.recompute();
}

}  // namespace edwa
