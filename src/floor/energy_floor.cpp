#include "energy_dwa_local_planner/floor/energy_floor.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/dynamics/resistance.hpp"

namespace edwa {

RouteConstraint parseRouteConstraint(const std::string& text, const std::string& field) {
  if (text == "waypoints") return RouteConstraint::kWaypoints;
  if (text == "free") return RouteConstraint::kFree;
  throw InvalidInput(field, "'" + text + "'", "'waypoints' or 'free'");
}

const char* toString(RouteConstraint r) { return r == RouteConstraint::kWaypoints ? "waypoints" : "free"; }

void FloorOptions::validate() const {
  requirePositive(gate_radius_m, "floor.gate_radius_m");
  lattice.validate();
  profile.validate();
  requireInRange(drive_step_m, 1e-3, 1.0, "floor.drive_step_m");
  requirePositive(footprint_max_overshoot_m, "floor.footprint_max_overshoot_m");
  if (cost_table_size < 3 || cost_table_size > 100000)
    throw InvalidInput("floor.cost_table_size", std::to_string(cost_table_size), "an integer in [3, 100000]");
}

EnergyFloor::EnergyFloor(const SgvConfig& sgv, const PlannerParams& planner, const Scenario& scenario,
                         const FloorOptions& options, std::shared_ptr<const OccupancyMap> map)
    : sgv_(sgv), planner_(planner), scenario_(scenario), options_(options), map_(std::move(map)) {
  planner_.validate();
  options_.validate();
  if (planner_.min_vel_x < 0.0)
    throw InvalidInput("min_vel_x", formatNumber(planner_.min_vel_x), ">= 0 (the floor drives forward only)");
  vehicle_ = sgv_.vehicle(scenario_.vehicle);
  limits_ = MotionLimits::from(planner_, sgv_.motor);
  limits_.validate();
  if (!map_) map_ = std::make_shared<const OccupancyMap>(OccupancyMap::load(scenario_.map_path));
  if (scenario_.sections.empty()) throw InvalidInput("scenario " + scenario_.name + ".sections", "empty", "at least one section");
}

SpeedProfiler EnergyFloor::profiler(std::size_t k) const {
  const LoadedVehicle lv = composeLoads(vehicle_, scenario_.sections.at(k).loads);
  const KineticModel model(lv.inertial, vehicle_.drive, Resistance::fromStaticLoads(sgv_.resistance, vehicle_, lv.inertial));
  return SpeedProfiler(model, PowerModel(sgv_.power_model, sgv_.motor), limits_, options_.profile);
}

FloorMap EnergyFloor::floorMap(std::size_t k) const {
  return FloorMap(*map_, scenario_.obstacles, scenario_.sections.at(k).name,
                  Footprint::fromVehicle(vehicle_, planner_.footprint_padding, options_.footprint_max_overshoot_m));
}

std::vector<RouteGate> EnergyFloor::gates(std::size_t k) const {
  const Section& s = scenario_.sections.at(k);
  std::vector<RouteGate> out;
  const auto gate = [&](std::size_t i, const std::string& what) {
    const PlanarWaypoint& w = s.waypoints[i];
    out.push_back({w.x_m, w.y_m, options_.gate_radius_m,
                   what + " " + std::to_string(i + 1) + " (" + formatNumber(w.x_m) + ", " + formatNumber(w.y_m) + ") of section " + s.name});
  };
  if (options_.route == RouteConstraint::kWaypoints) {
    for (std::size_t i = 0; i + 1 < s.waypoints.size(); ++i) gate(i, "waypoint");  // the last is the goal
  } else {
    for (std::size_t i : s.via) gate(i, "via point, waypoint");
  }
  return out;
}

namespace {
// The samples of a turn on the spot from rest to rest, or of two straights with a stop between.
std::vector<PathSample> turnSamples(double turn_rad, double turn_step) {
  return samplePath({}, {PathPiece::turn(turn_rad)}, 1.0, turn_step);
}
std::vector<PathSample> straightSamples(double length_m, double step, bool stop_halfway) {
  std::vector<PathSample> s = samplePath({}, {PathPiece::drive(0.5 * length_m, 0.0, 0.0)}, step, 1.0);
  PathSample stop = s.back();
  if (stop_halfway) stop.dq = 0.0, s.push_back(stop);
  const std::vector<PathSample> rest = samplePath({stop.x_m, stop.y_m, stop.yaw_rad}, {PathPiece::drive(0.5 * length_m, 0.0, 0.0)}, step, 1.0);
  s.insert(s.end(), rest.begin() + 1, rest.end());
  return s;
}
}  // namespace

SearchCost EnergyFloor::searchCost(const SpeedProfiler& prof, ProfileObjective objective) const {
  const LatticeParams& lp = options_.lattice;
  SearchCost c;
  c.name = toString(objective);
  c.kappa_max_per_m = lp.curvature_levels * lp.curvature_step_per_m;
  c.per_m.resize(static_cast<std::size_t>(options_.cost_table_size));
  c.steady.resize(c.per_m.size());
  c.change = objective == ProfileObjective::kEnergy ? SearchCost::Change::kKineticEnergyRise : SearchCost::Change::kSpeedChange;
  c.acc_lim_x_mps2 = limits_.acc_lim_x_mps2;
  c.lower_per_m = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < c.per_m.size(); ++i) {
    const double kappa = -c.kappa_max_per_m + 2.0 * c.kappa_max_per_m * i / (c.per_m.size() - 1);
    const double v = limits_.driveSpeedLimit(kappa);
    const double per_m = objective == ProfileObjective::kEnergy ? prof.steadyPowerW({v, kappa * v}) / v : 1.0 / v;
    c.per_m[i] = per_m;
    c.steady[i] = objective == ProfileObjective::kEnergy ? prof.model().kineticEnergy({v, kappa * v}) : v;
    c.lower_per_m = std::min(c.lower_per_m, per_m);
  }
  if (!std::isfinite(c.lower_per_m))
    throw InvalidInput("floor: steady driving", "beyond the torque limit at every curvature",
                       "a load the motors can carry at max_vel_x (" + formatNumber(limits_.max_vel_x_mps) + " m/s)");
  const int n_yaw = static_cast<int>(std::lround(2.0 * M_PI / lp.yaw_resolution_rad));
  const double bin = 2.0 * M_PI / n_yaw;
  const double turn_step = options_.drive_step_m * limits_.max_vel_theta_rps / limits_.max_vel_x_mps;
  const auto measure = [&](const SpeedProfile& p) {
    return !p.feasible ? std::numeric_limits<double>::infinity()
                       : (objective == ProfileObjective::kEnergy ? p.energyJ() : p.timeS());
  };
  // Turns on the spot of the lattice's angles exactly, and enough others (every ~15° and finer
  // towards 0) to interpolate the last turn onto the goal's yaw.
  std::vector<int> bins = lp.turn_bins;
  for (double deg : {1.0, 2.0, 4.0, 7.0, 11.0, 15.0, 22.5, 30.0, 45.0, 60.0, 75.0, 90.0, 105.0, 120.0, 135.0, 150.0, 165.0, 180.0})
    bins.push_back(std::max(1, static_cast<int>(std::lround(deg * M_PI / 180.0 / bin))));
  std::sort(bins.begin(), bins.end());
  bins.erase(std::unique(bins.begin(), bins.end()), bins.end());
  c.turn_rad.assign(1, 0.0), c.turn_left.assign(1, 0.0), c.turn_right.assign(1, 0.0);
  for (int k : bins) {
    if (k > n_yaw / 2) continue;
    c.turn_rad.push_back(k * bin);
    c.turn_left.push_back(measure(prof.solve(turnSamples(k * bin, turn_step), objective)));
    c.turn_right.push_back(measure(prof.solve(turnSamples(-k * bin, turn_step), objective)));
  }
  const double L = 8.0;
  c.stop = std::max(0.0, measure(prof.solve(straightSamples(L, options_.drive_step_m, true), objective)) -
                             measure(prof.solve(straightSamples(L, options_.drive_step_m, false), objective)));
  return c;
}

