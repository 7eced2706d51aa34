// PlannerParams: every parameter of the energy-aware DWA, with dwa_local_planner's names and
// meanings where they apply to a differential drive (DESIGN.md §8), plus the energy ones.
// One struct for the core, the nav_core plugin, planner_node and dynamic_reconfigure.
#pragma once

#include <string>

namespace edwa {

enum class EnergyPredictor { kMlp, kPhysics };
enum class EnergyNormalization { kToGoal, kPerHorizon, kPerMetre };

struct PlannerParams {
  // --- robot limits (m/s, rad/s, m/s², rad/s²)
  double max_vel_x = 0.8;
  double min_vel_x = 0.0;
  double max_vel_theta = 1.0;       // |ω| limit (dwa_local_planner: max_vel_theta / max_rot_vel)
  double min_vel_theta = 0.0;       // rotations slower than this are not sampled, except 0
  double acc_lim_x = 1.0;
  double acc_lim_theta = 2.0;
  double trans_stopped_vel = 0.05;  // below this the robot counts as stopped
  double theta_stopped_vel = 0.05;
  // --- forward simulation
  double sim_time = 1.7;            // s, horizon
  double sim_granularity = 0.05;    // m, largest step between checked poses
  double sim_dt = 0.05;             // s, rollout step (shortened to respect sim_granularity)
  int vx_samples = 20;
  int vth_samples = 40;
  double controller_frequency = 20.0;  // Hz, the planning rate (one control period = 1/f)
  // false (default): sample every (v, ω) reachable within sim_time, each rollout accelerating to
  // its sample at the limits (base_local_planner's trajectory rollout); true: dwa_local_planner's
  // dynamic window of one control period, held over sim_time. From rest that window holds only
  // crawls, whose held energy makes standing look cheaper to the energy critic (the SGV stalled
  // beside obstacles); the ramped candidates include the real start.
  bool use_dwa = false;
  // --- cost weights (dwa_local_planner's, same scaling: metres for distances, 0-254 for costs)
  double path_distance_bias = 32.0;
  double goal_distance_bias = 24.0;
  double occdist_scale = 0.01;
  double forward_point_distance = 0.325;  // m, the point the alignment terms look at
  double forward_velocity_scale = 0.0;    // γ of eq. 8/9: cost γ (1 − v / max_vel_x)
  double energy_scale = 0.0;              // δ of eq. 9; 0 is the paper's general DWA (E0)
  // --- obstacles (the footprint comes from the SGV's size)
  double footprint_padding = 0.02;        // m added around the body
  double inflation_radius = 0.55;         // m beyond the footprint where obstacle cost falls to 0
  double cost_scaling_factor = 10.0;      // 1/m, exponential fall-off as costmap_2d's inflation
  // --- oscillation guard
  double oscillation_reset_dist = 0.05;   // m
  double oscillation_reset_angle = 0.2;   // rad
  // --- goal
  double xy_goal_tolerance = 0.10;
  double yaw_goal_tolerance = 0.10;
  bool latch_xy_goal_tolerance = true;
  bool prune_plan = true;
  // --- energy critic
  // physics: the kinetic model's inverse dynamics; mlp: model 2 (MlpTorquePredictor, which falls
  // back to physics for any point whose prediction is not finite).
  EnergyPredictor energy_predictor = EnergyPredictor::kPhysics;
  EnergyNormalization energy_normalization = EnergyNormalization::kToGoal;
  // Model 2 file for mlp (an edwa_mlp file of task torque); '' = defaultEnergyModelPath(): the
  // package's models/model2_extended.json ($EDWA_MODEL_DIR/model2_extended.json when set). Read
  // when the planner is built (not live-tunable).
  std::string energy_model_path;
  // --- stopping safely (planner_node and the plugin)
  double no_valid_patience_s = 2.0;       // abort after this long without a valid trajectory

  // Throws InvalidInput naming the parameter, its value and the allowed range.
  void validate(const std::string& prefix = "") const;
  int batchSize() const { return vx_samples * vth_samples; }
  int steps() const;      // rollout steps over sim_time
  double stepDt() const;  // s per step
};

EnergyPredictor parseEnergyPredictor(const std::string& text, const std::string& field);
EnergyNormalization parseEnergyNormalization(const std::string& text, const std::string& field);
const char* toString(EnergyPredictor p);
const char* toString(EnergyNormalization n);

// Reads config/planner.yaml (a flat map of the names above); unknown names are errors.
PlannerParams loadPlannerParams(const std::string& path);
std::string defaultPlannerConfigPath();

}  // namespace edwa
