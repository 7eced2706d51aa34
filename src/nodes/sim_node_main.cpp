// sim_node: the ODE simulator as a ROS node. See include/energy_dwa_local_planner/ros/sim_node.hpp.
#include <ros/ros.h>

#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/ros/sim_node.hpp"

int main(int argc, char** argv) {
  ros::init(argc, argv, "sim_node");
  ros::NodeHandle nh, pnh("~");
  try {
    edwa::SimNode node(nh, pnh);
    return node.spin();
  } catch (const edwa::InvalidInput& err) {
    ROS_FATAL("sim_node: %s", err.what());
    return 2;
  }
}