FloorProfile EnergyFloor::profileWith(const SpeedProfiler& prof, const Pose2D& start, const std::vector<PathPiece>& pieces,
                                      ProfileObjective objective, const std::string& path_from) const {
  FloorProfile out;
  out.path_from = path_from;
  out.objective = objective;
  out.pieces = pieces;
  const double turn_step = options_.drive_step_m * limits_.max_vel_theta_rps / limits_.max_vel_x_mps;
  out.samples = samplePath(start, pieces, options_.drive_step_m, turn_step);
  out.profile = prof.solve(out.samples, objective);
  out.ok = out.profile.feasible;
  out.reason = out.profile.reason;
  out.energy_j = out.profile.energyJ();
  out.time_s = out.profile.timeS();
  out.length_m = drivenLengthM(pieces);
  out.turned_on_spot_rad = turnedOnSpotRad(pieces);
  for (std::size_t i = 1; i + 1 < out.samples.size(); ++i) out.stops += out.samples[i].dq <= 0.0;
  for (std::size_t i = 0; i < out.samples.size() && out.ok; ++i)
    out.max_speed_mps = std::max(out.max_speed_mps, out.samples[i].drive_v * out.profile.qdot[i]);
  return out;
}

FloorProfile EnergyFloor::profile(std::size_t k, const std::vector<PathPiece>& pieces, ProfileObjective objective) const {
  return profileWith(profiler(k), scenario_.sectionStart(k), pieces, objective, "given");
}

