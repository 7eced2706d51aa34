#include "energy_dwa_local_planner/ros/cost_grid.hpp"

#include <opencv2/core.hpp>

#include "energy_dwa_local_planner/common/invalid_input.hpp"

namespace edwa::ros_conv {

void copyLethalCells(const CostGrid& grid, std::uint8_t lethal_from, ObstacleField& field) {
  if (!grid.cells || grid.width < 1 || grid.height < 1)
    throw InvalidInput("costmap size", std::to_string(grid.width) + " x " + std::to_string(grid.height), ">= 1 x 1 cells");
  requirePositive(grid.resolution_m, "costmap resolution");
  if (field.width() != grid.width || field.height() != grid.height || field.resolution() != grid.resolution_m)
    field.resize(grid.width, grid.height, grid.resolution_m);
  field.setOrigin(grid.origin_x_m, grid.origin_y_m);
  // Same layout (row j = y from the bottom, column i = x), so one threshold over the whole block.
  const cv::Mat costs(grid.height, grid.width, CV_8U, const_cast<std::uint8_t*>(grid.cells));
  cv::compare(costs, static_cast<double>(lethal_from), field.lethal(), cv::CMP_GE);
}

}  // namespace edwa::ros_conv
