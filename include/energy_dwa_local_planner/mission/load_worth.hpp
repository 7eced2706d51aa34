// Load-worth cases (issue 12, item 3): what knowing the load (mass and CoM) is worth to the
// energy-aware planner. The cases are built in code from the shipped worlds, so no world file is
// edited by hand:
//  - mirrorScenario: a world mirrored about its map's horizontal centre line (a left turn becomes
//    a right turn), the map written as a new map_server file pair;
//  - blockSide: an unexpected obstacle's one side closed to the map's edge, so a vehicle must pass
//    it on the other (the forced halves of a left-or-right choice);
//  - the load sets: stacked containers on one side, a heavy box, a centred box of any mass, a
//    high stack against the same mass laid flat;
//  - passSide: on which side of an obstacle a driven or planned path went.
// Physics is not here: the cases run through MissionRunner (simulator, planner, estimator) and
// EnergyFloor (the core's models), unchanged.
#pragma once

#include <string>
#include <vector>

#include "energy_dwa_local_planner/dynamics/box_load.hpp"
#include "energy_dwa_local_planner/sgv_config.hpp"
#include "energy_dwa_local_planner/map/scenario.hpp"

namespace edwa {

enum class Side { kNone, kLeft, kRight };
const char* toString(Side s);

// The scenario mirrored about the horizontal line through its map's centre (y' = 2 y_c − y, yaw'
// = −yaw): start, goals, waypoints, obstacles, and every load's y (y' = −y, in the body frame).
// The vehicle itself is not mirrored (its own CoM_i stays where config/sgv.yaml puts it). The
// mirrored map is written to `map_dir`/map.{png,yaml} (created if missing) and the result's
// map_path points there; name gets "_mirrored".
Scenario mirrorScenario(const Scenario& scenario, const std::string& map_dir);

// Adds a box obstacle that closes `closed` side of obstacle `index` (left = +y of a route heading
// +x past it, i.e. towards larger y; the route must run along x there), from the obstacle's edge
// to the map's edge, as long as the obstacle along x. A vehicle must then pass on the other side.
Scenario blockSide(const Scenario& scenario, std::size_t index, Side closed, double map_y0_m, double map_y1_m);

// The scenario with every section's load set replaced by `loads`; name gets `name_suffix`.
Scenario withLoads(const Scenario& scenario, const std::vector<BoxLoad>& loads, const std::string& name_suffix);

// Load sets (body frame, x forward from P, y to the left).
// `count` table5_container stacked at (x, y), the lowest on the deck.
std::vector<BoxLoad> stackedContainers(const SgvConfig& sgv, int count, double x_m, double y_m);
// `count` table5_container laid on the deck in a grid of `columns` along x (0.30 m pitch) by rows
// along y (0.21 m pitch), the grid centred at (x, y): the same mass as a stack, low.
std::vector<BoxLoad> flatContainers(const SgvConfig& sgv, int count, int columns, double x_m, double y_m);
// One box of `mass_kg` (default 0.60 × 0.50 × 0.20 m) on the deck at (x, y); empty for mass 0.
std::vector<BoxLoad> massBox(double mass_kg, double x_m, double y_m, double length_m = 0.60, double width_m = 0.50,
                             double height_m = 0.20);

// The side of (obstacle_x, obstacle_y) on which a path went, for a route heading +x (left = the
// path's y above the obstacle's) where the path's x comes closest to the obstacle's; kNone when
// the path never gets within `reach_m` of that x.
Side passSide(const std::vector<double>& xs, const std::vector<double>& ys, double obstacle_x_m, double obstacle_y_m,
              double reach_m = 0.5);

}  // namespace edwa