SectionFloor EnergyFloor::solve(std::size_t k, const std::function<void(const std::string&)>& progress) const {
  const auto wall0 = std::chrono::steady_clock::now();
  const Section& s = scenario_.sections.at(k);
  SectionFloor out;
  out.name = s.name, out.from = s.from, out.to = s.to;
  out.start = scenario_.sectionStart(k);
  out.goal = s.goal;
  out.load = composeLoads(vehicle_, s.loads);
  const SpeedProfiler prof = profiler(k);
  out.cruise_j_per_m = prof.steadyPowerW({limits_.max_vel_x_mps, 0.0}) / limits_.max_vel_x_mps;
  const FloorMap map = floorMap(k);
  const std::vector<RouteGate> g = gates(k);
  out.gates = g.size();
  const RouteHeuristic heuristic(map, options_.lattice.heuristic_resolution_m, g, s.goal, planner_.xy_goal_tolerance);
  LatticeProblem problem{out.start, s.goal, planner_.xy_goal_tolerance, planner_.yaw_goal_tolerance, g};

  const auto say = [&](const std::string& line) {
    if (progress) progress(line);
  };
  const SearchCost energy_cost = searchCost(prof, ProfileObjective::kEnergy);
  const SearchCost time_cost = searchCost(prof, ProfileObjective::kTime);
  out.energy_search = searchLattice(map, heuristic, problem, energy_cost, options_.lattice, say);
  char line[256];
  std::snprintf(line, sizeof line, "  %s: energy search %s, %zu expansions, %.1f s", s.name.c_str(),
                out.energy_search.found ? "found a path" : out.energy_search.reason.c_str(), out.energy_search.expansions,
                out.energy_search.wall_s);
  say(line);
  out.time_search = searchLattice(map, heuristic, problem, time_cost, options_.lattice, say);
  std::snprintf(line, sizeof line, "  %s: time search %s, %zu expansions, %.1f s", s.name.c_str(),
                out.time_search.found ? "found a path" : out.time_search.reason.c_str(), out.time_search.expansions,
                out.time_search.wall_s);
  say(line);

  // Both profiles on both paths: the floor is the least energy, the least time the shortest.
  std::vector<FloorProfile> energy_profiles, time_profiles;
  for (const LatticeResult* r : {&out.energy_search, &out.time_search}) {
    if (!r->found) continue;
    const std::string from = r == &out.energy_search ? "energy search" : "time search";
    energy_profiles.push_back(profileWith(prof, out.start, r->pieces, ProfileObjective::kEnergy, from));
    time_profiles.push_back(profileWith(prof, out.start, r->pieces, ProfileObjective::kTime, from));
  }
  const auto best = [](std::vector<FloorProfile>& v, double FloorProfile::*by) -> const FloorProfile* {
    const FloorProfile* b = nullptr;
    for (const FloorProfile& p : v)
      if (p.ok && (!b || p.*by < b->*by)) b = &p;
    return b;
  };
  const FloorProfile* fe = best(energy_profiles, &FloorProfile::energy_j);
  const FloorProfile* ft = best(time_profiles, &FloorProfile::time_s);
  if (fe) out.floor = *fe;
  if (ft) out.least_time = *ft;
  out.ok = fe && ft;
  if (!out.ok) {
    out.reason = !out.energy_search.found ? "energy search: " + out.energy_search.reason
                 : !out.time_search.found ? "time search: " + out.time_search.reason
                                          : "no admissible speed profile: " +
                                                (energy_profiles.empty() ? std::string() : energy_profiles.front().reason);
  }
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return out;
}

}  // namespace edwa
