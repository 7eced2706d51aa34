#include <cmath>
#include <cstdio>

#include <actionlib/client/simple_action_client.h>
#include <gtest/gtest.h>
#include <move_base_msgs/MoveBaseAction.h>
#include <ros/ros.h>

#include "energy_dwa_local_planner/GetGroundTruth.h"
#include "energy_dwa_local_planner/LoadEstimate.h"
#include "energy_dwa_local_planner/ros/conversions.hpp"
#include "energy_dwa_local_planner/map/scenario.hpp"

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

// After the section: a goal beyond the hall's wall. planner_node must not drive at it for ever: it
// refuses it at once, with the reason (the SGV's body there would be off the map).
TEST(Navigation, AGoalBeyondAWallIsAbortedWithTheReasonInBoundedTime) {
  ros::NodeHandle nh;
  double x = 0.0, y = 0.0;
  ASSERT_TRUE(nh.getParam("test_unreachable_x", x) && nh.getParam("test_unreachable_y", y))
      << "test_unreachable_x/_y not set (navigation_obstacle.test sets them; other worlds filter this test out)";
  actionlib::SimpleActionClient<move_base_msgs::MoveBaseAction> client("move_base", true);
  ASSERT_TRUE(client.waitForServer(ros::Duration(30.0))) << "no move_base action server";
  move_base_msgs::MoveBaseGoal goal;
  goal.target_pose.header.frame_id = "map";
  goal.target_pose.header.stamp = ros::Time::now();
  goal.target_pose.pose = edwa::ros_conv::toPose({x, y, -M_PI / 2});
  const ros::Time t0 = ros::Time::now();
  client.sendGoal(goal);
  ASSERT_TRUE(client.waitForResult(ros::Duration(40.0))) << "still driving after 40 s of sim time";
  const double took = (ros::Time::now() - t0).toSec();
  EXPECT_EQ(client.getState(), actionlib::SimpleClientGoalState::ABORTED) << client.getState().getText();
  const std::string text = client.getState().getText();
  // Beyond the hall's wall is off the map: refused at once, where the SGV cannot stand (before
  // issue 16 it drove at the wall and aborted after failing for 2 s).
  EXPECT_EQ(text.rfind("goal rejected: goal = (", 0), 0u) << text;
  EXPECT_NE(text.find("the body reaches outside the map"), std::string::npos) << text;
  EXPECT_LT(took, 1.0);
  std::printf("goal (%.1f, %.1f) beyond the wall: %s '%s' after %.1f s of sim time\n", x, y, client.getState().toString().c_str(),
              text.c_str(), took);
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
