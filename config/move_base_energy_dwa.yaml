# config/move_base_energy_dwa.yaml: move_base with the energy-aware DWA as its local planner, for
# the SGV (1.65 x 0.76 m body centred on base_link, paper Table 4). Loaded into move_base's
# namespace by launch/move_base_energy_dwa.launch.
#
# Needs ROS navigation (move_base, nav_core, costmap_2d, navfn) so that the plugin
# energy_dwa_local_planner/EnergyDWAPlannerROS is built: a ROS Noetic install (the
# ros-noetic-navigation packages), or on Debian 12 the upstream source that make build builds into
# .build/nav_ws (README, "Using the plugin with move_base"). Without either, use
# launch/navigation.launch (planner_node, the same planner without move_base).
#
# Coming from dwa_local_planner: set base_local_planner below and rename the DWAPlannerROS
# namespace to EnergyDWAPlannerROS; its parameters keep their names and meanings.

base_global_planner: navfn/NavfnROS
base_local_planner: energy_dwa_local_planner/EnergyDWAPlannerROS
controller_frequency: 20.0      # Hz; the planner's control period (it reads this one, as dwa_local_planner)
controller_patience: 3.0        # s without a valid command before the recovery behaviours: the
                                # planner reports failure (no admissible trajectory, or standing
                                # still for its standstill_patience_s away from the goal)
planner_frequency: 0.0          # plan once per goal (and again when the controller fails); the
                                # local planner goes round obstacles the plan does not know
planner_patience: 5.0
oscillation_timeout: 10.0
oscillation_distance: 0.2
clearing_rotation_allowed: false  # a 1.65 m vehicle should not spin in place to clear a costmap
# The recoveries are move_base's defaults without rotation: conservative_reset, then
# aggressive_reset (clear_costmap_recovery), each clearing the layers named `obstacles` (its
# default layer_names) outside a square around the robot; the costmaps' obstacle layer below is
# called that, so the recoveries clear it.
shutdown_costmaps: false

# --- the local planner: dwa_local_planner's names and meanings (config/planner.yaml holds the
# defaults of every parameter not given here)
EnergyDWAPlannerROS:
  max_vel_x: 0.8                # m/s
  min_vel_x: 0.0                # m/s (>= 0: no reversing)
  max_vel_trans: 0.8            # m/s
  min_vel_trans: 0.0            # m/s: with min_vel_theta, which slow samples are not considered
  max_vel_theta: 1.0            # rad/s
  min_vel_theta: 0.0            # rad/s
  acc_lim_x: 1.0                # m/s^2
  acc_lim_theta: 2.0            # rad/s^2
  trans_stopped_vel: 0.05       # m/s
  theta_stopped_vel: 0.05       # rad/s
  sim_time: 1.7                 # s
  sim_granularity: 0.05         # m
  vx_samples: 20
  vth_samples: 40
  path_distance_bias: 32.0
  goal_distance_bias: 24.0
  occdist_scale: 0.01
  forward_point_distance: 0.325 # m
  oscillation_reset_dist: 0.05  # m
  oscillation_reset_angle: 0.2  # rad
  xy_goal_tolerance: 0.10       # m
  yaw_goal_tolerance: 0.10      # rad
  latch_xy_goal_tolerance: true
  prune_plan: true
  odom_topic: odom
  # --- ours: the energy term (delta of eq. 9; 0 = the general DWA) and the load
  energy_scale: 2.0             # config/planner.yaml's, chosen by scripts/sweep.py (report/sweep.md)
  energy_predictor: physics     # physics (the kinetic model's inverse dynamics) | mlp (model 2)
  energy_normalization: to_goal     # to_goal (J to the local goal) | per_metre | per_horizon
  energy_model_path: ''         # model 2 file for mlp; '' = the package's models/model2_extended.json
  load_topic: /load_estimate    # LoadEstimate from estimator_node; until one arrives: the unloaded SGV
  vehicle: ''                   # SGV preset of config/sgv.yaml ('' = the preset of ~world's scenario,
                                # which launch/move_base_sim.launch sets, else sgv.yaml's default_vehicle)
  standstill_patience_s: 3.0    # s standing still away from the goal before reporting failure
  odom_timeout_s: 0.5           # s: older odometry stops the robot
  footprint_padding: 0.02       # m around the SGV's body, for the planner's own collision check

# --- costmaps: the same footprint as the planner's SGV (it checks collisions with that body,
# so the local costmap needs only real obstacles; its inflation is for RViz)
global_costmap:
  global_frame: map
  robot_base_frame: base_link
  update_frequency: 2.0
  publish_frequency: 1.0
  transform_tolerance: 0.5
  footprint: [[0.825, 0.38], [0.825, -0.38], [-0.825, -0.38], [-0.825, 0.38]]
  footprint_padding: 0.02
  plugins:
    - {name: static_layer, type: "costmap_2d::StaticLayer"}
    - {name: obstacles, type: "costmap_2d::ObstacleLayer"}
    - {name: inflation_layer, type: "costmap_2d::InflationLayer"}
  static_layer:
    map_topic: map
  obstacles:                    # the name move_base's clear_costmap_recovery clears by default
    observation_sources: scan
    scan: {data_type: LaserScan, topic: scan, marking: true, clearing: true,
           obstacle_range: 6.0, raytrace_range: 8.0}
  inflation_layer:
    inflation_radius: 1.0       # m: keeps the global plan off the walls (inscribed radius 0.38 m)
    cost_scaling_factor: 3.0

local_costmap:
  global_frame: odom
  robot_base_frame: base_link
  rolling_window: true
  width: 8.0                    # m: the planner looks ~3 m ahead of the front bumper
  height: 8.0
  resolution: 0.05
  update_frequency: 10.0
  publish_frequency: 2.0
  transform_tolerance: 0.5
  footprint: [[0.825, 0.38], [0.825, -0.38], [-0.825, -0.38], [-0.825, 0.38]]
  footprint_padding: 0.02
  plugins:
    - {name: static_layer, type: "costmap_2d::StaticLayer"}
    - {name: obstacles, type: "costmap_2d::ObstacleLayer"}
    - {name: inflation_layer, type: "costmap_2d::InflationLayer"}
  static_layer:
    map_topic: map
  obstacles:                    # the name move_base's clear_costmap_recovery clears by default
    observation_sources: scan
    scan: {data_type: LaserScan, topic: scan, marking: true, clearing: true,
           obstacle_range: 6.0, raytrace_range: 8.0}
  inflation_layer:
    inflation_radius: 0.55
    cost_scaling_factor: 10.0

NavfnROS:
  allow_unknown: false
  default_tolerance: 0.0
