// Costmap2DView: the planner's CostmapView of a costmap_2d::Costmap2D (the nav_core plugin's
// local costmap). Each update() copies the costmap, under its mutex, into the ObstacleField:
// cells with cost >= LETHAL_OBSTACLE (254) are lethal, which includes NO_INFORMATION (255) where
// the costmap tracks unknown space (dwa_local_planner rejects both as well).
// INSCRIBED_INFLATED_OBSTACLE (253) and the rest of the inflation are not lethal: the obstacle
// critic checks the SGV's true 1.65 x 0.76 m footprint against the distance to real obstacles
// and applies its own inflation_radius / cost_scaling_factor, so counting the costmap's
// inflation as obstacles would inflate twice and close doors the SGV fits through.
// Built only with the plugin (needs costmap_2d).
#pragma once

#include <costmap_2d/costmap_2d.h>

#include "energy_dwa_local_planner/planning/obstacle_field.hpp"

namespace edwa {

class Costmap2DView final : public CostmapView {
 public:
  explicit Costmap2DView(costmap_2d::Costmap2D* costmap) : costmap_(costmap) {}
  // The costmap is already a window around the robot (rolling) or the whole map: copied whole,
  // origin and size from the costmap, so the robot position is not needed. Throws InvalidInput
  // for an empty costmap.
  void update(double robot_x_m, double robot_y_m) override;
  const ObstacleField& field() const override { return field_; }

 private:
  costmap_2d::Costmap2D* costmap_;
  ObstacleField field_;
};

}  // namespace edwa
