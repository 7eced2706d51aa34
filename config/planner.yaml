# config/planner.yaml: the energy-aware DWA (DESIGN.md §8). Names and meanings follow
# dwa_local_planner wherever they apply to a differential drive, so an existing DWA configuration
# works unchanged; the energy terms are ours. SI units. The nav_core plugin and planner_node read
# the same names as ROS parameters; cfg/EnergyDWAPlanner.cfg makes them live-tunable.

# --- robot limits
max_vel_x: 0.8               # m/s
min_vel_x: 0.0               # m/s (>= 0: no reversing)
max_vel_trans: 0.8           # m/s: |v| of any sample
min_vel_trans: 0.0           # m/s: a sample slower than this that also turns slower than
                             # min_vel_theta is not considered (dwa_local_planner's rule; 0: none)
max_vel_theta: 1.0           # rad/s
min_vel_theta: 0.0           # rad/s: see min_vel_trans; also the slowest turn in place at the goal
acc_lim_x: 1.0               # m/s² (the simulator's controller follows at the same limit)
acc_lim_theta: 2.0           # rad/s²
trans_stopped_vel: 0.05      # m/s
theta_stopped_vel: 0.05      # rad/s

# --- forward simulation
sim_time: 1.7                # s
sim_granularity: 0.05        # m between checked poses at most
angular_sim_granularity: 0.1 # rad of turn between checked poses at most
sim_dt: 0.05                 # s per rollout step
vx_samples: 20
vth_samples: 40
controller_frequency: 20.0   # Hz: the planning rate
use_dwa: false               # false: all (v, w) reachable within sim_time, ramped to across the
                             # horizon; true: dwa_local_planner's one-period window, held (from
                             # rest that holds only crawls, and the energy term then prefers standing)

# --- cost weights (dwa_local_planner's scaling)
path_distance_bias: 32.0
goal_distance_bias: 24.0
occdist_scale: 0.01
twirling_scale: 0.0          # weight of the sample's |turn rate| (dwa's twirling cost)
forward_point_distance: 0.325
alignment_bias_share: 0.5    # the alignment pair weighs this share of path_ and goal_distance_bias (dwa_local_planner: 1)
forward_velocity_scale: 0.0  # γ of eq. 9
energy_scale: 2.0            # δ of eq. 9 (cost per J); 0 is the general DWA (E0). Chosen by scripts/sweep.py (report/sweep.md)
# The critics that score the rollouts, in scoring order, each with its weight above (obstacle:
# occdist_scale; path_/goal_distance: the biases; path_/goal_align: alignment_bias_share of each bias; velocity:
# forward_velocity_scale; twirling: twirling_scale; energy: energy_scale; oscillation: none). One of
# weight 0 is not run; obstacle and oscillation reject whatever their weight. Each at most once,
# obstacle among them; a critic left out is not run at all.
critics: [oscillation, obstacle, path_distance, goal_distance, path_align, goal_align, velocity, twirling, energy]

# --- obstacles
footprint_padding: 0.02      # m around the SGV's 1.65 × 0.76 m body
inflation_radius: 0.55       # m
cost_scaling_factor: 10.0    # 1/m
stop_time_buffer: 0.0        # s: stop this long before an obstacle (a reaction time before braking)
stop_clearance: 0.05         # m: a rollout must be able to stop before any pose that passes closer than
                             # this to an obstacle (where an unseen part of it may begin; V_a)
scaling_speed: 0.25          # m/s: above this the footprint grows ...
max_scaling_factor: 0.0      # ... to 1 + this at max_vel_trans (dwa's footprint scaling; 0: off)
sum_scores: false            # obstacle cost summed over the poses (else the worst pose)

# --- oscillation guard
oscillation_reset_dist: 0.05 # m
oscillation_reset_angle: 0.2 # rad

# --- goal
xy_goal_tolerance: 0.10      # m
yaw_goal_tolerance: 0.10     # rad
latch_xy_goal_tolerance: true
prune_plan: true

# --- energy critic
energy_predictor: physics    # physics (the kinetic model's inverse dynamics) | mlp (model 2; physics where it gives NaN)
energy_normalization: to_goal     # to_goal (J to the local goal) | per_metre (J/m of progress) | per_horizon (J)
energy_model_path: ''        # model 2 file for mlp; '' = the package's models/model2_extended.json ($EDWA_MODEL_DIR if set)

# --- failing visibly
no_valid_patience_s: 2.0     # s: planner_node aborts its goal after failing this long
standstill_patience_s: 3.0   # s: standing still away from the goal this long is a failure (the
                             # plugin returns false to move_base; planner_node starts failing)
