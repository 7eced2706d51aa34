<?xml version="1.0"?>
<!-- move_base with the energy-aware DWA plugin (energy_dwa_local_planner/EnergyDWAPlannerROS).
     Needs ROS navigation (move_base, nav_core, costmap_2d, navfn): a ROS Noetic install, or on
     Debian 12 the upstream source that make build builds into .build/nav_ws (README, "Using the
     plugin with move_base"); without either, navigation.launch runs planner_node instead.
     Parameters: config/move_base_energy_dwa.yaml. The load comes from /load_estimate.
       roslaunch energy_dwa_local_planner move_base_energy_dwa.launch                 # your robot
       roslaunch energy_dwa_local_planner move_base_energy_dwa.launch sim:=true world:=obstacle
     With sim:=true it also starts this package's simulator (robot, /map, /scan, /odom, tf) and the
     load estimator; otherwise your robot, map_server and localisation provide those. -->
<launch>
  <arg name="config" default="$(find energy_dwa_local_planner)/config/move_base_energy_dwa.yaml"/>
  <!-- Planner parameters given here override the config; '' (the default) leaves the config's value. -->
  <arg name="odom_topic" default="" doc="odometry topic ('' = the config's EnergyDWAPlannerROS/odom_topic)"/>
  <arg name="energy_scale" default="" doc="delta of eq. 9; 0 = the general DWA (E0) ('' = the config's)"/>
  <arg name="sim" default="false" doc="also start sim_node and estimator_node"/>
  <arg name="world" default="obstacle" doc="with sim: obstacle | corridor | warehouse"/>
  <arg name="estimator" default="least_squares" doc="with sim: least_squares | mlp"/>
  <arg name="rviz" default="false" doc="also start RViz with rviz_config (needs the rviz package: deps/debian-packages-rviz.txt)"/>
  <arg name="rviz_config" default="$(find energy_dwa_local_planner)/rviz/energy_dwa.rviz"/>

  <group if="$(arg sim)">
    <include file="$(find energy_dwa_local_planner)/launch/sim.launch">
      <arg name="world" value="$(arg world)"/>
    </include>
    <include file="$(find energy_dwa_local_planner)/launch/estimator.launch">
      <arg name="method" value="$(arg estimator)"/>
      <arg name="world" value="$(arg world)"/>
    </include>
  </group>

  <node pkg="move_base" type="move_base" name="move_base" output="screen">
    <rosparam file="$(arg config)" command="load"/>
    <param if="$(eval odom_topic != '')" name="EnergyDWAPlannerROS/odom_topic" value="$(arg odom_topic)"/>
    <param if="$(eval energy_scale != '')" name="EnergyDWAPlannerROS/energy_scale" value="$(arg energy_scale)"/>
    <param name="EnergyDWAPlannerROS/world" value="$(arg world)" if="$(arg sim)"/>
  </node>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(arg rviz_config)"/>
</launch>
