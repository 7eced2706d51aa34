// EstimatorNode: the load estimator as a ROS node (paper §V-B, DESIGN.md §7). A thin layer over
// EstimationSession: it pairs /odom (v, ω) with /joint_states (wheel efforts) by stamp, rejects
// and counts bad input, restarts on a load change and publishes one estimate per load change.
// The new estimate starts at the load change's stamp, not when its message is handled: the paired
// samples of the last kReplayS seconds are kept and those from the stamp on are fed again, so a
// load_changed message handled after the first odometry of the motion (ROS orders no two topics)
// still gives the estimator the whole start of the motion.
//
// Subscribes  odom (nav_msgs/Odometry), joint_states (sensor_msgs/JointState),
//             sgv/load_changed (LoadChanged: only as the trigger)
// Publishes   load_estimate (LoadEstimate, latched), /diagnostics (diagnostic_msgs/DiagnosticArray)
// Services    ~estimate (std_srvs/Trigger): re-estimate now, for robots without a load event
#pragma once

#include <deque>
#include <map>
#include <memory>
#include <string>

#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <std_srvs/Trigger.h>

#include "energy_dwa_local_planner/LoadChanged.h"
#include "energy_dwa_local_planner/estimation/estimation_session.hpp"

namespace edwa {

class EstimatorNode {
 public:
  EstimatorNode(ros::NodeHandle& nh, ros::NodeHandle& pnh);  // throws InvalidInput for bad parameters

 private:
  // A new estimate from the samples stamped at or after `from` (zero: from the next sample on).
  void restart(const std::string& why, const ros::Time& from);
  void feed(const MotionSample& sample);  // one paired sample to the session; publishes when it ends
  void onOdom(const nav_msgs::Odometry::ConstPtr& msg);
  void onJoints(const sensor_msgs::JointState::ConstPtr& msg);
  void pair();
  void onLoadChanged(const energy_dwa_local_planner::LoadChanged::ConstPtr& msg);
  bool onEstimate(std_srvs::Trigger::Request& req, std_srvs::Trigger::Response& res);
  void publish(const LoadEstimate& e, const ros::Time& stamp);
  void publishDiagnostics(const ros::TimerEvent&);
  void reject(const std::string& reason);

  ros::NodeHandle nh_, pnh_;
  std::unique_ptr<EstimationSession> session_;
  std::string right_joint_, left_joint_, base_frame_;
  double sync_tolerance_s_ = 0.005;
  struct Effort {
    ros::Time stamp;
    double right, left;
  };
  struct Twist {
    ros::Time stamp;
    double v, w;
  };
  std::deque<Effort> efforts_;  // recent joint efforts, oldest first
  std::deque<Twist> twists_;    // odometry waiting for its efforts
  static constexpr double kReplayS = 3.0;
  std::deque<MotionSample> recent_;  // paired samples of the last kReplayS, oldest first
  double session_from_s_ = 0.0;      // samples stamped before this belong to an earlier load
  ros::Time last_joint_stamp_, last_odom_stamp_;
  std::map<std::string, unsigned long> rejected_;
  unsigned long accepted_ = 0, estimates_ = 0;
  std::string last_status_ = "waiting for motion";

  ros::Subscriber odom_sub_, joints_sub_, loads_sub_;
  ros::Publisher estimate_pub_, diag_pub_;
  ros::ServiceServer estimate_srv_;
  ros::Timer diag_timer_;
};

}  // namespace edwa
