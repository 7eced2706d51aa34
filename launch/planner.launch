<?xml version="1.0"?>
<!-- planner_node: the energy-aware DWA hosted without move_base (MoveBase action, /cmd_vel out).
     Parameters: config/planner.yaml (dwa_local_planner's names), overridable here or live with
     dynamic_reconfigure (rosrun rqt_reconfigure rqt_reconfigure). -->
<launch>
  <arg name="world" default="" doc="scenario whose section waypoints serve as plans ('' = none)"/>
  <arg name="vehicle" default="" doc="unloaded SGV preset ('' = the world's, else config/sgv.yaml's default)"/>
  <!-- Planner parameters given here override config_dir/planner.yaml; '' (the default) leaves its value. -->
  <arg name="energy_scale" default="" doc="delta of eq. 9; 0 = the general DWA (E0) ('' = planner.yaml's)"/>
  <arg name="energy_predictor" default="" doc="mlp (model 2) | physics (inverse dynamics) ('' = planner.yaml's)"/>
  <arg name="config_dir" default="$(find energy_dwa_local_planner)/config"/>
  <arg name="progress_timeout_s" default="60.0" doc="abort a goal whose plan left has not shrunk for this long, s (0 = never)"/>
  <node pkg="energy_dwa_local_planner" type="planner_node" name="planner_node" output="screen">
    <param name="config_dir" value="$(arg config_dir)"/>
    <param name="world" value="$(arg world)"/>
    <param name="vehicle" value="$(arg vehicle)"/>
    <param if="$(eval energy_scale != '')" name="energy_scale" value="$(arg energy_scale)"/>
    <param if="$(eval energy_predictor != '')" name="energy_predictor" value="$(arg energy_predictor)"/>
    <param name="odom_timeout_s" value="0.5"/>     <!-- stop when odometry is older than this, s -->
    <param name="scan_timeout_s" value="1.0"/>     <!-- stop when the scan is older than this, s -->
    <param name="input_timeout_wall_s" value="1.0"/>  <!-- no odometry for this long, wall s: the simulator or driver is dead -->
    <param name="max_cycle_s" value="0.5"/>        <!-- a planning cycle longer than this is an overrun, s -->
    <param name="progress_timeout_s" value="$(arg progress_timeout_s)"/>
    <param name="local_window_m" value="8.0"/>     <!-- side of the local costmap window, m -->
    <param name="obstacle_range_m" value="6.0"/>   <!-- lidar hits within this mark obstacles, m -->
    <param name="raytrace_range_m" value="8.0"/>   <!-- lidar rays clear free space up to this, m -->
  </node>
</launch>
