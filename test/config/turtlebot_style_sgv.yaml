# test/config/turtlebot_style_sgv.yaml: a dwa_local_planner configuration written the way
# turtlebot-style robots ship theirs (the same keys, comments and layout as a typical
# dwa_local_planner_params_*.yaml), with the SGV's limits, and the DWAPlannerROS namespace renamed
# to EnergyDWAPlannerROS. Used by the move_base tests (test/ros/move_base_energy_turtlebot_style.test)
# and the parameter-mapping gtests: this is what a user switching to the plugin brings along.

EnergyDWAPlannerROS:

# Robot Configuration Parameters
  max_vel_x: 0.8
  min_vel_x: 0.0          # the SGV does not drive backwards

  max_vel_y: 0.0
  min_vel_y: 0.0

# The velocity when robot is moving in a straight line
  max_vel_trans: 0.8
  min_vel_trans: 0.4

  max_vel_theta: 1.0
  min_vel_theta: 0.5

  acc_lim_x: 1.0
  acc_lim_y: 0.0
  acc_lim_theta: 2.0

# Goal Tolerance Parameters
  xy_goal_tolerance: 0.10
  yaw_goal_tolerance: 0.17
  latch_xy_goal_tolerance: false

# Forward Simulation Parameters
  sim_time: 2.0
  vx_samples: 20
  vy_samples: 0
  vth_samples: 40
  controller_frequency: 10.0

# Trajectory Scoring Parameters
  path_distance_bias: 32.0
  goal_distance_bias: 20.0
  occdist_scale: 0.02
  forward_point_distance: 0.325
  stop_time_buffer: 0.2
  scaling_speed: 0.25
  max_scaling_factor: 0.2

# Oscillation Prevention Parameters
  oscillation_reset_dist: 0.05

# Debugging
  publish_traj_pc: true
  publish_cost_grid_pc: true
