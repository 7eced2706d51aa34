// OdometryVelocity: the robot's body velocity (v, ω) from the latest nav_msgs/Odometry, as
// dwa_local_planner gets it (its twist is in the base frame). Thread-safe: the odometry callback
// and move_base's controller thread meet here. A velocity older than the timeout is refused, so
// the planner never plans from a stale state. Freshness is the time a message arrived, not its
// stamp: a stamp in the future, zero or out of order cannot make old odometry look new.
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
  // with zero stamps works) and `received_wall`. Twists that are not finite or beyond
  // physical_range::kMaxOdometrySpeedMps / kMaxOdometryTurnRateRps are ignored and counted.
  void onOdometry(const nav_msgs::Odometry& msg, const ros::Time& received,
                  const ros::WallTime& received_wall = ros::WallTime::now());
  // The latest velocity, if one arrived at most timeout_s before `now`; else false with a reason.
  bool latest(const ros::Time& now, double timeout_s, BodyVelocity& out, std::string& why) const;
  std::string topic() const { return topic_; }
  int ignored() const;
  // The wall time the last usable twist arrived (zero before the first): a dead simulator or
  // driver stops the sim clock too, so only wall time notices it.
  ros::WallTime receivedWall() const;

 private:
  mutable std::mutex mutex_;
  ros::Subscriber sub_;
  std::string topic_;
  BodyVelocity velocity_;
  ros::Time received_;
  ros::WallTime received_wall_;
  int ignored_ = 0;
  std::string last_ignored_;  // why the last ignored twist was
};

}  // namespace edwa::ros_conv
