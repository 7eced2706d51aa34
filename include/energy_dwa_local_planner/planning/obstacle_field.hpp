// ObstacleField: a local window of the costmap as lethal cells and the distance from every cell
// to the nearest lethal one (the exact Euclidean distance transform). The planner's obstacle
// critic reads only this, so it runs the same on costmap_2d (plugin) and on the core's LocalGrid.
#pragma once

#include <cstddef>
#include <vector>

#include <opencv2/core.hpp>

namespace edwa {

class ObstacleField {
 public:
  // Sizes the window (cells) once; resize() again only when the window's size changes.
  void resize(int width, int height, double resolution_m);
  // The window's lower-left corner in the planning frame; cells are row j = y, column i = x.
  void setOrigin(double x_m, double y_m) {
    origin_x_ = x_m, origin_y_ = y_m;
    origin_xf_ = static_cast<float>(x_m), origin_yf_ = static_cast<float>(y_m);
  }
  cv::Mat& lethal() { return lethal_; }  // CV_8U, 255 = lethal, 0 = free; fill, then recompute()
  const cv::Mat& lethal() const { return lethal_; }
  // Recomputes the distances (metres) from the lethal mask, every cycle of both hosts: the exact
  // Euclidean distance transform (Felzenszwalb and Huttenlocher's lower envelope of parabolas,
  // row by row over each column's distances), the same distances as cv::distanceTransform with
  // DIST_MASK_PRECISE (test_planner checks it), into buffers sized by resize(): OpenCV's
  // allocates scratch on every call, and this runs in the control loop. With no lethal cell at
  // all every distance is kNoObstacleM.
  void recompute();
  static constexpr float kNoObstacleM = 1e6f;

  int width() const { return lethal_.cols; }
  int height() const { return lethal_.rows; }
  double resolution() const { return resolution_; }
  const cv::Mat& distance() const { return distance_; }  // CV_32F, metres
  double originX() const { return origin_x_; }
  double originY() const { return origin_y_; }
  // Distance (m) from the point to the nearest lethal cell; −1 outside the window (unknown).
  // In float throughout (the critics call it for every circle of every pose): the cell's
  // coordinates are checked against the window before they become indices, so a NaN is outside.
  float clearance(float x_m, float y_m) const {
    const float fi = (x_m - origin_xf_) * inv_res_, fj = (y_m - origin_yf_) * inv_res_;
    if (!(fi >= 0.0f && fj >= 0.0f && fi < width_f_ && fj < height_f_)) return -1.0f;
    return distance_data_[static_cast<std::size_t>(static_cast<int>(fj)) * stride_ + static_cast<std::size_t>(static_cast<int>(fi))];
  }
  bool contains(double x_m, double y_m) const {
    return x_m >= origin_x_ && y_m >= origin_y_ && x_m < origin_x_ + width() * resolution_ &&
           y_m < origin_y_ + height() * resolution_;
  }

 private:
  cv::Mat lethal_, distance_;
  // recompute()'s scratch: squared distances (cells²) along the columns, the run since the last
  // lethal cell per column, the lower envelope of one row's parabolas (apexes, boundaries).
  std::vector<float> column_sq_, run_;
  std::vector<int> apex_;
  std::vector<double> boundary_;
  double resolution_ = 0.05, origin_x_ = 0.0, origin_y_ = 0.0;
  float inv_res_ = 20.0f;
  // clearance()'s view of the window: its origin and size in float, distance_'s cells and row stride.
  float origin_xf_ = 0.0f, origin_yf_ = 0.0f, width_f_ = 0.0f, height_f_ = 0.0f;
  const float* distance_data_ = nullptr;
  std::size_t stride_ = 0;
};

// The view of a costmap the planner gets: refreshed once per cycle around the robot.
class CostmapView {
 public:
  virtual ~CostmapView() = default;
  // Refresh the field for the robot at `robot_x_m`, `robot_y_m` (planning frame).
  virtual void update(double robot_x_m, double robot_y_m) = 0;
  virtual const ObstacleField& field() const = 0;
};

}  // namespace edwa
