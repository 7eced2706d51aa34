// CostGrid: a borrowed view of a costmap's cells (costmap_2d's layout: row-major from the
// lower-left cell, one unsigned char per cell, origin = that cell's lower-left corner) and the
// copy of its lethal cells into the planner's ObstacleField. Free of costmap_2d so it is tested
// on machines without it; Costmap2DView (the plugin) is the costmap_2d side.
#pragma once

#include <cstdint>

#include "energy_dwa_local_planner/planning/obstacle_field.hpp"

namespace edwa::ros_conv {

struct CostGrid {
  const std::uint8_t* cells = nullptr;
  int width = 0, height = 0;
  double resolution_m = 0.05;
  double origin_x_m = 0.0, origin_y_m = 0.0;
};

// Cells with cost >= lethal_from become lethal (255) in `field`, all others free; the field is
// resized when the grid's size or resolution differs, its origin set to the grid's. The caller
// then calls field.recompute() (after releasing the costmap's lock: the distance transform does
// not need it). Throws InvalidInput for an empty grid or a non-positive resolution.
void copyLethalCells(const CostGrid& grid, std::uint8_t lethal_from, ObstacleField& field);

}  // namespace edwa::ros_conv
