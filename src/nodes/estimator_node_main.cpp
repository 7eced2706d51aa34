// estimator_node: the load estimator as a ROS node. See include/energy_dwa_local_planner/ros/estimator_node.hpp.
#include <ros/ros.h>

#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/ros/estimator_node.hpp"

int main(int argc, char** argv) {
  ros::init(argc, argv, "estimator_node");
  ros::NodeHandle nh, pnh("~");
  try {
    edwa::EstimatorNode node(nh, pnh);
    ros::spin();
  } catch (const edwa::InvalidInput& err) {
    ROS_FATAL("estimator_node: %s", err.what());
    return 2;
  }
  return 0;
}
