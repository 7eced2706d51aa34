// MissionRunner: drives a scenario section by section on the simulator with the planner core and
// the load estimator, headless and deterministic (issue 7). At each station it sets the section's
// loads, estimates them from the first motion, plans at the controller frequency (20 Hz) and
// steps the physics at 1 kHz. One variant per run: the general DWA (δ = 0), or the energy-aware
// DWA with the estimated, the nominal (unloaded) or the true (oracle) load, with either torque
// predictor.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "energy_dwa_local_planner/dynamics/load_composition.hpp"
#include "energy_dwa_local_planner/energy/energy_breakdown.hpp"
#include "energy_dwa_local_planner/estimation/estimation_session.hpp"
#include "energy_dwa_local_planner/estimation/least_squares_estimator.hpp"
#include "energy_dwa_local_planner/planning/cycle_profile.hpp"
#include "energy_dwa_local_planner/planning/local_grid.hpp"
#include "energy_dwa_local_planner/planning/planner_params.hpp"
#include "energy_dwa_local_planner/sgv_config.hpp"
#include "energy_dwa_local_planner/map/scenario.hpp"
#include "energy_dwa_local_planner/sim/sim_params.hpp"
#include "energy_dwa_local_planner/sim/speed_peaks.hpp"

namespace edwa {

enum class LoadKnowledge { kNominal, kEstimated, kOracle };
const char* toString(LoadKnowledge k);

struct MissionVariant {
  std::string name;                // E0, E, E-nominal, E-oracle, ...
  double energy_scale = 0.0;       // δ of eq. 9
  EnergyPredictor predictor = EnergyPredictor::kPhysics;
  LoadKnowledge load = LoadKnowledge::kEstimated;
  // When set, δ is energy_scale × (unloaded mass / assumed load's mass) whenever the planner's load
  // is set (the oracle's at the station, the estimate when it arrives): the energy term then weighs
  // against the other critics as it does unloaded, and the load changes only the shape of the
  // energies (speed profile, turns), not their scale. load_worth's E-norm and E-oracle-norm.
  bool energy_scale_per_mass = false;
};

struct SectionResult {
  std::string name, from, to;
  double total_mass_kg = 0;
  double load_com_x_m = 0, load_com_y_m = 0;     // CoM_l of the loads
  double real_com_x_m = 0, real_com_y_m = 0;     // CoM_g
  double est_mass_kg = 0, est_com_x_m = 0, est_com_y_m = 0;
  std::string est_quality = "none";
  double est_time_s = 0;                         // motion time until the estimate
  double time_s = 0, distance_m = 0, energy_j = 0;
  double energy_right_j = 0, energy_left_j = 0;
  EnergyBreakdown breakdown;                     // where energy_j went (the simulator's, over the section)
  double dod_end = 0;                            // battery depth of discharge at the section's end
  SpeedPeaks peaks;                              // max |v|, |ω| over the section: ground truth, odometry, commands
  int collisions = 0;
  bool success = false;
  std::string reason;                            // why it failed ('' on success)
  double route_length_m = 0;                     // the waypoints' polyline
};

struct TraceSample {
  float t, x, y, v, w, p_right, p_left;
  int section;
};

struct MissionResult {
  MissionVariant variant;
  std::uint64_t seed = 0;
  std::vector<SectionResult> sections;
  std::vector<TraceSample> trace;  // 10 Hz
  double wall_s = 0;
  std::size_t planner_cycles = 0;        // planning cycles timed (computeVelocity only)
  double planner_cycle_median_ms = 0;
  double planner_cycle_p99_ms = 0;
  double planner_cycle_max_ms = 0;
  // The local grid's update and the planner's stages (DwaPlanner::stageNames()) over all cycles.
  std::vector<CycleProfile::Stage> planner_stages;
  double totalEnergyJ() const;
  double totalTimeS() const;
  double totalDistanceM() const;
  int totalCollisions() const;
  int failedSections() const;
};

class DwaPlanner;
class LocalGrid;
class SgvSimulator;
struct PlanningResult;

// What a cycle observer sees after each planning cycle (for debugging tools; not on the hot path
// unless set).
struct CycleView {
  const Section& section;
  double section_time_s;
  const SgvSimulator& sim;
  const DwaPlanner& planner;
  const LocalGrid& grid;
  const PlanningResult& result;
};

struct MissionOptions {
  double controller_frequency_hz = 20.0;
  NoiseType noise = NoiseType::kType1;
  double section_timeout_factor = 4.0;   // timeout = factor × route length / 0.5 m/s + 20 s
  double via_handover_m = 1.5;           // a leg ending on a via point gives way to the next this close
  LocalGridParams grid;
  LeastSquaresParams estimator;
  SessionParams session;
  std::function<void(const CycleView&)> cycle_observer;  // called after every planning cycle when set
};

class MissionRunner {
 public:
  MissionRunner(const SgvConfig& sgv, const SimParams& sim, const PlannerParams& planner, const Scenario& scenario,
                const MissionOptions& options);
  // Runs every section; a failed section is reported with its reason and the next one starts at
  // its station. Progress lines go to `progress` when set.
  MissionResult run(const MissionVariant& variant, std::uint64_t seed,
                    const std::function<void(const std::string&)>& progress = {}) const;
  // Why the motors cannot carry this load ('' when they can): cruising at max_vel_x or
  // accelerating at acc_lim_x would need more than the motors' torque limit (a section with such
  // a load is reported failed). load_worth finds the mass limit with it.
  std::string overloadReason(const LoadedVehicle& loaded) const;

 private:
  SgvConfig sgv_;
  SimParams sim_;
  PlannerParams planner_;
  Scenario scenario_;
  MissionOptions options_;
};

}  // namespace edwa
