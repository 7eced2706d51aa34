#include "energy_dwa_local_planner/planning/obstacle_field.hpp"

#include <opencv2/imgproc.hpp>

#include "energy_dwa_local_planner/common/invalid_input.hpp"

namespace edwa {

void ObstacleField::resize(int width, int height, double resolution_m) {
  if (width < 1 || height < 1) throw InvalidInput("obstacle field size", std::to_string(width) + " × " + std::to_string(height), ">= 1 × 1 cells");
  requirePositive(resolution_m, "obstacle field resolution");
  resolution_ = resolution_m;
  inv_res_ = static_cast<float>(1.0 / resolution_m);
  lethal_.create(height, width, CV_8U);
  lethal_.setTo(0);
  free_.create(height, width, CV_8U);
  distance_.create(height, width, CV_32F);
  recompute();
}

void ObstacleField::recompute() {
  // distanceTransform measures the distance to the nearest zero pixel: free cells non-zero.
  cv::compare(lethal_, 0, free_, cv::CMP_EQ);
  cv::distanceTransform(free_, distance_, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  distance_ *= resolution_;
}

}  // namespace edwa
