<?xml version="1.0"?>
<!-- The warehouse mission (paper Table 2) through the whole ROS stack on sim time: sim_node (the
     robot, changing loads at each station), estimator_node (the load), planner_node (the
     energy-aware DWA) and mission_node, which sends each section's goal and writes the report
       <report_stem>.json and <report_stem>_trace.csv   (mission_bench's format)
     then shuts everything down. Render it with scripts/mission_report.py (README, "Benchmarks").
     Run the general DWA for comparison with energy_scale:=0 variant:=E0 report_stem:=.../mission_ros_E0. -->
<launch>
  <arg name="world" default="warehouse"/>
  <arg name="sections" default="0" doc="run the first N sections (0 = all)"/>
  <arg name="energy_scale" default="" doc="delta of eq. 9; 0 = the general DWA ('' = config/planner.yaml's; the report records the value that ran)"/>
  <arg name="variant" default="E" doc="label in the report"/>
  <arg name="energy_predictor" default="" doc="mlp (model 2) | physics (inverse dynamics) ('' = config/planner.yaml's)"/>
  <arg name="realtime_factor" default="2.0" doc="sim speed: 1 = real time, 0 = as fast as possible"/>
  <arg name="noise" default="1"/>
  <arg name="report_stem" default="$(find energy_dwa_local_planner)/report/mission_ros"/>
  <arg name="shutdown_when_done" default="true" doc="end the launch when mission_node is done"/>
  <arg name="rviz" default="false" doc="also start RViz with rviz/planner_node.rviz (needs the rviz package: deps/debian-packages-rviz.txt)"/>
  <include file="$(find energy_dwa_local_planner)/launch/navigation.launch">
    <arg name="world" value="$(arg world)"/>
    <arg name="realtime_factor" value="$(arg realtime_factor)"/>
    <arg name="energy_scale" value="$(arg energy_scale)"/>
    <arg name="energy_predictor" value="$(arg energy_predictor)"/>
    <arg name="noise" value="$(arg noise)"/>
    <arg name="auto_stations" value="true"/>
    <arg name="rviz" value="$(arg rviz)"/>
  </include>
  <node pkg="energy_dwa_local_planner" type="mission_node" name="mission_node" output="screen" required="$(arg shutdown_when_done)">
    <param name="world" value="$(arg world)"/>
    <param name="sections" value="$(arg sections)"/>
    <param name="variant" value="$(arg variant)"/>
    <param name="report_stem" value="$(arg report_stem)"/>
  </node>
</launch>
