// rostest (move_base_*.test): real move_base (ROS navigation, noetic) on this package's simulator,
// with EnergyDWAPlannerROS or dwa_local_planner as its local planner (launch/move_base_sim.launch).
// Sends the world's first section goal through move_base's action and checks that it ends
// SUCCEEDED at the goal with no collision. With ~reconfigure, it also changes energy_scale live
// through the plugin's dynamic_reconfigure server on the way and checks that the plugin took it.
#include <cmath>
#include <string>

#include <actionlib/client/simple_action_client.h>
#include <dynamic_reconfigure/Reconfigure.h>
#include <gtest/gtest.h>
#include <move_base_msgs/MoveBaseAction.h>
#include <ros/ros.h>

#include "energy_dwa_local_planner/GetGroundTruth.h"
#include "energy_dwa_local_planner/ros/conversions.hpp"
#include "energy_dwa_local_planner/sim/scenario.hpp"

namespace {

using MoveBaseClient = actionlib::SimpleActionClient<move_base_msgs::MoveBaseAction>;

// dynamic_reconfigure's set_parameters with one double; returns the value the server reports back.
bool reconfigureDouble(const std::string& server, const std::string& name, double value, double& reported) {
  dynamic_reconfigure::Reconfigure srv;
  dynamic_reconfigure::DoubleParameter p;
  p.name = name;
  p.value = value;
  srv.request.config.doubles.push_back(p);
  if (!ros::service::call(server + "/set_parameters", srv)) return false;
  for (const auto& d : srv.response.config.doubles)
    if (d.name == name) {
      reported = d.value;
      return true;
    }
  return false;
}

TEST(MoveBase, ReachesTheFirstSectionGoalWithoutCollision) {
  ros::NodeHandle nh, pnh("~");
  const std::string world = pnh.param<std::string>("world", "obstacle");
  const std::string planner = pnh.param<std::string>("planner_namespace", "/move_base/EnergyDWAPlannerROS");
  const bool reconfigure = pnh.param<bool>("reconfigure", false);
  const edwa::SgvConfig sgv = edwa::loadSgvConfig(edwa::defaultSgvConfigPath());
  const edwa::Scenario sc = edwa::loadScenario(edwa::scenarioPath(world), sgv);
  const edwa::Section& a = sc.sections.front();

  ros::ServiceClient truth = nh.serviceClient<energy_dwa_local_planner::GetGroundTruth>("sgv/get_ground_truth");
  ASSERT_TRUE(truth.waitForExistence(ros::Duration(60.0))) << "no simulator";
  MoveBaseClient client(nh, "move_base", true);
  // Wall time: simulated time runs freely until a controller drives.
  const ros::WallTime until = ros::WallTime::now() + ros::WallDuration(90.0);
  while (!client.isServerConnected() && ros::WallTime::now() < until) ros::WallDuration(0.05).sleep();
  ASSERT_TRUE(client.isServerConnected()) << "no move_base action server (did the local planner load?)";
  if (reconfigure) ASSERT_TRUE(ros::service::waitForService(planner + "/set_parameters", 30000));

  move_base_msgs::MoveBaseGoal goal;
  goal.target_pose.header.frame_id = "map";
  goal.target_pose.header.stamp = ros::Time::now();
  goal.target_pose.pose = edwa::ros_conv::toPose(a.goal);
  energy_dwa_local_planner::GetGroundTruth gt0, gt;
  ASSERT_TRUE(truth.call(gt0));
  client.sendGoal(goal);
  const double length = a.routeLengthM(sc.start);
  const ros::Time deadline = ros::Time::now() + ros::Duration(length / 0.3 + 30.0);  // sim time
  bool reconfigured = false;
  while (ros::ok() && ros::Time::now() < deadline && !client.waitForResult(ros::Duration(0.2))) {
    if (reconfigure && !reconfigured && truth.call(gt) && gt.response.pose.x - gt0.response.pose.x > 2.0) {
      // Halfway through the start of the route: a live change of δ, as rqt_reconfigure makes it.
      double reported = -1.0;
      ASSERT_TRUE(reconfigureDouble(planner, "energy_scale", 2.5, reported));
      EXPECT_DOUBLE_EQ(reported, 2.5);
      double on_server = -1.0;
      EXPECT_TRUE(nh.getParam(planner + "/energy_scale", on_server));
      EXPECT_DOUBLE_EQ(on_server, 2.5);
      reconfigured = true;
    }
  }
  ASSERT_TRUE(client.getState().isDone()) << "no result within the time limit; state " << client.getState().toString();
  EXPECT_EQ(client.getState(), actionlib::SimpleClientGoalState::SUCCEEDED) << client.getState().getText();
  ASSERT_TRUE(truth.call(gt));
  EXPECT_EQ(gt.response.collisions - gt0.response.collisions, 0);
  EXPECT_LT(std::hypot(gt.response.pose.x - a.goal.x_m, gt.response.pose.y - a.goal.y_m), 0.2);
  if (reconfigure) EXPECT_TRUE(reconfigured) << "the route ended before the reconfiguration point";
  std::printf("%s via %s: reached (%.2f, %.2f) in %.1f s of sim time, %.0f J, %d collisions\n", world.c_str(),
              planner.c_str(), gt.response.pose.x, gt.response.pose.y, gt.response.sim_time_s - gt0.response.sim_time_s,
              gt.response.total_energy_j - gt0.response.total_energy_j, gt.response.collisions);
}

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_move_base");
  ros::NodeHandle nh;
  ros::AsyncSpinner spinner(1);
  spinner.start();
  return RUN_ALL_TESTS();
}
