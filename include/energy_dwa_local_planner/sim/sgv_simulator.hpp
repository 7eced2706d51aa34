// SgvSimulator: the ODE rigid-body SGV that stands in for the robot (DESIGN.md §5).
//
// Bodies: the chassis (Table 4's SGV with its load boxes fixed to it, as one rigid body whose
// mass properties are composed in 3-D), two driven wheels on hinge joints and four ball casters.
// Contacts carry friction and ODE's rolling friction (dContactRolling, bounded by ρ·N), so a
// wheel that carries more weight rolls harder and a high load shifts weight while accelerating.
// Motor torques (saturated at the limit) act on the hinges, minus drivetrain friction; a 50 Hz
// velocity controller (adaptive sliding mode or PI) turns (v, ω) commands into those torques.
// The map's occupied cells and the scenario's unexpected obstacles are static collision boxes.
//
// Stepping is fixed (1 ms) and deterministic: the same seed and inputs give bit-identical runs.
// Non-finite state is detected after every step and throws SimulationDiverged naming the body.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "energy_dwa_local_planner/common/pose2d.hpp"
#include "energy_dwa_local_planner/dynamics/body_motion.hpp"
#include "energy_dwa_local_planner/dynamics/load_composition.hpp"
#include "energy_dwa_local_planner/energy/battery.hpp"
#include "energy_dwa_local_planner/energy/energy_breakdown.hpp"
#include "energy_dwa_local_planner/energy/energy_meter.hpp"
#include "energy_dwa_local_planner/energy/power_model.hpp"
#include "energy_dwa_local_planner/sgv_config.hpp"
#include "energy_dwa_local_planner/sim/lidar.hpp"
#include "energy_dwa_local_planner/map/occupancy_map.hpp"
#include "energy_dwa_local_planner/map/scenario.hpp"
#include "energy_dwa_local_planner/sim/sim_params.hpp"
#include "energy_dwa_local_planner/sim/speed_peaks.hpp"
#include "energy_dwa_local_planner/sim/velocity_controller.hpp"

namespace edwa {

class SimulationDiverged : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct GroundTruth {
  Pose2D pose;             // base_link (P) in the world
  BodyVelocity velocity;   // of P, body frame
  WheelPair wheel_speed_rps;
  LoadedVehicle loaded;    // m_g, CoM_g, I_zg of the current load set (eqs 1-5)
  double pitch_rad = 0.0;
  double roll_rad = 0.0;
};

// What the encoders and motor drives report (with the configured noise).
struct WheelReadout {
  WheelPair position_rad;
  WheelPair velocity_rps;
  WheelPair effort_nm;  // applied motor torque
};

struct Odometry {
  Pose2D pose;  // integrated from the encoders since the last reset, in the odom frame
  BodyVelocity velocity;
};

struct PowerReadout {
  WheelPair power_w;
  WheelPair current_a;
  WheelPair energy_j;
  double total_energy_j = 0.0;
  double state_of_charge = 1.0;
  double depth_of_discharge = 0.0;
};

struct CollisionReadout {
  int events = 0;          // separate contact episodes with walls or obstacles
  bool in_contact = false;
  double first_time_s = -1.0;
  // The latest episode: when, with what and where.
  double last_time_s = -1.0;
  std::string last_with;
  double last_x_m = 0.0, last_y_m = 0.0;
};

// Where step() spends its time (sim_bench): steady-clock seconds per stage, summed over the steps
// taken while a profile is attached (SgvSimulator::setStepProfile). Costs two clock reads a stage.
struct StepProfile {
  enum Stage : int { kForces, kCollision, kSolver, kContacts, kController, kLidar, kStages };
  std::array<double, kStages> seconds{};
  std::uint64_t steps = 0;
  std::uint64_t scans = 0;
  static const char* name(int stage);  // "forces", "collision", ...
  double totalS() const;
};

class SgvSimulator {
 public:
  // `map` may be null (flat open ground). Throws InvalidInput for bad parameters.
  SgvSimulator(const SgvConfig& sgv, const SimParams& params, const VehicleSpec& vehicle,
               std::shared_ptr<const OccupancyMap> map, std::vector<Obstacle> obstacles);
  ~SgvSimulator();
  SgvSimulator(const SgvSimulator&) = delete;
  SgvSimulator& operator=(const SgvSimulator&) = delete;

  // --- inputs
  // Velocity command, stamped with the current time. Non-finite commands, and commands beyond
  // controller.max_speed_mps / max_turn_rate_rps, are ignored (false).
  bool commandVelocity(const BodyVelocity& command);
  // Open-loop wheel torques (bypass the controller) until the next velocity command.
  void commandTorques(const WheelPair& torque_nm);
  // Replaces the load set at the current pose (a station). Validates first: on InvalidInput
  // nothing changes. The vehicle keeps its pose and velocity; the controller restarts from the
  // unloaded vehicle's parameters (it is never told the load).
  void setLoads(const std::vector<BoxLoad>& loads);
  // Which unexpected obstacles are present (those listing `section`, and those listing none).
  void setSection(const std::string& section);
  // Vehicle at rest at `pose`; clock, energy, odometry, battery and collision counts restart.
  // Throws InvalidInput, before anything changes, when the body at `pose` would reach outside the
  // map or cover an occupied cell (OccupancyMap::bodyProblem; ODE failed much later on that).
  void reset(const Pose2D& pose);
  // Vehicle at rest at `pose` (carried there), everything else kept: a mission that gave up on a
  // section goes on from the next station.
  void placeAt(const Pose2D& pose);

