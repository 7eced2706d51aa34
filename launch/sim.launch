<?xml version="1.0"?>
<!-- The ODE simulator as the robot: roslaunch energy_dwa_local_planner sim.launch world:=corridor -->
<launch>
  <arg name="world" default="warehouse" doc="obstacle | corridor | warehouse, or a path to a scenario.yaml"/>
  <arg name="realtime_factor" default="1.0" doc="1 = real time, 0 = as fast as possible"/>
  <arg name="lidar" default="true"/>
  <arg name="noise" default="none" doc="sensor noise type: none | 1 | 2 | 3 | stress"/>
  <arg name="auto_stations" default="true" doc="change loads when the SGV stands at a station"/>
  <arg name="config_dir" default="$(find energy_dwa_local_planner)/config"/>
  <arg name="required" default="true" doc="roslaunch ends everything when sim_node ends"/>

  <param name="/use_sim_time" value="true"/>
  <node pkg="energy_dwa_local_planner" type="sim_node" name="sim_node" output="screen" required="$(arg required)">
    <param name="world" value="$(arg world)"/>
    <param name="config_dir" value="$(arg config_dir)"/>
    <param name="realtime_factor" value="$(arg realtime_factor)"/>
    <param name="lidar" value="$(arg lidar)"/>
    <param name="noise" value="$(arg noise)"/>
    <param name="auto_stations" value="$(arg auto_stations)"/>
  </node>
</launch>
