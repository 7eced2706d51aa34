// The plugin's whole cycle as move_base runs it, without move_base (issue 15, item 1): the plugin
// is loaded through pluginlib as nav_core::BaseLocalPlanner, on a real costmap_2d::Costmap2DROS
// (rolling window, obstacle layer fed a scan with a wall ahead, inflation), with a plan and
// odometry; then computeVelocityCommands must not allocate on the calling thread once warm, with
// each energy predictor (physics and mlp), and every command must be finite and move.
//
// Counted: every heap allocation of move_base's controller thread during the call (the plugin's
// pose lookup through costmap_2d and tf2, the costmap copy, the planner, the progress monitor and
// the publishing with nobody listening). Not counted: the costmap's own update thread and the
// odometry callback (roscpp's spinner threads), which run per message and per map update, not per
// cycle. With an RViz subscriber the debug topics allocate their messages (roscpp serialises
// into a new buffer per message); nobody subscribes here, as in a fleet.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <costmap_2d/costmap_2d_ros.h>
#include <geometry_msgs/TransformStamped.h>
#include <gtest/gtest.h>
#include <nav_core/base_local_planner.h>
#include <nav_msgs/Odometry.h>
#include <pluginlib/class_loader.hpp>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2/LinearMath/Quaternion.h>
#include <tf2_ros/buffer.h>

#include "../support/allocation_counter.hpp"

