// LocalGrid: the core's costmap for planner_node and the benchmarks (DESIGN.md §2): the static
// map plus an obstacle layer marked and cleared by the lidar (ray tracing with cv::LineIterator),
// seen through a rolling window around the robot whose distances come from cv::distanceTransform.
#pragma once

#include <memory>

#include <opencv2/core.hpp>

#include "energy_dwa_local_planner/common/pose2d.hpp"
#include "energy_dwa_local_planner/planning/obstacle_field.hpp"
#include "energy_dwa_local_planner/map/laser_scan.hpp"
#include "energy_dwa_local_planner/map/occupancy_map.hpp"

namespace edwa {

struct LocalGridParams {
  double window_m = 8.0;           // side of the rolling window around the robot: ±4 m, so an
                                   // obstacle on the plan is seen ~3 m before the front bumper
  double obstacle_range_m = 6.0;   // lidar hits farther than this do not mark
  double raytrace_range_m = 8.0;   // clear free space along rays up to this range
  void validate(const std::string& prefix = "local_grid") const;
};

class LocalGrid final : public CostmapView {
 public:
  LocalGrid(std::shared_ptr<const OccupancyMap> map, const LocalGridParams& params);
  // Marks the hit of each ray (within obstacle_range) and clears the cells it passed, except
  // those next to a hit of the same scan.
  void addScan(const Pose2D& sensor_pose, const LaserScanData& scan);
  void clearObstacles();
  // Clears the lidar's marks under the robot's body, a length_m x width_m rectangle centred on
  // base_link (costmap_2d's footprint clearing): the robot cannot stand in an obstacle, and its
  // scanner never sees its own body to clear marks put there (a bad scan, a scanner seeing the
  // bumper). Allocates nothing.
  void clearFootprint(const Pose2D& robot, double length_m, double width_m);
  void update(double robot_x_m, double robot_y_m) override;
  const ObstacleField& field() const override { return field_; }
  const OccupancyMap& map() const { return *map_; }
  // Cells the lidar currently marks as obstacles (for tests and visualisation).
  int markedCells() const { return cv::countNonZero(marks_); }

 private:
  std::shared_ptr<const OccupancyMap> map_;
  LocalGridParams params_;
  cv::Mat static_;  // CV_8U over the whole map, row j = map row j (y up), 255 = occupied
  cv::Mat marks_;   // CV_8U lidar obstacle layer, same geometry
  cv::Mat guard_;   // CV_8U, non-zero around the current scan's hits while it is applied
  ObstacleField field_;
  int window_cells_ = 160;
};

}  // namespace edwa
