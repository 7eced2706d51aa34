// PlannerParams: every parameter of the energy-aware DWA, with dwa_local_planner's names and
// meanings where they apply to a differential drive (DESIGN.md §8), plus the energy ones.
// One struct for the core, the nav_core plugin, planner_node and dynamic_reconfigure. The
// defaults here are config/planner.yaml's (a test keeps the two, cfg/EnergyDWAPlanner.cfg, the
// launch files and the README's table in step).
#pragma once

#include <string>
#include <vector>

namespace edwa {

enum class EnergyPredictor { kMlp, kPhysics };
enum class EnergyNormalization { kToGoal, kPerHorizon, kPerMetre };

struct PlannerParams {
  // --- robot limits (m/s, rad/s, m/s², rad/s²)
  double max_vel_x = 0.8;
  double min_vel_x = 0.0;           // >= 0: the planner drives forwards only
  // dwa_local_planner's translational limits (|v| of a differential drive): no sample is faster
  // than max_vel_trans; a sample slower than min_vel_trans that also turns slower than
  // min_vel_theta is not considered (base_local_planner's SimpleTrajectoryGenerator), so with
  // both minima above 0 the planner never chooses to stand still away from the goal.
  double max_vel_trans = 0.8;
  double min_vel_trans = 0.0;
  double max_vel_theta = 1.0;       // |ω| limit (dwa_local_planner: max_vel_theta / max_rot_vel)
  double min_vel_theta = 0.0;       // see min_vel_trans; also the slowest turn in place at the goal
  double acc_lim_x = 1.0;
  double acc_lim_theta = 2.0;
  double trans_stopped_vel = 0.05;  // below this the robot counts as stopped
  double theta_stopped_vel = 0.05;
  // --- forward simulation
  double sim_time = 1.7;                 // s, horizon
  double sim_granularity = 0.05;         // m, largest step between checked poses
  double angular_sim_granularity = 0.1;  // rad, largest turn between checked poses
  double sim_dt = 0.05;                  // s, rollout step (shortened to respect the granularities)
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
  double twirling_scale = 0.0;            // weight of |ω| of the sample (dwa's twirling cost)
  double forward_point_distance = 0.325;  // m, the point the alignment terms look at
  // The share of path_distance_bias and goal_distance_bias the alignment pair (path_align,
  // goal_align) weighs; dwa_local_planner's is 1. Half uses less energy in move_base (E0 0.4-3.7 %,
  // E the same): critic_registry.cpp has the figures
  double alignment_bias_share = 0.5;
  double forward_velocity_scale = 0.0;    // γ of eq. 8/9: cost γ (1 − v / max_vel_x)
  // δ of eq. 9; 0 is the paper's general DWA (E0). Chosen by scripts/sweep.py (report/sweep.md)
  double energy_scale = 2.0;
  // The critics that score the rollouts, by name, in scoring order (critic_registry.hpp: each with
  // its weight from above; the first to reject a candidate is the one PlanningResult::rejected_by
  // counts). Each name at most once; obstacle must be among them. A critic left out is not made.
  std::vector<std::string> critics = {"oscillation", "obstacle",   "path_distance", "goal_distance", "path_align",
                                      "goal_align",  "velocity",   "twirling",      "energy"};
  // --- obstacles (the footprint comes from the SGV's size)
  double footprint_padding = 0.02;        // m added around the body
  double inflation_radius = 0.55;         // m beyond the footprint where obstacle cost falls to 0
  double cost_scaling_factor = 10.0;      // 1/m, exponential fall-off as costmap_2d's inflation
  // s: a rollout must be able to stop this long before reaching an obstacle (V_a of eq. 7 with a
  // reaction time: v·stop_time_buffer + v²/2a within the free arc)
  double stop_time_buffer = 0.0;
  // m: V_a's caution about what the lidar has not seen. A pose of a rollout that passes closer
  // than this to an obstacle counts as where the obstacle may begin: the SGV must be able to stop
  // within the arc it has run to that pose plus its clearance there. Farther passes (a rack
  // alongside) leave the speed alone; 10 makes every pose count (the planner before 2026-12-19).
  double stop_clearance = 0.05;
  // dwa_local_planner's footprint scaling: above scaling_speed the footprint grows linearly to
  // 1 + max_scaling_factor at max_vel_trans, so faster rollouts keep more clearance (0: off)
  double scaling_speed = 0.25;            // m/s
  double max_scaling_factor = 0.0;
  bool sum_scores = false;                // obstacle cost summed over the poses instead of the worst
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
  // --- failing visibly (planner_node and the plugin, progress_monitor.hpp)
  double no_valid_patience_s = 2.0;       // planner_node: abort after this long failing
  // s: standing still away from the goal for longer than this is a failure (the plugin returns
  // false so move_base's controller_patience and recoveries act; planner_node aborts)
  double standstill_patience_s = 3.0;

