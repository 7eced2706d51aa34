// EnergyFloor: per section of a world, the least energy the route allows the SGV with its true
// load, and the least time (issue 12, item 2).
//
// How it is solved. (1) A path search (searchLattice: hybrid A* over x, y, yaw, curvature and the
// route gates passed) through the known map plus the section's unexpected obstacles, with the
// planner's footprint (the body of config/sgv.yaml plus footprint_padding), from the section's
// start pose to within xy_goal_tolerance of its goal with the yaw within yaw_goal_tolerance. Its
// cost is an estimate: the steady-state energy per metre at the speed each curvature allows
// (max_vel_x, or max_vel_theta/|κ| in tight curves), from the core's inverse dynamics and power
// model, plus the energy of turns on the spot and of stopping for them. (2) Along the path found,
// the speed profile of least energy by dynamic programming over (path sample, speed)
// (SpeedProfiler): the true composed load (mass, CoM, inertia of eqs 1-5), eq. 6 with rolling
// resistance from the static wheel and caster loads and drivetrain friction
// (KineticModel::inverse), the dc_motor power model with idle power, copper loss and no
// regeneration (PowerModel), and the planner's limits (max_vel_x, max_vel_theta, acc_lim_x,
// acc_lim_theta; min_vel_x 0: no reversing) and the motors' torque limit. The profile is free to
// coast or brake gently into a stop: with no regeneration, braking wastes the kinetic energy,
// except the part a motor's negative power would have returned to cover its own idle draw. The
// same search with time as its cost, and the time-optimal profile, give the least time. Each of
// the two paths gets both profiles; the floor is the least energy of the two paths, the least
// time the shorter time.
//
// What it leaves out (so what a planner in the simulator cannot reach and the floor can): the
// lidar's late view of unexpected obstacles (the floor knows them from the start), the velocity
// controller's tracking error and the wheels' spin inertia and contact compliance in ODE, the
// planner's sampling and horizon, and its stop at a station as a control loop (the floor stops
// exactly, at rest, with v = 0). Route: by default the path must pass every waypoint of the
// section's global path within gate_radius_m in order (the same aisles as the planners' route,
// which is what a local planner can change; for the lab's loops it also keeps the figure of
// eight); `free` passes only the via points. Not a strict lower bound: the path search is
// optimal only for its lattice, the path and the speed profile are optimised one after the
// other (not jointly), and the speed profile is optimal only for its grid; each found floor is
// the energy of a feasible trajectory of the model, so the true minimum of the model is at most
// that, and lower by about what refining the grids still gains (energy_floor --convergence).
#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "energy_dwa_local_planner/dynamics/load_composition.hpp"
#include "energy_dwa_local_planner/floor/floor_map.hpp"
#include "energy_dwa_local_planner/floor/lattice_search.hpp"
#include "energy_dwa_local_planner/floor/speed_profile.hpp"
#include "energy_dwa_local_planner/planning/planner_params.hpp"
#include "energy_dwa_local_planner/sgv_config.hpp"
#include "energy_dwa_local_planner/map/occupancy_map.hpp"
#include "energy_dwa_local_planner/map/scenario.hpp"

namespace edwa {

enum class RouteConstraint { kWaypoints, kFree };
RouteConstraint parseRouteConstraint(const std::string& text, const std::string& field);
const char* toString(RouteConstraint r);

struct FloorOptions {
  RouteConstraint route = RouteConstraint::kWaypoints;
  double gate_radius_m = 1.5;             // as mission_bench's via handover (MissionOptions::via_handover_m)
  LatticeParams lattice;
  ProfileParams profile;
  double drive_step_m = 0.05;             // profile samples on drives; on turns drive_step × max_vel_theta / max_vel_x
  double footprint_max_overshoot_m = 0.02;  // circle cover of the padded body (the planner's: 0.09)
  int cost_table_size = 241;              // curvatures tabulated for the search's cost per metre

  void validate() const;
};

// One path with one speed profile.
struct FloorProfile {
  bool ok = false;
  std::string reason;
  std::string path_from;                  // "energy search", "time search" or "given"
  ProfileObjective objective = ProfileObjective::kEnergy;
  std::vector<PathPiece> pieces;
  std::vector<PathSample> samples;
  SpeedProfile profile;
  double energy_j = 0.0;
  double time_s = 0.0;
  double length_m = 0.0;                  // driven
  double turned_on_spot_rad = 0.0;
  int stops = 0;                          // stops on the way (not counting the start and the end)
  double max_speed_mps = 0.0;
};

struct SectionFloor {
  std::string name, from, to;
  Pose2D start, goal;
  LoadedVehicle load;
  std::size_t gates = 0;
  double cruise_j_per_m = 0.0;            // steady and straight at max_vel_x
  bool ok = false;
  std::string reason;
  FloorProfile floor;                     // the least energy
  FloorProfile least_time;                // the least time
  LatticeResult energy_search, time_search;
  double wall_s = 0.0;
};

class EnergyFloor {
 public:
  // The map is the scenario's (map_path) unless given. Validates everything (InvalidInput).
  EnergyFloor(const SgvConfig& sgv, const PlannerParams& planner, const Scenario& scenario, const FloorOptions& options,
              std::shared_ptr<const OccupancyMap> map = nullptr);

  SectionFloor solve(std::size_t section, const std::function<void(const std::string&)>& progress = {}) const;
  // The best profile along a given path of the section (from its start, with its load).
  FloorProfile profile(std::size_t section, const std::vector<PathPiece>& pieces, ProfileObjective objective) const;

  // Building blocks, for tests and tools.
  SpeedProfiler profiler(std::size_t section) const;
  FloorMap floorMap(std::size_t section) const;
  std::vector<RouteGate> gates(std::size_t section) const;
  SearchCost searchCost(const SpeedProfiler& profiler, ProfileObjective objective) const;

  const Scenario& scenario() const { return scenario_; }
  const FloorOptions& options() const { return options_; }
  const MotionLimits& limits() const { return limits_; }
  const PlannerParams& planner() const { return planner_; }
  const VehicleSpec& vehicle() const { return vehicle_; }
  const SgvConfig& sgv() const { return sgv_; }

 private:
  FloorProfile profileWith(const SpeedProfiler& prof, const Pose2D& start, const std::vector<PathPiece>& pieces,
                           ProfileObjective objective, const std::string& path_from) const;
  SgvConfig sgv_;
  PlannerParams planner_;
  Scenario scenario_;
  FloorOptions options_;
  std::shared_ptr<const OccupancyMap> map_;
  VehicleSpec vehicle_;
  MotionLimits limits_;
};

}  // namespace edwa
