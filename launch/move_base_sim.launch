<?xml version="1.0"?>
<!-- The test and benchmark rig: real move_base on this package's simulator, with either local
     planner on the same move_base and costmap configuration (config/move_base_energy_dwa.yaml):
       planner:=energy   energy_dwa_local_planner/EnergyDWAPlannerROS (this package)
       planner:=dwa      dwa_local_planner/DWAPlannerROS, the same limits under its names
                         (config/move_base_dwa.yaml, or dwa_config:=...)
     The simulator runs with command sync (sim_node's command_sync): simulated time waits for each
     control period's command, so results do not depend on how fast this machine is and the run
     goes as fast as the slowest node allows (realtime_factor caps it; 0 = no cap).
     With mission:=true, mission_node drives the world's sections and writes report_stem.json.
       roslaunch energy_dwa_local_planner move_base_sim.launch world:=obstacle planner:=dwa mission:=true -->
<launch>
  <arg name="world" default="obstacle" doc="obstacle | corridor | warehouse | lab, or a scenario.yaml path"/>
  <arg name="planner" default="energy" doc="energy | dwa"/>
  <arg name="config" default="$(find energy_dwa_local_planner)/config/move_base_energy_dwa.yaml"/>
  <arg name="dwa_config" default="$(find energy_dwa_local_planner)/config/move_base_dwa.yaml"
       doc="with planner:=dwa: loaded over config, sets base_local_planner and DWAPlannerROS"/>
  <arg name="planner_overrides" default="" doc="a YAML file loaded last into move_base's namespace ('' = none)"/>
  <arg name="realtime_factor" default="0" doc="cap on the simulation speed: 1 = real time, 0 = none"/>
  <arg name="command_sync" default="true" doc="simulated time waits for every control period's command"/>
  <arg name="controller_frequency" default="20.0" doc="move_base's control rate, Hz (also the sync period)"/>
  <arg name="noise" default="none" doc="sensor noise: none | 1 | 2 | 3 | stress"/>
  <arg name="seed" default="1"/>
  <arg name="estimator" default="least_squares"/>
  <arg name="auto_stations" default="true"/>
  <arg name="mission" default="false" doc="run mission_node over the world's sections"/>
  <arg name="sections" default="0" doc="with mission: the first N sections (0 = all)"/>
  <arg name="variant" default="$(arg planner)" doc="with mission: label in the report"/>
  <arg name="report_stem" default="" doc="with mission: write report_stem.json ('' = publish only)"/>
  <arg name="shutdown_when_done" default="true" doc="with mission: end the launch when mission_node is done"/>
  <arg name="move_base_log_level" default="" doc="a rosconsole config for move_base ('' = the default levels)"/>
  <arg name="rviz" default="false" doc="also start RViz with rviz_config (needs the rviz package: deps/debian-packages-rviz.txt)"/>
  <arg name="rviz_config" doc="rviz/energy_dwa.rviz for planner:=energy, rviz/move_base_dwa.rviz for planner:=dwa"
       default="$(eval find('energy_dwa_local_planner') + '/rviz/' + ('energy_dwa' if planner == 'energy' else 'move_base_dwa') + '.rviz')"/>

  <param name="/use_sim_time" value="true"/>
  <node pkg="energy_dwa_local_planner" type="sim_node" name="sim_node" output="log" required="true">
    <param name="world" value="$(arg world)"/>
    <param name="config_dir" value="$(find energy_dwa_local_planner)/config"/>
    <param name="realtime_factor" value="$(arg realtime_factor)"/>
    <param name="noise" value="$(arg noise)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="auto_stations" value="$(arg auto_stations)"/>
    <param name="command_sync" value="$(arg command_sync)"/>
    <param name="command_period_s" value="$(eval 1.0 / float(arg('controller_frequency')))"/>
  </node>
  <include file="$(find energy_dwa_local_planner)/launch/estimator.launch">
    <arg name="method" value="$(arg estimator)"/>
    <arg name="world" value="$(arg world)"/>
  </include>

  <node pkg="move_base" type="move_base" name="move_base" output="log" required="true">
    <env if="$(eval move_base_log_level != '')" name="ROSCONSOLE_CONFIG_FILE" value="$(arg move_base_log_level)"/>
    <rosparam file="$(arg config)" command="load"/>
    <rosparam if="$(eval planner == 'dwa')" file="$(arg dwa_config)" command="load"/>
    <rosparam if="$(eval planner_overrides != '')" file="$(arg planner_overrides)" command="load"/>
    <param name="controller_frequency" value="$(arg controller_frequency)"/>
    <param name="EnergyDWAPlannerROS/world" value="$(arg world)"/>
  </node>

  <node if="$(arg mission)" pkg="energy_dwa_local_planner" type="mission_node" name="mission_node" output="screen"
        required="$(arg shutdown_when_done)">
    <param name="world" value="$(arg world)"/>
    <param name="sections" value="$(arg sections)"/>
    <param name="variant" value="$(arg variant)"/>
    <param name="report_stem" value="$(arg report_stem)"/>
    <param name="planner_namespace" value="$(eval '/move_base/EnergyDWAPlannerROS' if planner == 'energy' else '/move_base/DWAPlannerROS')"/>
  </node>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(arg rviz_config)"/>
</launch>
