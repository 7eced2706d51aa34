// planner_node: a move_base-style host for the energy-aware DWA. See ros/planner_node.hpp.
#include <ros/ros.h>

#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/ros/planner_node.hpp"

int main(int argc, char** argv) {
  ros::init(argc, argv, "planner_node");
  ros::NodeHandle nh, pnh("~");
  try {
    edwa::PlannerNode node(nh, pnh);
    ros::spin();
  } catch (const edwa::InvalidInput& err) {
    ROS_FATAL("planner_node: %s", err.what());
    return 2;
  }
  return 0;
}
