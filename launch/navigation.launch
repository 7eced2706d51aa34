<?xml version="1.0"?>
<!-- The whole stack on the simulator: sim_node (the robot), estimator_node (the load), planner_node
     (the energy-aware DWA). Send a goal with the move_base action or /move_base_simple/goal:
       roslaunch energy_dwa_local_planner navigation.launch world:=corridor -->
<launch>
  <arg name="world" default="obstacle"/>
  <arg name="realtime_factor" default="1.0"/>
  <arg name="energy_scale" default="" doc="delta of eq. 9; 0 = the general DWA (E0) ('' = config/planner.yaml's)"/>
  <arg name="energy_predictor" default="" doc="mlp | physics ('' = config/planner.yaml's)"/>
  <arg name="estimator" default="least_squares"/>
  <arg name="noise" default="1"/>
  <arg name="auto_stations" default="true"/>
  <arg name="sim_required" default="true" doc="roslaunch ends everything when sim_node ends"/>
  <arg name="progress_timeout_s" default="60.0" doc="planner_node: abort a goal not progressing this long, s (0 = never)"/>
  <arg name="rviz" default="false" doc="also start RViz with rviz_config (needs the rviz package: deps/debian-packages-rviz.txt)"/>
  <arg name="rviz_config" default="$(find energy_dwa_local_planner)/rviz/planner_node.rviz"/>
  <include file="$(find energy_dwa_local_planner)/launch/sim.launch">
    <arg name="world" value="$(arg world)"/>
    <arg name="realtime_factor" value="$(arg realtime_factor)"/>
    <arg name="noise" value="$(arg noise)"/>
    <arg name="auto_stations" value="$(arg auto_stations)"/>
    <arg name="required" value="$(arg sim_required)"/>
  </include>
  <include file="$(find energy_dwa_local_planner)/launch/estimator.launch">
    <arg name="method" value="$(arg estimator)"/>
    <arg name="world" value="$(arg world)"/>
  </include>
  <include file="$(find energy_dwa_local_planner)/launch/planner.launch">
    <arg name="world" value="$(arg world)"/>
    <arg name="energy_scale" value="$(arg energy_scale)"/>
    <arg name="energy_predictor" value="$(arg energy_predictor)"/>
    <arg name="progress_timeout_s" value="$(arg progress_timeout_s)"/>
  </include>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(arg rviz_config)"/>
</launch>
