// OdometryVelocity: the robot's body velocity (v, ω) from the latest nav_msgs/Odometry, as
// dwa_local_planner gets it (its twist is in the base frame). Thread-safe: the odometry callback
// and move_base's controller thread meet here. A velocity older than the timeout is refused, so
// the planner never plans from a stale state.
#pragma once

#include <mutex>
#include <string>

#include <nav_msgs/Odometry.h>
#include <ros/ros.h>

#include "energy_dwa_local_planner/dynamics/body_motion.hpp"

namespace edwa::ros_conv {

class OdometryVelocity {
 public:
  // Subscribes to `topic` (resolved in `nh`); an empty topic unsubscribes.
  void subscribe(ros::NodeHandle& nh, const std::string& topic);
  // Takes a message received at `received` (the callback passes ros::Time::now(), so odometry
  // with zero stamps works). Non-finite twists are ignored and counted.
  void onOdometry(const nav_msgs::Odometry& msg, const ros::Time& received);
  // The latest velocity, if one arrived at most timeout_s before `now`; else false with a reason.
  bool latest(const ros::Time& now, double timeout_s, BodyVelocity& out, std::string& why) const;
  std::string topic() const { return topic_; }
  int ignored() const;

 private:
  mutable std::mutex mutex_;
  ros::Subscriber sub_;
  std::string topic_;
  BodyVelocity velocity_;
  ros::Time received_;
  int ignored_ = 0;
};

}  // namespace edwa::ros_conv
