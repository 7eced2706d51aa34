// Scenario: a world's start pose, route sections (goal, global-path waypoints, load set) and the
// unexpected obstacles the planner's map does not show. Format: worlds/README.md.
#pragma once

#include <string>
#include <vector>

#include "energy_dwa_local_planner/common/pose2d.hpp"
#include "energy_dwa_local_planner/dynamics/box_load.hpp"
#include "energy_dwa_local_planner/sgv_config.hpp"

namespace edwa {

struct Obstacle {
  enum class Shape { kBox, kCylinder };
  Shape shape = Shape::kBox;
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;
  double length_m = 0.0;  // box
  double width_m = 0.0;   // box
  double radius_m = 0.0;  // cylinder
  double height_m = 1.0;
  std::vector<std::string> sections;  // empty: present on every section

  bool presentOn(const std::string& section) const;
  // Whether a world point lies inside the obstacle's footprint grown by `margin_m`.
  bool contains(double x_m, double y_m, double margin_m = 0.0) const;
};

struct PlanarWaypoint {
  double x_m;
  double y_m;
};

struct Section {
  std::string name;
  std::string from;
  std::string to;
  Pose2D goal;
  std::vector<PlanarWaypoint> waypoints;  // global path from the previous stop; the goal is last
  // Waypoints passed without stopping (indices into `waypoints`, increasing, none the last): a
  // section that loops back to where it started (the lab) is driven in legs ending at these, each
  // leg handed over to the next before the planner would stop at its end.
  std::vector<std::size_t> via;
  std::vector<BoxLoad> loads;
  double routeLengthM(const Pose2D& from) const;  // polyline length from `from` along the waypoints
};

struct Scenario {
  std::string name;
  std::string description;
  std::string path;      // the scenario file
  std::string map_path;  // resolved map YAML path
  std::string vehicle;   // preset of config/sgv.yaml
  Pose2D start;
  std::vector<Section> sections;
  std::vector<Obstacle> obstacles;

  const Section& section(const std::string& name) const;  // InvalidInput if unknown
  // Where section k starts: the start pose, or the previous section's goal.
  Pose2D sectionStart(std::size_t k) const;
};

// Reads and validates a scenario; load sets are checked against the vehicle (on the deck, no
// overlap). Throws InvalidInput naming file, field and value.
Scenario loadScenario(const std::string& path, const SgvConfig& sgv);

class OccupancyMap;
// The start and every section's goal against the map: the SGV's body there must lie inside the
// map and on no occupied cell (OccupancyMap::bodyProblem). Throws InvalidInput naming the pose.
// Hosts call it once they have loaded the map (a 1x1 map or a start in a wall then fails at load,
// not as an ODE error or a timeout later).
void requireFreePoses(const Scenario& scenario, const OccupancyMap& map, const VehicleSpec& vehicle);

// worlds/<name>/scenario.yaml of this package, or a path given as is (contains '/' or '.yaml').
std::string scenarioPath(const std::string& world_or_path);

}  // namespace edwa
