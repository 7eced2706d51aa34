<?xml version="1.0"?>
<package format="3">
  <name>energy_dwa_local_planner</name>
  <version>0.1.0</version>
  <description>
    A DWA local planner (nav_core plugin for move_base) for load-carrying differential-drive
    self-guided vehicles whose cost adds the electrical energy of each candidate trajectory,
    predicted from where the load's centre of mass sits (Mohammadpour et al., IEEE Access 2022).
    With a load estimator, an ODE rigid-body simulator and the benchmarks that compare it with
    the general DWA.
  </description>
  <maintainer email="dev@energy-dwa.example">energy_dwa_local_planner developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <!-- ROS 1 (Debian 12 packages or a ROS Noetic install) -->
  <depend>roscpp</depend>
  <depend>std_msgs</depend>
  <depend>std_srvs</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>rosgraph_msgs</depend>
  <depend>diagnostic_msgs</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_geometry_msgs</depend>
  <depend>pluginlib</depend>
  <depend>dynamic_reconfigure</depend>
  <depend>actionlib</depend>
  <depend>actionlib_msgs</depend>
  <depend>move_base_msgs</depend>
  <build_depend>message_generation</build_depend>
  <exec_depend>message_runtime</exec_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>roslaunch</exec_depend>

  <!-- The nav_core plugin is built only where these are found (ROS Noetic); Debian 12 has none. -->
  <depend>nav_core</depend>
  <depend>costmap_2d</depend>

  <!-- System libraries (Debian 12 package names in deps/debian-packages.txt) -->
  <depend>eigen</depend>
  <depend>yaml-cpp</depend>
  <depend>openssl</depend>
  <depend>libode-dev</depend>
  <depend>libopencv-dev</depend>
  <depend>octomap</depend>
  <depend>lcm</depend>
  <depend>glib</depend>

  <test_depend>rostest</test_depend>
  <test_depend>rosunit</test_depend>
  <test_depend>gtest</test_depend>

  <!-- Python tools: training, reports, plots -->
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-pytorch-pip</exec_depend>

  <export>
    <nav_core plugin="${prefix}/plugins/energy_dwa_local_planner.xml"/>
  </export>
</package>
