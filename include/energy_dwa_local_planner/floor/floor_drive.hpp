// FloorDriver: drives a section's floor trajectory (or its least-time one) in the ODE simulator
// (issue 12, item 2), to measure how much of the model's floor the simulator lets a vehicle reach.
//
// The floor is a floor of the core's model (eq. 6 + resistance + dc_motor). The simulator has
// what the model leaves out: the wheels' spin inertia, the contacts' compliance, the velocity
// controller's tracking (adaptive sliding mode, which starts each section from the unloaded
// vehicle's parameters), its traction control and its reference shaping, the sensors' noise. So
// the section is set up as MissionRunner sets it up for the planners (the simulator built from
// config/sgv.yaml, config/sim.yaml and the scenario's map and obstacles; reset at the section's
// start, the section's obstacles and loads, noise type 1, seed 1), and the trajectory is
// followed by TrackingController at the planners' 20 Hz: the profile's (v, ω) fed forward and
// the pose error fed back, from the ground-truth pose (as the planners get it). The section ends
// at the first control cycle after the profile's end with the vehicle stopped (the planner's
// trans_stopped_vel, theta_stopped_vel) within the goal tolerance, or within 1 cm of the
// trajectory's end; or settle_timeout_s after the profile's end, whichever comes first.
//
// Energy, time and the breakdown are the simulator's (SgvSimulator::power, energyBreakdown):
// nothing here computes a power or a force.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "energy_dwa_local_planner/common/noise_type.hpp"
#include "energy_dwa_local_planner/energy/energy_breakdown.hpp"
#include "energy_dwa_local_planner/floor/energy_floor.hpp"
#include "energy_dwa_local_planner/floor/tracking_controller.hpp"
#include "energy_dwa_local_planner/planning/planner_params.hpp"
#include "energy_dwa_local_planner/sgv_config.hpp"
#include "energy_dwa_local_planner/map/occupancy_map.hpp"
#include "energy_dwa_local_planner/map/scenario.hpp"
#include "energy_dwa_local_planner/sim/sim_params.hpp"

namespace edwa {

class SgvSimulator;

struct FloorDriveOptions {
  double controller_frequency_hz = 20.0;  // the planners' rate (MissionOptions)
  TrackingGains gains;
  double settle_timeout_s = 5.0;          // the longest the run may go on after the profile's end
  double end_offset_m = 0.01;             // stopped this close to the trajectory's end ends the run
  NoiseType noise = NoiseType::kType1;    // as mission_bench (MissionOptions::noise)
  std::uint64_t seed = 1;
  void validate() const;
};

struct FloorDrive {
  bool ok = false;                  // the run completed (no divergence, no collision)
  std::string reason;               // why not, or what was off ('' when nothing)
  double model_energy_j = 0.0;      // the profile's energy under the core's model
  double model_time_s = 0.0;
  double energy_j = 0.0;            // measured by the simulator over the run
  double time_s = 0.0;
  double distance_m = 0.0;          // driven by P (ground truth)
  double settle_s = 0.0;            // time past the profile's end
  EnergyBreakdown breakdown;        // the simulator's, over the run
  double lateral_max_m = 0.0;       // P's distance from the path, max and RMS over the run (every 10 ms)
  double lateral_rms_m = 0.0;
  double along_max_m = 0.0;         // |e_x| against the reference in time, max
  double heading_max_rad = 0.0;     // |e_θ| against the reference in time, max
  double end_offset_m = 0.0;        // P from the trajectory's end, at the end
  double goal_distance_m = 0.0;     // P from the section's goal, at the end
  double goal_yaw_error_rad = 0.0;  // |yaw − goal yaw|, at the end
  bool within_goal_tolerance = false;
  int collisions = 0;
  double wall_s = 0.0;
  double ratio() const { return model_energy_j > 0.0 ? energy_j / model_energy_j : 0.0; }
};

class FloorDriver {
 public:
  // The map is the scenario's (map_path) unless given. Validates everything (InvalidInput).
  FloorDriver(const SgvConfig& sgv, const SimParams& sim, const PlannerParams& planner, const Scenario& scenario,
              const FloorDriveOptions& options, std::shared_ptr<const OccupancyMap> map = nullptr);
  ~FloorDriver();
  FloorDriver(const FloorDriver&) = delete;
  FloorDriver& operator=(const FloorDriver&) = delete;

  // Drives `profile` (a feasible floor profile of section `section`, from that section's start).
  FloorDrive drive(std::size_t section, const FloorProfile& profile);

  const FloorDriveOptions& options() const { return options_; }

 private:
  SgvConfig sgv_;
  PlannerParams planner_;
  Scenario scenario_;
  FloorDriveOptions options_;
  std::unique_ptr<SgvSimulator> sim_;
};

}  // namespace edwa
