#include <cmath>
#include <map>
#include <string>

#include <gtest/gtest.h>
#include <geometry_msgs/Twist.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include "energy_dwa_local_planner/GetGroundTruth.h"
#include "energy_dwa_local_planner/LoadChanged.h"
#include "energy_dwa_local_planner/SetLoads.h"
#include "energy_dwa_local_planner/SgvPower.h"
#include "energy_dwa_local_planner/ros/conversions.hpp"

namespace {

using energy_dwa_local_planner::BoxLoad;

// Spins until `done()` or `timeout_wall_s` of wall time passed.
template <typename F>
bool spinUntil(F done, double timeout_wall_s) {
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(timeout_wall_s);
  while (ros::ok() && ros::WallTime::now() < end) {
    ros::spinOnce();
    if (done()) return true;
    ros::WallDuration(0.002).sleep();
  }
  return done();
}

// Spins for `sim_s` of simulated time.
void spinFor(double sim_s) {
  const ros::Time end = ros::Time::now() + ros::Duration(sim_s);
  spinUntil([&] { return ros::Time::now() >= end; }, 60.0);
}

struct Counts {
  std::map<std::string, int> n;
  void add(const std::string& topic) { ++n[topic]; }
};

class SimNodeTest : public ::testing::Test {
 protected:
  ros::NodeHandle nh;
  Counts counts;
  nav_msgs::Odometry last_odom, last_truth;
  energy_dwa_local_planner::LoadChanged last_loads;
  bool got_map = false;
  int map_width = 0;
  std::vector<ros::Subscriber> subs;