namespace {

geometry_msgs::TransformStamped staticTransform(const std::string& parent, const std::string& child, double x, double y) {
  geometry_msgs::TransformStamped t;
  t.header.frame_id = parent;
  t.child_frame_id = child;
  t.transform.translation.x = x;
  t.transform.translation.y = y;
  t.transform.rotation.w = 1.0;
  return t;
}

// A plan in map from the robot at (0, 0) ahead and to the left, 5 cm apart.
std::vector<geometry_msgs::PoseStamped> plan() {
  std::vector<geometry_msgs::PoseStamped> out;
  for (int i = 0; i <= 100; ++i) {
    const double s = 0.05 * i, y = 0.6 * (1.0 - std::cos(s / 5.0 * M_PI)) / 2.0;
    geometry_msgs::PoseStamped p;
    p.header.frame_id = "map";
    p.pose.position.x = s;
    p.pose.position.y = y;
    tf2::Quaternion q;
    q.setRPY(0, 0, std::atan2(0.6 * M_PI / 10.0 * std::sin(s / 5.0 * M_PI), 1.0));
    p.pose.orientation.x = q.x(), p.pose.orientation.y = q.y(), p.pose.orientation.z = q.z(), p.pose.orientation.w = q.w();
    out.push_back(p);
  }
  return out;
}

class PluginCycle : public ::testing::TestWithParam<std::string> {};

TEST_P(PluginCycle, DoesNotAllocateOnMoveBasesThreadOnceWarm) {
  const std::string predictor = GetParam();
  ros::NodeHandle nh, pnh("~");
  // config/move_base_energy_dwa.yaml's EnergyDWAPlannerROS block (plugin_cycle.test), this predictor.
  pnh.setParam("EnergyDWAPlannerROS/energy_predictor", predictor);
  tf2_ros::Buffer tf(ros::Duration(10.0));
  tf.setUsingDedicatedThread(true);  // as a TransformListener's buffer (move_base's): lookups may wait
  // Static transforms: the robot stands at the odom origin, odom at the map's; the scan is in base_link.
  tf.setTransform(staticTransform("map", "odom", 0.0, 0.0), "test", true);
  tf.setTransform(staticTransform("odom", "base_link", 0.0, 0.0), "test", true);

  ros::Publisher odom_pub = nh.advertise<nav_msgs::Odometry>("odom", 10);
  ros::Publisher scan_pub = nh.advertise<sensor_msgs::LaserScan>("scan", 10);
  auto publish_inputs = [&] {
    nav_msgs::Odometry odom;
    odom.header.stamp = ros::Time::now();
    odom.header.frame_id = "odom";
    odom.child_frame_id = "base_link";
    odom.pose.pose.orientation.w = 1.0;
    odom.twist.twist.linear.x = 0.3;  // as if it were driving
    odom_pub.publish(odom);
    sensor_msgs::LaserScan scan;  // a wall 2 m ahead of base_link (1.2 m ahead of the front), 0.8 m wide
    scan.header.stamp = ros::Time::now();
    scan.header.frame_id = "base_link";
    scan.angle_min = -0.2f;
    scan.angle_max = 0.2f;
    scan.angle_increment = 0.01f;
    scan.range_min = 0.1f;
    scan.range_max = 8.0f;
    for (float a = scan.angle_min; a <= scan.angle_max + 1e-6f; a += scan.angle_increment)
      scan.ranges.push_back(2.0f / std::cos(a));
    scan_pub.publish(scan);
  };

  costmap_2d::Costmap2DROS costmap("local_costmap", tf);
  costmap.start();
  pluginlib::ClassLoader<nav_core::BaseLocalPlanner> loader("nav_core", "nav_core::BaseLocalPlanner");
  boost::shared_ptr<nav_core::BaseLocalPlanner> planner =
      loader.createInstance("energy_dwa_local_planner/EnergyDWAPlannerROS");
  planner->initialize("EnergyDWAPlannerROS", &tf, &costmap);

  // Wait for subscribers both ways and for the wall to be in the costmap.
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  unsigned char wall = 0;
  while (std::chrono::steady_clock::now() < until && (wall < costmap_2d::INSCRIBED_INFLATED_OBSTACLE)) {
    publish_inputs();
    ros::WallDuration(0.05).sleep();
    unsigned int mx = 0, my = 0;
    if (costmap.getCostmap()->worldToMap(2.02, 0.0, mx, my)) wall = costmap.getCostmap()->getCost(mx, my);
  }
  ASSERT_GE(wall, costmap_2d::INSCRIBED_INFLATED_OBSTACLE) << "the scan's wall never reached the local costmap";
  ASSERT_TRUE(planner->setPlan(plan()));

  geometry_msgs::Twist cmd;
  for (int i = 0; i < 20; ++i) {  // warm: first-cycle buffers, the costmap copy's size
    publish_inputs();
    ASSERT_TRUE(planner->computeVelocityCommands(cmd)) << "warm-up cycle " << i;
  }
  const int cycles = pnh.param("cycles", 200);
  std::size_t allocations = 0;
  int moving = 0, nonfinite = 0, failed = 0;
  std::vector<double> ms;
  ms.reserve(cycles);
  for (int i = 0; i < cycles; ++i) {
    if (i % 5 == 0) publish_inputs();  // odometry stays fresh (the callbacks run on the spinner's threads)
    const auto t0 = std::chrono::steady_clock::now();
    const std::size_t before = g_allocations;
    const bool ok = planner->computeVelocityCommands(cmd);
    allocations += g_allocations - before;
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    failed += !ok;
    nonfinite += !std::isfinite(cmd.linear.x) || !std::isfinite(cmd.angular.z);
    moving += ok && cmd.linear.x > 0.05;
  }
  std::sort(ms.begin(), ms.end());
  std::printf("plugin cycle (%s): %d cycles, %zu allocations on the calling thread, %d failed, %d moving; "
              "median %.2f ms, p99 %.2f ms (not asserted)\n",
              predictor.c_str(), cycles, allocations, failed, moving, ms[ms.size() / 2], ms[ms.size() * 99 / 100]);
  EXPECT_EQ(allocations, 0u) << "computeVelocityCommands allocated " << allocations << " times in " << cycles << " cycles";
  EXPECT_EQ(failed, 0);
  EXPECT_EQ(nonfinite, 0);
  EXPECT_EQ(moving, cycles) << "the plan leads on past the wall's side: every command should move";
}

INSTANTIATE_TEST_SUITE_P(Predictors, PluginCycle, ::testing::Values("physics", "mlp"));

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_plugin_cycle");
  ros::AsyncSpinner spinner(2);
  spinner.start();
  const int rc = RUN_ALL_TESTS();
  spinner.stop();
  ros::shutdown();
  return rc;
}
