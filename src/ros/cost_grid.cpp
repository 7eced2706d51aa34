#include "energy_dwa_local_planner/ros/cost_grid.hpp"

#include <opencv2/core.hpp>

#include "energy_dwa_local_planner/common/invalid_input.hpp"

namespace edwa::ros_conv {

void copyLethalCells(const CostGrid& grid, std::uint8_t lethal_from, ObstacleField& field) {
  if (!grid.cells || grid.width < 1 || grid.height < 1)
    throw InvalidInput("costmap size", std::to_string(grid.width) + " x " + std::to_string(grid.height), ">= 1 x 1 cells");
  if (!(grid.resolution_m > 0.0)) requirePositive(grid.resolution_m, "costmap resolution");  // its name, a string, only to throw
  if (field.width() != grid.width || field.height() != grid.height || field.resolution() != grid.resolution_m)
    field.resize(grid.width, grid.height, grid.resolution_m);
  field.setOrigin(grid.origin_x_m, grid.origin_y_m);
  // Same layout (row j = y from the bottom, column i = x), so one threshold over the whole block
  // (a loop: cv::compare against a scalar allocates, and this runs every cycle).
  cv::Mat& lethal = field.lethal();
  for (int j = 0; j < grid.height; ++j) {
    const std::uint8_t* cost = grid.cells + static_cast<std::size_t>(j) * grid.width;
    std::uint8_t* out = lethal.ptr<std::uint8_t>(j);
    for (int i = 0; i < grid.width; ++i) out[i] = cost[i] >= lethal_from ? 255 : 0;
  }
}

}  // namespace edwa::ros_conv
