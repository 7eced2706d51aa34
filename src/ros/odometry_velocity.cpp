#include "energy_dwa_local_planner/ros/odometry_velocity.hpp"

#include <cmath>
#include <cstdio>

#include "energy_dwa_local_planner/dynamics/physical_ranges.hpp"

namespace edwa::ros_conv {

namespace {
std::string seconds(double s) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2f s", s);
  return text;
}
}  // namespace

void OdometryVelocity::subscribe(ros::NodeHandle& nh, const std::string& topic) {
  sub_.shutdown();
  topic_ = topic.empty() ? std::string() : nh.resolveName(topic);
  if (topic.empty()) return;
  sub_ = nh.subscribe<nav_msgs::Odometry>(topic, 1, [this](const nav_msgs::Odometry::ConstPtr& msg) {
    onOdometry(*msg, ros::Time::now());
  });
}

void OdometryVelocity::onOdometry(const nav_msgs::Odometry& msg, const ros::Time& received,
                                  const ros::WallTime& received_wall) {
  const double v = msg.twist.twist.linear.x, w = msg.twist.twist.angular.z;
  std::lock_guard<std::mutex> lock(mutex_);
  if (!(std::abs(v) <= physical_range::kMaxOdometrySpeedMps) || !(std::abs(w) <= physical_range::kMaxOdometryTurnRateRps)) {
    ++ignored_;
    char text[160];
    std::snprintf(text, sizeof text, "the last: twist.linear.x %g, twist.angular.z %g; expected finite, |v| <= %g m/s, |w| <= %g rad/s",
                  v, w, physical_range::kMaxOdometrySpeedMps, physical_range::kMaxOdometryTurnRateRps);
    last_ignored_ = text;
    return;
  }
  velocity_ = {v, w};
  received_ = received;
  received_wall_ = received_wall;
}

bool OdometryVelocity::latest(const ros::Time& now, double timeout_s, BodyVelocity& out, std::string& why) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const std::string on = topic_.empty() ? std::string() : " on " + topic_;
  if (received_.isZero()) {
    why = "no odometry" + on + " yet" + (ignored_ > 0 ? " (" + std::to_string(ignored_) + " implausible ignored, " + last_ignored_ + ")" : "");
    return false;
  }
  const double age_s = now.toSec() - received_.toSec();  // no ros::Duration: it throws beyond 2^31 s
  if (age_s > timeout_s) {
    why = "odometry" + on + " is " + seconds(age_s) + " old (odom_timeout_s " + seconds(timeout_s) + ")";
    return false;
  }
  out = velocity_;
  return true;
}

ros::WallTime OdometryVelocity::receivedWall() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return received_wall_;
}

int OdometryVelocity::ignored() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return ignored_;
}

}  // namespace edwa::ros_conv
