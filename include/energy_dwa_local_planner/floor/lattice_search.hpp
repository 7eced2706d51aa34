// searchLattice: the energy floor's path search (issue 12), a hybrid A* over the SGV's pose.
//
// State: the pose of P (continuous x, y, yaw, binned to xy_resolution_m × yaw_resolution_rad
// for duplicate detection, as hybrid A* does), the path curvature κ (one of 2·curvature_levels+1
// levels curvature_step_per_m apart) and how many route gates have been passed. Successors:
//  - drives of primitive_length_m whose curvature goes linearly from the current level to the
//    same or a neighbouring one (clothoid arcs: the yaw rate ω = κ v then needs only a finite
//    ω̇ = κ' v² + κ v̇, which the speed profile keeps within acc_lim_theta); the tightest level
//    may exceed max_vel_theta / max_vel_x, and the speed profile then slows the SGV down for it;
//  - from a straight (κ = 0), turns on the spot by turn_bins yaw bins either way, which stop the
//    SGV first (the cost model's stop term) unless it already stands.
// Every pose checked every sample_step_m (turns every turn_check_step_rad) with the footprint
// against the FloorMap. Goal: all gates passed and P within xy tolerance of the goal; a yaw
// beyond the yaw tolerance is closed by a last turn on the spot (SGVs stop at the goal anyway).
// Cost: the SearchCost's estimate (steady-state energy or time per metre at the speed the
// curvature allows, what changing the curvature costs beyond that, turns and stops); heuristic: the RouteHeuristic's distance times the
// cost model's least cost per metre. The search is optimal for its lattice up to the duplicate
// detection (a pose bin keeps the first state that reaches it) and the heuristic's grid.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "energy_dwa_local_planner/common/pose2d.hpp"
#include "energy_dwa_local_planner/floor/floor_map.hpp"
#include "energy_dwa_local_planner/floor/floor_path.hpp"

namespace edwa {

struct LatticeParams {
  double xy_resolution_m = 0.1;
  double yaw_resolution_rad = M_PI / 36.0;  // 5°
  double primitive_length_m = 0.4;
  double curvature_step_per_m = 0.625;      // max_vel_theta / max_vel_x / 2 for the default limits
  int curvature_levels = 4;                 // κ up to 2.5 1/m (0.4 m radius, at ≤ 0.4 m/s)
  double sample_step_m = 0.05;              // collision checks and cost sums along a drive
  double turn_check_step_rad = 0.05;        // collision checks along a turn on the spot
  std::vector<int> turn_bins = {9, 18, 27, 36};  // turns on the spot: 45°, 90°, 135°, 180° (either way)
  double heuristic_resolution_m = 0.1;
  // The heuristic's factor on the RouteHeuristic's grid distance. The 16-connected grid's distance
  // is up to 2.75 % above the Euclidean one between the grid's directions, so 1 / 1.0275 makes the
  // heuristic a lower bound and the search optimal for its lattice on paths at any angle; but it
  // expands 20-50 times as many states (obstacle world: 1 300 → 31 000) for 0.1 J less. 1 (the
  // default) can cost up to 2.75 % of a slanted stretch; the convergence study measures the whole.
  double heuristic_weight = 1.0;
  std::size_t max_expansions = 6000000;

  // Throws InvalidInput naming floor.lattice.<field>.
  void validate() const;
  // The same lattice with every resolution (cells, yaw bins, primitive and sample lengths,
  // curvature step) times `factor` (0.5: twice as fine), the curvature range and the turn angles
  // kept.
  LatticeParams scaled(double factor) const;
};

// What the search minimises: an estimate of the energy (J) or of the time (s) of a path.
struct SearchCost {
  std::string name;                  // "energy" or "time"
  double kappa_max_per_m = 0.0;      // per_m covers κ in [−κmax, κmax] evenly
  std::vector<double> per_m;         // cost per metre of steady driving at κ (+inf: not drivable)
  std::vector<double> turn_rad;      // turns on the spot tabulated (increasing, from 0) ...
  std::vector<double> turn_left, turn_right;  // ... and their cost either way
  double stop = 0.0;                 // stopping from cruise and starting again
  double lower_per_m = 0.0;          // ≤ per_m everywhere: the heuristic's factor
  // What a change of curvature costs beyond steady driving, from the steady state at each end:
  // energy: the rise of the kinetic energy ½ uᵀ M u (spinning up the yaw rate, or speeding up
  // again after a curve tight enough to slow for), which no regeneration gives back when it
  // falls; time: the time lost slowing from one steady speed to the other at acc_lim_x,
  // (Δv)² / (2 a v_faster). steady[] holds that kinetic energy (J) or speed (m/s) per κ.
  enum class Change { kKineticEnergyRise, kSpeedChange };
  Change change = Change::kKineticEnergyRise;
  std::vector<double> steady;
  double acc_lim_x_mps2 = 1.0;

  double perMetre(double kappa_per_m) const;
  double curvatureChange(double kappa0_per_m, double kappa1_per_m) const;
  double turn(double turn_rad) const;  // linear between the tabulated turns; +inf beyond them
};

struct LatticeResult {
  bool found = false;
  std::string reason;               // why not, when not found
  std::vector<PathPiece> pieces;    // from the start pose
  double cost = 0.0;                // the SearchCost of the path
  std::size_t expansions = 0;
  std::size_t states = 0;           // distinct states reached
  double wall_s = 0.0;
};

struct LatticeProblem {
  Pose2D start;
  Pose2D goal;
  double xy_goal_tolerance_m = 0.1;
  double yaw_goal_tolerance_rad = 0.1;
  std::vector<RouteGate> gates;     // passed in order before the goal counts
};

LatticeResult searchLattice(const FloorMap& map, const RouteHeuristic& heuristic, const LatticeProblem& problem,
                            const SearchCost& cost, const LatticeParams& params,
                            const std::function<void(const std::string&)>& progress = {});

}  // namespace edwa
