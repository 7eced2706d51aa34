#include <cmath>

#include <actionlib/client/simple_action_client.h>
#include <gtest/gtest.h>
#include <move_base_msgs/MoveBaseAction.h>
#include <ros/ros.h>

#include "energy_dwa_local_planner/GetGroundTruth.h"
#include "energy_dwa_local_planner/LoadEstimate.h"
#include "energy_dwa_local_planner/ros/conversions.hpp"
#include "energy_dwa_local_planner/sim/scenario.hpp"

namespace {

TEST(Navigation, ReachesSectionAGoalWithoutCollision) {
  ros::NodeHandle nh;
  std::string world;
  ASSERT_TRUE(nh.getParam("test_world", world));
  const edwa::SgvConfig sgv = edwa::loadSgvConfig(edwa::defaultSgvConfigPath());
  const edwa::Scenario sc = edwa::loadScenario(edwa::scenarioPath(world), sgv);
  const edwa::Section& a = sc.sections.front();
  actionlib::SimpleActionClient<move_base_msgs::MoveBaseAction> client("move_base", true);
  ASSERT_TRUE(client.waitForServer(ros::Duration(30.0))) << "no move_base action server";
  ros::ServiceClient truth = nh.serviceClient<energy_dwa_local_planner::GetGroundTruth>("sgv/get_ground_truth");
  ASSERT_TRUE(truth.waitForExistence(ros::Duration(30.0)));
  int estimates = 0;
  ros::Subscriber sub = nh.subscribe<energy_dwa_local_planner::LoadEstimate>(
      "load_estimate", 2, [&](const energy_dwa_local_planner::LoadEstimate::ConstPtr&) { ++estimates; });
  move_base_msgs::MoveBaseGoal goal;
  goal.target_pose.header.frame_id = "map";
  goal.target_pose.header.stamp = ros::Time::now();
  goal.target_pose.pose = edwa::ros_conv::toPose(a.goal);
  client.sendGoal(goal);
  const double length = a.routeLengthM(sc.start);
  ASSERT_TRUE(client.waitForResult(ros::Duration(length / 0.2 + 30.0))) << "no result";  // sim time
  EXPECT_EQ(client.getState(), actionlib::SimpleClientGoalState::SUCCEEDED) << client.getState().getText();
  energy_dwa_local_planner::GetGroundTruth gt;
  ASSERT_TRUE(truth.call(gt));
  EXPECT_EQ(gt.response.collisions, 0);
  EXPECT_LT(std::hypot(gt.response.pose.x - a.goal.x_m, gt.response.pose.y - a.goal.y_m), 0.2);
  ros::spinOnce();
  EXPECT_GE(estimates, 1) << "the estimator published nothing on the way";
  std::printf("%s: reached (%.2f, %.2f) in %.1f s of sim time, %.0f J, %d collisions\n", world.c_str(), gt.response.pose.x,
              gt.response.pose.y, gt.response.sim_time_s, gt.response.total_energy_j, gt.response.collisions);
}

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_navigation");
  ros::NodeHandle nh;
  ros::AsyncSpinner spinner(1);
  spinner.start();
  return RUN_ALL_TESTS();
}
