// Fixtures shared by the energy-floor tests: the shipped planner parameters, a walled empty room,
// a box load and a one-section scenario through it.
#pragma once

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "test_config.hpp"
#include "energy_dwa_local_planner/planning/planner_params.hpp"
#include "energy_dwa_local_planner/map/occupancy_map.hpp"
#include "energy_dwa_local_planner/map/scenario.hpp"

namespace edwa::test {

inline const PlannerParams& shippedPlanner() {
  static const PlannerParams p = loadPlannerParams(sourcePath("config/planner.yaml"));
  return p;
}

// A walled room of w × h metres (0.05 m cells, 0.2 m walls), nothing inside.
inline std::shared_ptr<const OccupancyMap> room(double w_m, double h_m) {
  const double res = 0.05;
  const int w = static_cast<int>(std::lround(w_m / res)), h = static_cast<int>(std::lround(h_m / res));
  std::vector<OccupancyMap::Cell> cells(static_cast<std::size_t>(w) * h, OccupancyMap::Cell::kFree);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      const double x = (i + 0.5) * res, y = (j + 0.5) * res;
      if (x < 0.2 || y < 0.2 || x > w_m - 0.2 || y > h_m - 0.2)
        cells[static_cast<std::size_t>(j) * w + i] = OccupancyMap::Cell::kOccupied;
    }
  return std::make_shared<const OccupancyMap>(w, h, res, 0.0, 0.0, std::move(cells));
}

inline BoxLoad box(double mass_kg, double x_m, double y_m) {
  BoxLoad b;
  b.mass_kg = mass_kg, b.length_m = 0.40, b.width_m = 0.30, b.height_m = 0.25;
  b.x_m = x_m, b.y_m = y_m, b.z_m = 0.125;
  return b;
}

// One section from `start` to `goal` with these loads and obstacles.
inline Scenario oneSection(const Pose2D& start, const Pose2D& goal, const std::vector<BoxLoad>& loads,
                           const std::vector<Obstacle>& obstacles = {}, const std::string& vehicle = "table4_sgv") {
  Scenario sc;
  sc.name = "test_room";
  sc.vehicle = vehicle;
  sc.start = start;
  Section s;
  s.name = "a", s.from = "start", s.to = "end";
  s.goal = goal;
  s.waypoints = {{goal.x_m, goal.y_m}};
  s.loads = loads;
  sc.sections = {s};
  sc.obstacles = obstacles;
  return sc;
}

}  // namespace edwa::test
