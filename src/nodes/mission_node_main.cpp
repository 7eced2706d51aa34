// mission_node: drives a scenario's sections through the ROS stack and reports them.
// See include/energy_dwa_local_planner/ros/mission_node.hpp.
#include <ros/ros.h>

#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/ros/mission_node.hpp"

int main(int argc, char** argv) {
  ros::init(argc, argv, "mission_node");
  ros::NodeHandle nh, pnh("~");
  ros::AsyncSpinner spinner(2);
  spinner.start();
  try {
    edwa::MissionNode node(nh, pnh);
    const int failed = node.run();
    ros::Duration(1.0).sleep();  // let the latched results reach late subscribers
    return failed == 0 ? 0 : 1;
  } catch (const edwa::InvalidInput& err) {
    ROS_FATAL("mission_node: %s", err.what());
    return 2;
  }
}
