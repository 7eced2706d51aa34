#include <cmath>
#include <string>

#include <gtest/gtest.h>
#include <geometry_msgs/Twist.h>
#include <ros/ros.h>

#include "energy_dwa_local_planner/GetGroundTruth.h"
#include "energy_dwa_local_planner/LoadEstimate.h"
#include "energy_dwa_local_planner/SetLoads.h"

namespace {

using energy_dwa_local_planner::BoxLoad;

TEST(EstimatorNode, EstimateAfterSetLoadsAgreesWithGroundTruth) {
  ros::NodeHandle nh;
  energy_dwa_local_planner::LoadEstimate estimate;
  int estimates = 0;
  ros::Time loads_set;
  ros::Subscriber sub = nh.subscribe<energy_dwa_local_planner::LoadEstimate>(
      "load_estimate", 5, [&](const energy_dwa_local_planner::LoadEstimate::ConstPtr& m) {
        if (!loads_set.isZero() && m->header.stamp > loads_set) estimate = *m, ++estimates;
      });
  ros::ServiceClient set = nh.serviceClient<energy_dwa_local_planner::SetLoads>("sgv/set_loads");
  ros::ServiceClient truth = nh.serviceClient<energy_dwa_local_planner::GetGroundTruth>("sgv/get_ground_truth");
  ASSERT_TRUE(set.waitForExistence(ros::Duration(20.0)));
  // estimator_node up (its ~estimate service is advertised after its subscriptions): a node still
  // starting when the SGV moves never sees the motion's start (on a busy machine it did not).
  ASSERT_TRUE(ros::service::waitForService("estimator_node/estimate", ros::Duration(20.0)));
  const ros::WallTime clock_wait = ros::WallTime::now() + ros::WallDuration(20.0);
  while (ros::ok() && ros::Time::now().toSec() < 0.2 && ros::WallTime::now() < clock_wait) {  // sim time is running
    ros::spinOnce();
    ros::WallDuration(0.01).sleep();
  }
  ASSERT_GT(ros::Time::now().toSec(), 0.0) << "no /clock";
  // (A latched estimate from start-up may exist; only estimates newer than the set-loads call count.)
  // Four containers stacked on the right, forward of the axle.
  energy_dwa_local_planner::SetLoads call;
  for (int k = 0; k < 4; ++k) {
    BoxLoad b;
    b.preset = "table5_container";
    b.x_m = 0.25;
    b.y_m = -0.2;
    b.z_m = 0.09 + 0.18 * k;
    call.request.loads.push_back(b);
  }
  ASSERT_TRUE(set.call(call) && call.response.success) << call.response.message;
  loads_set = ros::Time::now();
  // The standard start manoeuvre, a command every 20 ms of sim time (whatever the wall clock
  // does): 0.6 m/s, a gentle S-turn from 1 s. The wall-time limit only guards against a hang.
  ros::Publisher cmd = nh.advertise<geometry_msgs::Twist>("cmd_vel", 5);
  const ros::WallTime connect_by = ros::WallTime::now() + ros::WallDuration(20.0);
  while (ros::ok() && cmd.getNumSubscribers() == 0 && ros::WallTime::now() < connect_by) ros::WallDuration(0.002).sleep();
  ASSERT_GT(cmd.getNumSubscribers(), 0u) << "sim_node never subscribed to cmd_vel";
  const ros::Time t0 = ros::Time::now();
  ros::Time next = t0;
  const ros::WallTime give_up = ros::WallTime::now() + ros::WallDuration(100.0);  // rostest's limit is 120 s
  while (ros::ok() && estimates == 0 && (ros::Time::now() - t0).toSec() < 30.0 && ros::WallTime::now() < give_up) {
    const ros::Time now = ros::Time::now();
    if (now >= next) {
      const double t = (now - t0).toSec();
      geometry_msgs::Twist c;
      c.linear.x = 0.6;
      c.angular.z = t < 1.0 ? 0.0 : 0.35 * std::sin(2.0 * M_PI * (t - 1.0) / 2.5);
      cmd.publish(c);
      next += ros::Duration(0.02);
    }
    ros::spinOnce();
    ros::WallDuration(0.001).sleep();
  }
  ASSERT_GT(estimates, 0) << "no estimate within 30 s of sim time (" << (ros::Time::now() - t0).toSec() << " s ran)";
  EXPECT_LE(estimate.window_s, 6.5);  // within the window (timeout 6 s of motion)
  energy_dwa_local_planner::GetGroundTruth gt;
  ASSERT_TRUE(truth.call(gt));
  EXPECT_NEAR(estimate.mass_kg, gt.response.mass_kg, 0.03 * gt.response.mass_kg);
  EXPECT_NEAR(estimate.com_y_m, gt.response.com_y_m, 0.02);
  EXPECT_TRUE(estimate.com_x_identified) << estimate.status;
  EXPECT_NEAR(estimate.com_x_m, gt.response.com_x_m, 0.03);
  std::string method;  // the method estimator_node was started with (the .test file's ~method)
  ros::NodeHandle("~").param<std::string>("method", method, "least_squares");
  EXPECT_EQ(estimate.method, method);
  EXPECT_NE(estimate.quality, energy_dwa_local_planner::LoadEstimate::QUALITY_BAD) << estimate.status;
  std::printf("loads set at t %.3f s, first command at t %.3f s, estimate stamped t %.3f s\n", loads_set.toSec(),
              t0.toSec(), estimate.header.stamp.toSec());
  std::printf("estimate m %.1f (truth %.1f) r_x %.3f (%.3f) r_y %.3f (%.3f) after %.2f s: %s\n", estimate.mass_kg,
              gt.response.mass_kg, estimate.com_x_m, gt.response.com_x_m, estimate.com_y_m, gt.response.com_y_m,
              estimate.window_s, estimate.status.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_estimator_node");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
