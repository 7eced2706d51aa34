// FloorMap: what the energy floor's path must stay clear of — the known map plus the unexpected
// obstacles present on the section (scenario.yaml `obstacles`), seen all at once (no lidar) — and
// the SGV's footprint against it. RouteHeuristic: the lower bound on the distance still to drive
// that guides the lattice search.
#pragma once

#include <string>
#include <vector>

#include "energy_dwa_local_planner/common/pose2d.hpp"
#include "energy_dwa_local_planner/planning/footprint.hpp"
#include "energy_dwa_local_planner/planning/obstacle_field.hpp"
#include "energy_dwa_local_planner/map/occupancy_map.hpp"
#include "energy_dwa_local_planner/map/scenario.hpp"

namespace edwa {

class FloorMap {
 public:
  // Occupied map cells and every cell an obstacle present on `section` overlaps are lethal;
  // outside the map is lethal too. The footprint is the planner's circle cover of the padded
  // body (Footprint::fromVehicle), checked as the planner's obstacle critic checks it: a pose
  // collides when a circle's centre is no farther than its radius from a lethal cell.
  FloorMap(const OccupancyMap& map, const std::vector<Obstacle>& obstacles, const std::string& section,
           const Footprint& footprint);

  bool poseFree(const Pose2D& pose) const;
  // Distance (m) from the point to the nearest lethal cell, −1 outside the map.
  float clearance(double x_m, double y_m) const {
    return field_.clearance(static_cast<float>(x_m), static_cast<float>(y_m));
  }
  const ObstacleField& field() const { return field_; }
  const Footprint& footprint() const { return footprint_; }
  // Half the padded body's width: a disc of this radius about P lies inside the footprint.
  double inscribedRadiusM() const { return 0.5 * footprint_.width_m; }
  int obstacleCount() const { return obstacles_; }

 private:
  ObstacleField field_;
  Footprint footprint_;
  float reach_ = 0.0f;  // beyond this clearance of P no circle can touch anything
  int obstacles_ = 0;
};

// A disc the path must pass through (P within radius_m of the centre), in order.
struct RouteGate {
  double x_m = 0.0;
  double y_m = 0.0;
  double radius_m = 0.0;
  std::string name;  // for messages, e.g. "waypoint 3 (12.6, 5.55)"
};

// For every gate k, the grid distance D_k from each cell to the goal through gates k, k+1, ...
// in order, for a disc of the footprint's inscribed radius (a relaxation of the footprint: any
// path the footprint can drive, its inscribed disc can too). Dijkstra on a 16-connected grid
// (within 2.7 % of Euclidean in every direction), cells free when their centre's clearance is at
// least the inscribed radius less one cell (optimistic), so distanceM() is a lower bound on the
// length still to drive up to the grid's few per cent.
class RouteHeuristic {
 public:
  RouteHeuristic(const FloorMap& map, double resolution_m, const std::vector<RouteGate>& gates, const Pose2D& goal,
                 double goal_tolerance_m);
  // Lower bound (m) from (x, y), with gates [0, k) already passed; +inf where nothing leads on.
  double distanceM(double x_m, double y_m, std::size_t k) const;
  double resolution() const { return res_; }

 private:
  int cell(double x_m, double y_m) const;
  void dijkstra(std::vector<float>& dist) const;
  int width_ = 0, height_ = 0;
  double res_ = 0.1, origin_x_ = 0.0, origin_y_ = 0.0, slack_ = 0.0;
  std::vector<std::uint8_t> free_;
  std::vector<std::vector<float>> dist_;  // [k][cell], k = 0 .. gates
};

}  // namespace edwa
