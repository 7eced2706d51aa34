<?xml version="1.0"?>
<!-- The load estimator: roslaunch energy_dwa_local_planner estimator.launch vehicle:=table2_sgv -->
<launch>
  <arg name="method" default="least_squares" doc="least_squares (physics, default) | mlp (the paper's model 1 per sample, averaged) | mlp_window (model 1 on the start manoeuvre's window)"/>
  <arg name="vehicle" default="" doc="unloaded SGV preset of config/sgv.yaml ('' = the world's, else the default)"/>
  <arg name="world" default="" doc="scenario whose vehicle to use when vehicle is ''"/>
  <arg name="config_dir" default="$(find energy_dwa_local_planner)/config"/>
  <node pkg="energy_dwa_local_planner" type="estimator_node" name="estimator_node" output="screen">
    <param name="method" value="$(arg method)"/>
    <param name="vehicle" value="$(arg vehicle)"/>
    <param name="world" value="$(arg world)"/>
    <param name="config_dir" value="$(arg config_dir)"/>
    <!-- joint names in sensor_msgs/JointState (efforts = wheel torques, N·m) -->
    <param name="right_joint" value="wheel_right_joint"/>
    <param name="left_joint" value="wheel_left_joint"/>
    <param name="sync_tolerance_s" value="0.005"/>      <!-- odom and joint_states pairing, s -->
    <param name="motion_threshold_mps" value="0.05"/>   <!-- counts as moving above this |v| -->
    <param name="min_motion_s" value="1.0"/>            <!-- never estimate from less motion -->
    <param name="timeout_s" value="6.0"/>               <!-- estimate with what there is after this -->
    <param name="sample_period_s" value="0.02"/>        <!-- odom/joint_states period, s (50 Hz) -->
    <param name="window_s" value="0.8"/>                <!-- impulse window of the least squares, s -->
    <!-- mlp and mlp_window: the model file ('' = the package's models/model1_paper.json for mlp,
         models/model1_window.json for mlp_window); mlp only: the known total mass, kg (0 = unknown:
         the estimate carries the unloaded vehicle's mass). mlp_window needs sample_period_s equal to
         its model's (0.02 s) and the standard start manoeuvre timed from the first moving sample (it
         estimates the mass too; see the README on its sensitivity to the manoeuvre's timing) -->
    <param name="model_path" value=""/>
    <param name="max_start_speed_mps" value="0.1"/>  <!-- mlp_window: no estimate if the window starts faster, m/s -->
    <param name="known_mass_kg" value="0.0"/>
  </node>
</launch>