  // Throws InvalidInput naming the parameter, its value and the allowed range.
  void validate(const std::string& prefix = "") const;
  // validate(): batchSize() × steps() poses at most (each ~30 bytes in the rollout arrays).
  static constexpr long long kMaxRolloutPoses = 4000000;
  int batchSize() const { return vx_samples * vth_samples; }
  int steps() const;      // rollout steps over sim_time
  double stepDt() const;  // s per step
  double maxSpeed() const { return max_vel_x < max_vel_trans ? max_vel_x : max_vel_trans; }  // m/s
};

// Every numeric and boolean parameter, by the name it has as a PlannerParams field, a key of
// config/planner.yaml, a ROS parameter and an EnergyDWAPlannerConfig field (dynamic_reconfigure):
// one list for reading, reconfiguring and writing back. controller_frequency (the host's rate,
// not live-tunable), the three energy_* strings and the critics list are handled beside it.
#define EDWA_PLANNER_PARAMS(X) \
  X(max_vel_x) \
  X(min_vel_x) \
  X(max_vel_trans) \
  X(min_vel_trans) \
  X(max_vel_theta) \
  X(min_vel_theta) \
  X(acc_lim_x) \
  X(acc_lim_theta) \
  X(trans_stopped_vel) \
  X(theta_stopped_vel) \
  X(sim_time) \
  X(sim_granularity) \
  X(angular_sim_granularity) \
  X(sim_dt) \
  X(vx_samples) \
  X(vth_samples) \
  X(use_dwa) \
  X(path_distance_bias) \
  X(goal_distance_bias) \
  X(occdist_scale) \
  X(twirling_scale) \
  X(forward_point_distance) \
  X(alignment_bias_share) \
  X(forward_velocity_scale) \
  X(energy_scale) \
  X(footprint_padding) \
  X(inflation_radius) \
  X(cost_scaling_factor) \
  X(stop_time_buffer) \
  X(stop_clearance) \
  X(scaling_speed) \
  X(max_scaling_factor) \
  X(sum_scores) \
  X(oscillation_reset_dist) \
  X(oscillation_reset_angle) \
  X(xy_goal_tolerance) \
  X(yaw_goal_tolerance) \
  X(latch_xy_goal_tolerance) \
  X(prune_plan) \
  X(no_valid_patience_s) \
  X(standstill_patience_s)

// Every name config/planner.yaml and the hosts accept for PlannerParams (the list above, then
// controller_frequency, energy_predictor, energy_normalization, energy_model_path, critics).
const std::vector<std::string>& plannerParamNames();

EnergyPredictor parseEnergyPredictor(const std::string& text, const std::string& field);
EnergyNormalization parseEnergyNormalization(const std::string& text, const std::string& field);
// A critics list written as one text (dynamic_reconfigure's string, a --param value): the names
// separated by commas and/or spaces. Checked by validate(), not here.
std::vector<std::string> parseCriticList(const std::string& text);
// The list as that text, names separated by single spaces.
std::string criticListText(const std::vector<std::string>& critics);
const char* toString(EnergyPredictor p);
const char* toString(EnergyNormalization n);

// Reads config/planner.yaml (a flat map of the names above); unknown names are errors.
PlannerParams loadPlannerParams(const std::string& path);
// `base` with each "NAME=VALUE" of `assignments` applied (NAME one of plannerParamNames()), read
// and validated as config/planner.yaml is; throws InvalidInput naming `origin` and the field for a
// malformed assignment, an unknown name, a name given twice or a value out of range.
PlannerParams overridePlannerParams(const PlannerParams& base, const std::vector<std::string>& assignments,
                                    const std::string& origin);
std::string defaultPlannerConfigPath();

}  // namespace edwa