  void SetUp() override {
    ASSERT_TRUE(spinUntil([] { return ros::Time::now().toSec() > 0.1; }, 30.0)) << "no /clock from sim_node";
    subs.push_back(nh.subscribe<nav_msgs::Odometry>("odom", 100, [this](const nav_msgs::Odometry::ConstPtr& m) {
      counts.add("odom");
      last_odom = *m;
    }));
    subs.push_back(nh.subscribe<nav_msgs::Odometry>("sgv/ground_truth", 100, [this](const nav_msgs::Odometry::ConstPtr& m) {
      last_truth = *m;
    }));
    subs.push_back(nh.subscribe<sensor_msgs::JointState>("joint_states", 100, [this](const sensor_msgs::JointState::ConstPtr& m) {
      counts.add("joint_states");
      EXPECT_EQ(m->name.size(), 2u);
      EXPECT_EQ(m->effort.size(), 2u);
    }));
    subs.push_back(nh.subscribe<sensor_msgs::LaserScan>("scan", 10, [this](const sensor_msgs::LaserScan::ConstPtr& m) {
      counts.add("scan");
      EXPECT_EQ(m->header.frame_id, "laser");
      EXPECT_GT(m->ranges.size(), 100u);
    }));
    subs.push_back(nh.subscribe<energy_dwa_local_planner::SgvPower>("sgv/power", 10,
                                                                   [this](const energy_dwa_local_planner::SgvPower::ConstPtr& m) {
                                                                     counts.add("power");
                                                                     EXPECT_GE(m->total_energy_j, 0.0);
                                                                     EXPECT_EQ(m->breakdown.total_j, m->total_energy_j);
                                                                   }));
    subs.push_back(nh.subscribe<rosgraph_msgs::Clock>("/clock", 1000, [this](const rosgraph_msgs::Clock::ConstPtr&) {
      counts.add("clock");
    }));
    subs.push_back(nh.subscribe<nav_msgs::OccupancyGrid>("map", 1, [this](const nav_msgs::OccupancyGrid::ConstPtr& m) {
      got_map = true;
      map_width = static_cast<int>(m->info.width);
    }));
    subs.push_back(nh.subscribe<energy_dwa_local_planner::LoadChanged>(
        "sgv/load_changed", 5, [this](const energy_dwa_local_planner::LoadChanged::ConstPtr& m) { last_loads = *m; }));
  }
};

TEST_F(SimNodeTest, PublishesEveryTopicAtItsRate) {
  // Connected: every subscription has its publisher and has heard from it once.
  ASSERT_TRUE(spinUntil([&] {
    for (const auto& sub : subs)
      if (sub.getNumPublishers() == 0) return false;
    for (const char* topic : {"odom", "joint_states", "scan", "power", "clock"})
      if (counts.n[topic] == 0) return false;
    return got_map;
  }, 30.0)) << "sim_node's topics never all connected";
  counts.n.clear();
  spinFor(2.0);
  EXPECT_NEAR(counts.n["odom"], 100, 15);          // 50 Hz
  EXPECT_NEAR(counts.n["joint_states"], 100, 15);  // 50 Hz
  EXPECT_NEAR(counts.n["scan"], 20, 4);            // 10 Hz
  EXPECT_NEAR(counts.n["power"], 20, 4);           // 10 Hz
  EXPECT_NEAR(counts.n["clock"], 400, 60);         // 200 Hz
  EXPECT_TRUE(got_map);
  EXPECT_GT(map_width, 100);
}

TEST_F(SimNodeTest, TfAgreesWithOdomAndGroundTruth) {
  tf2_ros::Buffer buffer;
  tf2_ros::TransformListener listener(buffer);
  geometry_msgs::Twist cmd;
  cmd.linear.x = 0.4;
  cmd.angular.z = 0.2;
  ros::Publisher pub = nh.advertise<geometry_msgs::Twist>("cmd_vel", 1);
  ASSERT_TRUE(spinUntil([&] { return pub.getNumSubscribers() > 0; }, 30.0)) << "sim_node never subscribed to cmd_vel";
  for (int i = 0; i < 40; ++i) {  // drive for a while so the poses are not trivial
    pub.publish(cmd);
    spinFor(0.05);
  }
  const nav_msgs::Odometry odom = last_odom;
  ASSERT_GT(odom.header.stamp.toSec(), 0.0);
  std::string error;
  ASSERT_TRUE(buffer.canTransform("odom", "base_link", odom.header.stamp, ros::Duration(5.0), &error)) << error;
  const auto t = buffer.lookupTransform("odom", "base_link", odom.header.stamp);
  EXPECT_NEAR(t.transform.translation.x, odom.pose.pose.position.x, 1e-9);
  EXPECT_NEAR(t.transform.translation.y, odom.pose.pose.position.y, 1e-9);
  EXPECT_NEAR(t.transform.rotation.z, odom.pose.pose.orientation.z, 1e-9);
  EXPECT_GT(std::hypot(odom.pose.pose.position.x, odom.pose.pose.position.y), 0.2);
  // map → base_link through map → odom is the ground truth.
  const nav_msgs::Odometry truth = last_truth;
  ASSERT_TRUE(buffer.canTransform("map", "base_link", truth.header.stamp, ros::Duration(5.0), &error)) << error;
  const auto m = buffer.lookupTransform("map", "base_link", truth.header.stamp);
  EXPECT_NEAR(m.transform.translation.x, truth.pose.pose.position.x, 1e-6);
  EXPECT_NEAR(m.transform.translation.y, truth.pose.pose.position.y, 1e-6);
  ASSERT_TRUE(buffer.canTransform("base_link", "laser", ros::Time(0), ros::Duration(5.0), &error)) << error;
}

// The energy breakdown through the ground-truth service: in step with its total, the named buckets
// add up to it within 0.5 %, and over an interval of driving (the difference of two calls) the
// idle draw is 2 × 10 W of simulated time.
TEST_F(SimNodeTest, GroundTruthCarriesTheEnergyBreakdown) {
  ros::ServiceClient truth = nh.serviceClient<energy_dwa_local_planner::GetGroundTruth>("sgv/get_ground_truth");
  ASSERT_TRUE(truth.waitForExistence(ros::Duration(10.0)));
  ros::Publisher pub = nh.advertise<geometry_msgs::Twist>("cmd_vel", 1);
  energy_dwa_local_planner::GetGroundTruth a, b;
  ASSERT_TRUE(truth.call(a));
  geometry_msgs::Twist cmd;
  cmd.linear.x = 0.4;
  cmd.angular.z = 0.3;
  for (int i = 0; i < 40; ++i) {
    pub.publish(cmd);
    spinFor(0.05);
  }
  ASSERT_TRUE(truth.call(b));
  for (const auto* r : {&a.response, &b.response}) {
    EXPECT_TRUE(r->breakdown.itemised);
    EXPECT_EQ(r->breakdown.total_j, r->total_energy_j);
    EXPECT_NEAR(r->breakdown.electrical_right_j + r->breakdown.electrical_left_j, r->total_energy_j, 1e-9 * r->total_energy_j);
  }
  const edwa::EnergyBreakdown d =
      edwa::ros_conv::fromMsg(b.response.breakdown) - edwa::ros_conv::fromMsg(a.response.breakdown);
  EXPECT_NEAR(d.total_j, b.response.total_energy_j - a.response.total_energy_j, 1e-9 * b.response.total_energy_j);
  EXPECT_GT(d.total_j, 0.0);
  EXPECT_LT(std::abs(d.total_j - d.namedSumJ()), 0.005 * d.total_j);
  EXPECT_NEAR(d.idle_j.sum(), 20.0 * (b.response.sim_time_s - a.response.sim_time_s), 0.05);
  EXPECT_GT(d.caster_rolling_j, 0.0);
  EXPECT_GT(d.turning_j, 0.0);  // it turned
}

TEST_F(SimNodeTest, SetLoadsChangesThePublishedTotalMass) {
  ros::ServiceClient set = nh.serviceClient<energy_dwa_local_planner::SetLoads>("sgv/set_loads");
  ros::ServiceClient truth = nh.serviceClient<energy_dwa_local_planner::GetGroundTruth>("sgv/get_ground_truth");
  ASSERT_TRUE(set.waitForExistence(ros::Duration(10.0)));
  energy_dwa_local_planner::SetLoads call;
  for (int k = 0; k < 3; ++k) {
    BoxLoad b;
    b.preset = "table5_container";
    b.x_m = 0.3;
    b.y_m = -0.15;
    b.z_m = 0.09 + 0.18 * k;
    call.request.loads.push_back(b);
  }
  ASSERT_TRUE(set.call(call));
  EXPECT_TRUE(call.response.success) << call.response.message;
  EXPECT_NEAR(call.response.total_mass_kg, 82.0 + 3 * 18.5, 1e-9);
  energy_dwa_local_planner::GetGroundTruth gt;
  ASSERT_TRUE(truth.call(gt));
  EXPECT_NEAR(gt.response.mass_kg, 137.5, 1e-9);
  EXPECT_NEAR(gt.response.com_y_m, (82.0 * -0.02 + 55.5 * -0.15) / 137.5, 1e-9);  // table4_sgv: CoM_i y -2 cm
  ASSERT_TRUE(spinUntil([&] { return std::abs(last_loads.total_mass_kg - 137.5) < 1e-9; }, 10.0))
      << "no load_changed event with the new mass";
  EXPECT_EQ(last_loads.loads.size(), 3u);

  // An invalid set (off the deck) is rejected, says why, and changes nothing.
  call.request.loads[0].x_m = 0.9;
  ASSERT_TRUE(set.call(call));
  EXPECT_FALSE(call.response.success);
  EXPECT_NE(call.response.message.find("loads[0].x_m = 0.9"), std::string::npos) << call.response.message;
  ASSERT_TRUE(truth.call(gt));
  EXPECT_NEAR(gt.response.mass_kg, 137.5, 1e-9);
}

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_sim_node");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
