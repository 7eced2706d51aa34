# config/move_base_dwa.yaml: the baseline users run today, the real dwa_local_planner
# (dwa_local_planner/DWAPlannerROS, ROS navigation noetic), with this package's limits, sampling
# and weights under its names. Loaded over config/move_base_energy_dwa.yaml by
# launch/move_base_sim.launch planner:=dwa, so move_base, the costmaps and the recoveries are the
# same for both planners; only the local planner differs. Used by the move_base tests and by
# movebase_bench (which also runs it at dwa_local_planner's own default sampling, below).

base_local_planner: dwa_local_planner/DWAPlannerROS

DWAPlannerROS:
  # --- the same limits as EnergyDWAPlannerROS (config/move_base_energy_dwa.yaml)
  max_vel_x: 0.8                # m/s
  min_vel_x: 0.0                # m/s (no reversing)
  max_vel_y: 0.0                # m/s: a differential drive
  min_vel_y: 0.0
  max_vel_trans: 0.8            # m/s
  max_vel_theta: 1.0            # rad/s
  acc_lim_x: 1.0                # m/s^2
  acc_lim_y: 0.0
  acc_lim_trans: 1.0            # m/s^2
  acc_lim_theta: 2.0            # rad/s^2
  trans_stopped_vel: 0.05       # m/s
  theta_stopped_vel: 0.05       # rad/s
  xy_goal_tolerance: 0.10       # m
  yaw_goal_tolerance: 0.10      # rad
  latch_xy_goal_tolerance: true
  prune_plan: true
  holonomic_robot: false
  # A sample slower than min_vel_trans that also turns slower than min_vel_theta is not
  # considered. dwa_local_planner's defaults (0.1 m/s, 0.4 rad/s) leave nothing to start from
  # rest with use_dwa: one control period reaches 0.05 m/s and 0.1 rad/s at these limits, so
  # move_base aborts with "Failed to find a valid control". 0, as min_vel_x and min_vel_theta
  # of EnergyDWAPlannerROS.
  min_vel_trans: 0.0            # m/s
  min_vel_theta: 0.0            # rad/s
  # --- the same forward simulation, sampling and weights
  sim_time: 1.7                 # s
  sim_granularity: 0.05         # m
  angular_sim_granularity: 0.1  # rad
  vx_samples: 20
  vy_samples: 1
  vth_samples: 40
  use_dwa: true                 # dwa_local_planner's default: the window of one control period
  path_distance_bias: 32.0
  goal_distance_bias: 24.0
  occdist_scale: 0.01
  forward_point_distance: 0.325 # m
  stop_time_buffer: 0.2         # s
  scaling_speed: 0.25           # m/s
  max_scaling_factor: 0.2
  oscillation_reset_dist: 0.05  # m
  oscillation_reset_angle: 0.2  # rad
  odom_topic: odom
