#include "energy_dwa_local_planner/ros/costmap_2d_view.hpp"

#include <mutex>

#include <costmap_2d/cost_values.h>

#include "energy_dwa_local_planner/ros/cost_grid.hpp"

namespace edwa {

void Costmap2DView::update(double, double) {
  {
    // The costmap's update thread writes the master grid under this (recursive) mutex.
    std::lock_guard<costmap_2d::Costmap2D::mutex_t> lock(*costmap_->getMutex());
    ros_conv::CostGrid grid;
    grid.cells = costmap_->getCharMap();
    grid.width = static_cast<int>(costmap_->getSizeInCellsX());
    grid.height = static_cast<int>(costmap_->getSizeInCellsY());
    grid.resolution_m = costmap_->getResolution();
    grid.origin_x_m = costmap_->getOriginX();
    grid.origin_y_m = costmap_->getOriginY();
    ros_conv::copyLethalCells(grid, costmap_2d::LETHAL_OBSTACLE, field_);
  }
  field_.recompute();
}

}  // namespace edwa
