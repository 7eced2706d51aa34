// estimator_node starts a new estimate at the load change's stamp, not when its message is
// handled (estimator_replay.test). This test is the robot: it publishes /clock, odometry and
// joint_states at 50 Hz of a start from standstill at t = 1 s, and sends the load change only
// later, stamped before the motion. estimator_node (mlp_window, whose window must begin at
// standstill) must estimate from the motion's first samples; a load change stamped when the
// SGV is already moving must give no estimate, with the reason on /diagnostics.
#include <cmath>
#include <string>

#include <diagnostic_msgs/DiagnosticArray.h>
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/JointState.h>

#include "energy_dwa_local_planner/LoadChanged.h"
#include "energy_dwa_local_planner/LoadEstimate.h"

namespace {

constexpr double kPeriodS = 0.02;
constexpr double kMotionStartS = 1.0;

class FakeRobot {
 public:
  // Counts the estimates stamped after `after_s` (load_estimate is latched: an earlier test's stays).
  explicit FakeRobot(double after_s) : after_s_(after_s) {
    clock_ = nh_.advertise<rosgraph_msgs::Clock>("/clock", 10);
    odom_ = nh_.advertise<nav_msgs::Odometry>("odom", 50);
    joints_ = nh_.advertise<sensor_msgs::JointState>("joint_states", 50);
    loads_ = nh_.advertise<energy_dwa_local_planner::LoadChanged>("sgv/load_changed", 1, true);
    estimates_ = nh_.subscribe<energy_dwa_local_planner::LoadEstimate>(
        "load_estimate", 5, [this](const energy_dwa_local_planner::LoadEstimate::ConstPtr& m) {
          if (m->header.stamp.toSec() > after_s_) last_ = *m, ++count_;
        });
    diagnostics_ = nh_.subscribe<diagnostic_msgs::DiagnosticArray>(
        "/diagnostics", 5, [this](const diagnostic_msgs::DiagnosticArray::ConstPtr& m) {
          for (const auto& s : m->status) status_ = s.message;
        });
  }
  bool connected() const {
    return odom_.getNumSubscribers() > 0 && joints_.getNumSubscribers() > 0 && loads_.getNumSubscribers() > 0;
  }
  // One 50 Hz tick at t: the clock, then odometry and joint efforts of the same stamp. Speed ramps
  // from 0 at kMotionStartS at 1 m/s², to 0.6 m/s, with a gentle S-turn from 1 s of motion.
  void tick(double t) {
    const ros::Time stamp(t);
    rosgraph_msgs::Clock c;
    c.clock = stamp;
    clock_.publish(c);
    const double moving = std::max(0.0, t - kMotionStartS);
    const double v = std::min(0.6, moving), w = moving < 1.0 ? 0.0 : 0.35 * std::sin(2.0 * M_PI * (moving - 1.0) / 2.5);
    nav_msgs::Odometry o;
    o.header.stamp = stamp;
    o.twist.twist.linear.x = v;
    o.twist.twist.angular.z = w;
    odom_.publish(o);
    sensor_msgs::JointState j;
    j.header.stamp = stamp;
    j.name = {"wheel_right_joint", "wheel_left_joint"};
    j.position = {0.0, 0.0};
    j.velocity = {0.0, 0.0};
    j.effort = {moving < 0.6 ? 6.0 : 1.5 + 3.0 * w, moving < 0.6 ? 6.0 : 1.5 - 3.0 * w};
    joints_.publish(j);
  }
  void loadChanged(double stamp_s) {
    energy_dwa_local_planner::LoadChanged m;
    m.header.stamp = ros::Time(stamp_s);
    m.section = "test";
    loads_.publish(m);
  }
  // Ticks from t0 to t1 (s) at 50 Hz, a few ms of wall time each so that the node keeps up.
  void run(double t0, double t1) {
    for (double t = t0; t < t1 - 1e-9 && ros::ok(); t += kPeriodS) {
      tick(t);
      ros::WallDuration(0.004).sleep();
      ros::spinOnce();
    }
  }
  void settle() {
    for (int k = 0; k < 100 && ros::ok(); ++k) {
      ros::WallDuration(0.01).sleep();
      ros::spinOnce();
    }
  }
  int count_ = 0;
  energy_dwa_local_planner::LoadEstimate last_;
  std::string status_;

 private:
  double after_s_;
  ros::NodeHandle nh_;
  ros::Publisher clock_, odom_, joints_, loads_;
  ros::Subscriber estimates_, diagnostics_;
};

TEST(EstimatorNode, StartsTheEstimateAtTheLoadChangesStampWhenItsMessageComesLate) {
  FakeRobot robot(kMotionStartS);
  ASSERT_TRUE(ros::service::waitForService("estimator_node/estimate", ros::Duration(20.0)));
  const ros::WallTime connect_by = ros::WallTime::now() + ros::WallDuration(20.0);
  while (ros::ok() && !robot.connected() && ros::WallTime::now() < connect_by) ros::WallDuration(0.01).sleep();
  ASSERT_TRUE(robot.connected()) << "estimator_node did not subscribe to odom, joint_states and sgv/load_changed";
  // Standing, then 0.5 s of motion before the load change (stamped 0.9 s, before the motion) comes.
  robot.run(0.02, kMotionStartS + 0.5);
  robot.loadChanged(0.9);
  robot.settle();
  robot.run(kMotionStartS + 0.5, kMotionStartS + 5.0);
  robot.settle();
  ASSERT_EQ(robot.count_, 1) << "no estimate (diagnostics: " << robot.status_ << ")";
  // The window began at the first moving sample, 1.06 s (v 0.06 m/s above the 0.05 threshold).
  const double first_sample_s = robot.last_.header.stamp.toSec() - robot.last_.window_s + kPeriodS;
  EXPECT_NEAR(first_sample_s, kMotionStartS + 0.06, 0.021) << robot.last_.status;
  EXPECT_EQ(robot.last_.method, "mlp_window");
  EXPECT_EQ(robot.last_.sample_count, 135u);
}

TEST(EstimatorNode, GivesNoWindowEstimateFromALoadChangeWhileMoving) {
  FakeRobot robot(6.0);
  ASSERT_TRUE(ros::service::waitForService("estimator_node/estimate", ros::Duration(20.0)));
  const ros::WallTime connect_by = ros::WallTime::now() + ros::WallDuration(20.0);
  while (ros::ok() && !robot.connected() && ros::WallTime::now() < connect_by) ros::WallDuration(0.01).sleep();
  ASSERT_TRUE(robot.connected());
  // The first test left the clock at 6 s with the SGV at 0.6 m/s: a load change stamped now.
  robot.loadChanged(6.0);
  robot.settle();
  robot.run(6.0, 9.0);  // (the ramp's formula: still moving at 0.6 m/s)
  robot.settle();
  robot.settle();  // a diagnostics period (1 s of sim time has passed; its timer fires on it)
  EXPECT_EQ(robot.count_, 0) << robot.last_.status;
  EXPECT_NE(robot.status_.find("start was missed"), std::string::npos) << robot.status_;
}

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_estimator_replay");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