  // --- stepping
  void step();                  // one physics step; throws SimulationDiverged
  void run(double duration_s);  // whole steps covering duration_s

  // --- outputs
  double time() const { return time_s_; }
  std::uint64_t stepCount() const { return steps_; }
  GroundTruth groundTruth() const;
  const WheelReadout& wheels() const { return wheels_; }
  const Odometry& odometry() const { return odometry_; }
  PowerReadout power() const;
  // Where the electrical energy since the last reset went: idle, copper, drivetrain friction,
  // wheel and caster rolling, braking, kinetic energy, the measured residual and the share spent
  // turning (definitions in energy/energy_breakdown.hpp). total_j = power().total_energy_j.
  EnergyBreakdown energyBreakdown() const;
  const CollisionReadout& collisions() const { return collisions_; }
  // max |v|, |ω| of the ground truth, the odometry and the commands since the last
  // resetSpeedPeaks() or reset().
  const SpeedPeaks& speedPeaks() const { return peaks_; }
  void resetSpeedPeaks() { peaks_ = {}; }
  const std::vector<BoxLoad>& loads() const { return loads_; }
  const LoadedVehicle& loadedVehicle() const { return loaded_; }
  WheelPair appliedTorque() const { return applied_torque_; }
  BodyVelocity reference() const { return reference_; }
  // Normal force on each driven wheel from the last step's contacts, N.
  WheelPair wheelNormalForce() const { return wheel_normal_n_; }
  bool lidarEnabled() const { return lidar_ != nullptr; }
  // The latest scan (taken at the lidar's rate) and a counter that grows with every new scan.
  const LaserScanData& scan() const { return scan_; }
  std::uint64_t scanSequence() const { return scan_sequence_; }
  const SimParams& params() const { return params_; }
  const VehicleSpec& vehicle() const { return vehicle_; }
  const OccupancyMap* map() const { return map_.get(); }
  const std::string& section() const { return section_; }
  const char* controllerName() const { return controller_->name(); }
  // Ignored (non-finite) commands so far, for throttled warnings.
  std::uint64_t ignoredCommands() const { return ignored_commands_; }
  // Times every later step() by stage into `profile` (not owned; null: stop timing).
  void setStepProfile(StepProfile* profile) { profile_ = profile; }
  // The vehicle's contacts found through the grid over the world's boxes (true, the default) or
  // by ODE's dSpaceCollide2 over every one of them: the same contacts in the same order (tested
  // bit for bit), the grid cheaper. For that test and sim_bench.
  void setIndexedBroadPhase(bool indexed) { indexed_broad_phase_ = indexed; }

 struct Ode;  // ODE handles, defined in the .cpp so no ODE header leaks into users

 private:
  void restart(const Pose2D& pose);  // reset() without the check of the pose
  void buildVehicle(const Pose2D& pose, const BodyVelocity& velocity);
  void destroyVehicle();
  void updateReference(double dt);
  void controlTick(double dt);
  void readSensors(double dt);
  void checkFinite() const;
  Pose2D basePose() const;
  BodyVelocity baseVelocity() const;
  double kineticEnergyJ() const;  // chassis with loads and both wheels, 3-D

  SgvConfig sgv_;
  SimParams params_;
  VehicleSpec vehicle_;
  std::shared_ptr<const OccupancyMap> map_;
  std::vector<Obstacle> obstacles_;
  std::unique_ptr<Ode> ode_;
  std::unique_ptr<VelocityController> controller_;
  std::unique_ptr<Lidar> lidar_;
  PowerModel power_model_;
  EnergyMeter energy_;
  EnergyBreakdown breakdown_;  // accumulated each step; residual and totals filled by energyBreakdown()
  Battery battery_;
  std::mt19937_64 rng_;
  unsigned long ode_seed_ = 0;

  std::vector<BoxLoad> loads_;
  LoadedVehicle loaded_;
  std::string section_;
  std::vector<bool> present_obstacles_;  // as the lidar's octree was last built
  double time_s_ = 0.0;
  std::uint64_t steps_ = 0;
  int control_period_steps_ = 20;
  int lidar_period_steps_ = 100;

  BodyVelocity command_;
  double command_time_s_ = -1e9;
  bool open_loop_ = false;
  WheelPair open_loop_torque_;
  BodyVelocity reference_;
  BodyAcceleration reference_rate_;
  WheelPair motor_torque_;     // held between controller ticks
  WheelPair applied_torque_;   // saturated motor torque
  WheelPair last_power_w_;
  WheelPair wheel_normal_n_;
  WheelReadout wheels_;
  WheelPair true_wheel_angle_;
  Odometry odometry_;
  CollisionReadout collisions_;
  SpeedPeaks peaks_;
  LaserScanData scan_;
  std::uint64_t scan_sequence_ = 0;
  std::uint64_t ignored_commands_ = 0;
  StepProfile* profile_ = nullptr;
  bool indexed_broad_phase_ = true;
};

}  // namespace edwa
