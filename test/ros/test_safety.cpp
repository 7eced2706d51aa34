// rostests of planner_node's and sim_node's safety behaviour (issue 16): goals it must refuse,
// a simulator reset in the middle of a goal, and a simulator that dies under a moving SGV.
// navigation_safety.test runs the Goals and Reset cases, navigation_dead_sim.test the DeadSim one
// (it kills sim_node: its launch does not make sim_node required), navigation_progress.test the
// Progress one (with progress_timeout_s 2).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <thread>
#include <vector>

#include <actionlib/client/simple_action_client.h>
#include <geometry_msgs/Twist.h>
#include <gtest/gtest.h>
#include <move_base_msgs/MoveBaseAction.h>
#include <ros/master.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <std_srvs/Trigger.h>
#include <xmlrpcpp/XmlRpcClient.h>

#include "../support/master_lookup.hpp"
#include "energy_dwa_local_planner/GetGroundTruth.h"
#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/ros/conversions.hpp"
#include "energy_dwa_local_planner/map/occupancy_map.hpp"
#include "energy_dwa_local_planner/map/scenario.hpp"

namespace {

using Client = actionlib::SimpleActionClient<move_base_msgs::MoveBaseAction>;
using State = actionlib::SimpleClientGoalState;

edwa::Scenario scenario() {
  std::string world = "obstacle";
  ros::NodeHandle().getParam("test_world", world);
  return edwa::loadScenario(edwa::scenarioPath(world), edwa::loadSgvConfig(edwa::defaultSgvConfigPath()));
}

move_base_msgs::MoveBaseGoal goalAt(const edwa::Pose2D& p, const std::string& frame = "map") {
  move_base_msgs::MoveBaseGoal g;
  g.target_pose.header.frame_id = frame;
  g.target_pose.header.stamp = ros::Time(0);
  g.target_pose.pose = edwa::ros_conv::toPose(p);
  return g;
}

// Waits on wall time (the sim clock may stop) until the goal is done; false on timeout.
bool waitDone(Client& c, double wall_s) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(wall_s);
  while (std::chrono::steady_clock::now() < until) {
    if (c.getState().isDone()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return c.getState().isDone();
}

// Simulated time as /clock last said, and the wall time it said it.
struct ClockWatch {
  std::mutex m;
  double sim_s = 0.0;
  void on(const rosgraph_msgs::Clock::ConstPtr& c) {
    std::lock_guard<std::mutex> lock(m);
    sim_s = c->clock.toSec();
  }
  double now() {
    std::lock_guard<std::mutex> lock(m);
    return sim_s;
  }
};

void waitSim(ClockWatch& clock, double sim_s, double wall_limit_s) {
  const double until = clock.now() + sim_s;
  const auto limit = std::chrono::steady_clock::now() + std::chrono::duration<double>(wall_limit_s);
  while (clock.now() < until && std::chrono::steady_clock::now() < limit)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
}

TEST(Goals, AGoalInAWallOffTheMapOrInAnUnknownFrameIsRejectedAtOnceWithTheReason) {
  const edwa::Scenario sc = scenario();
  const edwa::OccupancyMap map = edwa::OccupancyMap::load(sc.map_path);
  Client client("move_base", true);
  ASSERT_TRUE(client.waitForServer(ros::Duration(30.0)));
  ros::Duration(2.0).sleep();  // planner_node has the latched map by now
  // Halfway along the hall, so close to its top wall that the body covers the wall's cells but
  // stays inside the map.
  const edwa::VehicleSpec& v = edwa::loadSgvConfig(edwa::defaultSgvConfigPath()).vehicle(sc.vehicle);
  const double wall_x = map.originX() + 0.5 * map.width() * map.resolution();
  const double wall_y = map.originY() + map.height() * map.resolution() - 0.5 * v.body_width_m - 0.02;
  ASSERT_TRUE(map.occupiedAt(wall_x, wall_y + 0.5 * v.body_width_m));
  const auto rejected = [&](const move_base_msgs::MoveBaseGoal& g, const std::string& fragment) {
    client.sendGoal(g);
    ASSERT_TRUE(waitDone(client, 5.0)) << "not ended within 5 s: " << fragment;
    EXPECT_EQ(client.getState(), State::ABORTED) << client.getState().getText();
    const std::string text = client.getState().getText();
    EXPECT_EQ(text.rfind("goal rejected: ", 0), 0u) << text;
    EXPECT_NE(text.find(fragment), std::string::npos) << text;
    std::printf("rejected: %s\n", text.c_str());
  };
  rejected(goalAt({wall_x, wall_y, 0.0}), "the body covers the occupied map cell");
  rejected(goalAt({1e7, 0.0, 0.0}), "the body reaches outside the map");  // was a 9.6 GB plan, bad_alloc
  rejected(goalAt(sc.sections.front().goal, "nowhere"), "target_pose.header.frame_id = 'nowhere'");
  // A goal in odom (sim_node's odometry starts at the start pose) is transformed and driven.
  client.sendGoal(goalAt({1.5, 0.0, 0.0}, "odom"));
  ros::Duration(0.5).sleep();
  EXPECT_EQ(client.getState(), State::ACTIVE) << client.getState().getText();
  client.cancelGoal();
  ASSERT_TRUE(waitDone(client, 5.0));
}

TEST(Reset, AResetMidGoalRestartsThePacingAndTheNextGoalEndsAtItsGoal) {
  ros::NodeHandle nh;
  const edwa::Scenario sc = scenario();
  const edwa::Section& a = sc.sections.front();
  double rate = 0.0;
  ASSERT_TRUE(nh.getParam("/sim_node/realtime_factor", rate));
  ClockWatch clock;
  ros::Subscriber clock_sub = nh.subscribe("/clock", 10, &ClockWatch::on, &clock);
  Client client("move_base", true);
  ASSERT_TRUE(client.waitForServer(ros::Duration(30.0)));
  ros::ServiceClient reset = nh.serviceClient<std_srvs::Trigger>("sgv/reset");
  ros::ServiceClient truth = nh.serviceClient<energy_dwa_local_planner::GetGroundTruth>("sgv/get_ground_truth");
  ASSERT_TRUE(reset.waitForExistence(ros::Duration(30.0)) && truth.waitForExistence(ros::Duration(30.0)));
  ros::Duration(1.0).sleep();
  client.sendGoal(goalAt(a.goal));
  waitSim(clock, 6.0, 30.0);  // well on the way
  energy_dwa_local_planner::GetGroundTruth before;
  ASSERT_TRUE(truth.call(before));
  EXPECT_GT(std::hypot(before.response.pose.x - sc.start.x_m, before.response.pose.y - sc.start.y_m), 1.0);
  std_srvs::Trigger t;
  ASSERT_TRUE(reset.call(t) && t.response.success);
  // Paced again at once: over 3 s of wall time, no more than `rate` x 3 s of sim time (with the
  // old anchors it ran unpaced, 14-23 x for ~40 s).
  const double s0 = clock.now();
  const auto w0 = std::chrono::steady_clock::now();
  std::this_thread::sleep_for(std::chrono::seconds(3));
  const double factor = (clock.now() - s0) / std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
  std::printf("after the reset: %.2f x real time (realtime_factor %.1f)\n", factor, rate);
  EXPECT_LT(factor, 1.15 * rate);
  EXPECT_GT(factor, 0.1 * rate);
  // The goal goes on from the start (planner_node saw the jump and planned again) and ends at
  // its goal; then, after a second reset, a second goal is driven the same way.
  const double length = a.routeLengthM(sc.start);
  const double limit_s = (length / 0.2 + 30.0) / std::max(rate, 0.5) + 30.0;  // wall
  for (int goal = 1; goal <= 2; ++goal) {
    if (goal == 2) {
      ASSERT_TRUE(reset.call(t) && t.response.success);
      ros::WallDuration(0.5).sleep();
      client.sendGoal(goalAt(a.goal));
    }
    ASSERT_TRUE(waitDone(client, limit_s)) << "goal " << goal << " never ended";
    EXPECT_EQ(client.getState(), State::SUCCEEDED) << "goal " << goal << ": " << client.getState().getText();
    energy_dwa_local_planner::GetGroundTruth after;
    ASSERT_TRUE(truth.call(after));
    const double off = std::hypot(after.response.pose.x - a.goal.x_m, after.response.pose.y - a.goal.y_m);
    EXPECT_LT(off, 0.2) << "goal " << goal << ": \"goal reached\" away from the goal";
    EXPECT_EQ(after.response.collisions, 0) << "goal " << goal;
    std::printf("goal %d after a reset: %s, %.3f m from the goal, %d collisions\n", goal, client.getState().toString().c_str(),
                off, after.response.collisions);
  }
}

TEST(Progress, AGoalInsideAnUnexpectedObstacleIsAbortedWhenItStopsProgressing) {
  const edwa::Scenario sc = scenario();
  ASSERT_FALSE(sc.obstacles.empty());
  const edwa::Obstacle& box = sc.obstacles.front();
  double timeout = 0.0;
  ros::NodeHandle().param("/planner_node/progress_timeout_s", timeout, 2.0);  // navigation_progress.test: 2
  Client client("move_base", true);
  ASSERT_TRUE(client.waitForServer(ros::Duration(30.0)));
  ros::Duration(1.0).sleep();
  const ros::Time t0 = ros::Time::now();
  client.sendGoal(goalAt({box.x_m, box.y_m, 0.0}));
  ASSERT_TRUE(waitDone(client, 60.0)) << "the goal inside the box never ended";
  const double took = (ros::Time::now() - t0).toSec();
  EXPECT_EQ(client.getState(), State::ABORTED) << client.getState().getText();
  const std::string text = client.getState().getText();
  EXPECT_EQ(text.rfind("aborted: no progress for " + edwa::formatNumber(timeout) + " s (progress_timeout_s)", 0), 0u) << text;
  std::printf("goal inside the box at (%.1f, %.1f): %s after %.1f s of sim time: '%s'\n", box.x_m, box.y_m,
              client.getState().toString().c_str(), took, text.c_str());
}

// Asks the master for `node`'s URI and calls its XML-RPC shutdown (what `rosnode kill` does).
bool killNode(const std::string& node) {
  std::string host;
  int port = 0;
  if (!edwa::test::lookupNode(node, host, port)) return false;
  XmlRpc::XmlRpcClient c(host.c_str(), port, "/");
  XmlRpc::XmlRpcValue a, r;
  a[0] = ros::this_node::getName();
  a[1] = "test_safety: the simulator dies";
  return c.execute("shutdown", a, r);
}

TEST(DeadSim, ADeadSimulatorGetsOneZeroCommandAndTheGoalIsAbortedWithTheReason) {
  ros::NodeHandle nh;
  const edwa::Scenario sc = scenario();
  ClockWatch clock;
  ros::Subscriber clock_sub = nh.subscribe("/clock", 10, &ClockWatch::on, &clock);
  std::mutex m;
  std::vector<std::pair<std::chrono::steady_clock::time_point, geometry_msgs::Twist>> cmds;
  ros::Subscriber cmd_sub = nh.subscribe<geometry_msgs::Twist>("cmd_vel", 100, [&](const geometry_msgs::Twist::ConstPtr& c) {
    std::lock_guard<std::mutex> lock(m);
    cmds.emplace_back(std::chrono::steady_clock::now(), *c);
  });
  Client client("move_base", true);
  ASSERT_TRUE(client.waitForServer(ros::Duration(30.0)));
  ros::Duration(1.0).sleep();
  client.sendGoal(goalAt(sc.sections.front().goal));
  waitSim(clock, 5.0, 30.0);
  {
    std::lock_guard<std::mutex> lock(m);
    ASSERT_FALSE(cmds.empty());
    EXPECT_GT(cmds.back().second.linear.x, 0.1) << "not driving before the simulator dies";
  }
  const auto killed = std::chrono::steady_clock::now();
  ASSERT_TRUE(killNode("/sim_node"));
  ASSERT_TRUE(waitDone(client, 10.0)) << "the goal stayed active after the simulator died";
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - killed).count();
  EXPECT_EQ(client.getState(), State::ABORTED) << client.getState().getText();
  const std::string text = client.getState().getText();
  EXPECT_NE(text.find("no odometry for"), std::string::npos) << text;
  EXPECT_NE(text.find("the simulator or the base driver is dead"), std::string::npos) << text;
  EXPECT_LT(took, 1.0 + 2.0 + 1.5);  // input_timeout_wall_s + no_valid_patience_s + slack
  std::this_thread::sleep_for(std::chrono::seconds(1));
  std::lock_guard<std::mutex> lock(m);
  // After the death: commands stop with exactly one zero (the last message), nothing after it.
  int after = 0, zeros = 0;
  for (const auto& [t, c] : cmds)
    if (t > killed + std::chrono::milliseconds(200)) ++after, zeros += c.linear.x == 0.0 && c.angular.z == 0.0;
  ASSERT_FALSE(cmds.empty());
  EXPECT_EQ(cmds.back().second.linear.x, 0.0);
  EXPECT_EQ(cmds.back().second.angular.z, 0.0);
  EXPECT_EQ(after, 1) << "expected one zero command after the simulator died";
  EXPECT_EQ(zeros, 1);
  std::printf("simulator killed: %d command(s) after, the last (%.3f, %.3f); goal %s after %.1f s: '%s'\n", after,
              cmds.back().second.linear.x, cmds.back().second.angular.z, client.getState().toString().c_str(), took,
              text.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_safety");
  ros::NodeHandle nh;
  ros::AsyncSpinner spinner(2);
  spinner.start();
  return RUN_ALL_TESTS();
}
