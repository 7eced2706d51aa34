// PlannerNode: a move_base-style host for the energy-aware DWA on machines without move_base
// (Debian 12 has none). It runs the same planner core as the nav_core plugin on the core's own
// costmap (LocalGrid: the /map plus lidar obstacles), at controller_frequency.
//
// Goals       move_base (move_base_msgs/MoveBaseAction), /move_base_simple/goal; in map_frame (or no
//             frame), else transformed with tf2; rejected at once (aborted, "goal rejected: ...")
//             in a frame tf2 cannot reach, non-finite, or where the SGV's body would be off /map or
//             on an occupied cell
// Plan        the latest nav_msgs/Path on ~plan ending at the goal; else, with ~world set, the
//             scenario section whose goal it is (its waypoints); else a straight line
// Subscribes  map (nav_msgs/OccupancyGrid), scan, odom (fresh by arrival time, as in the plugin;
//             twists beyond physical_range::kMaxOdometrySpeedMps ignored), load_estimate (LoadEstimate)
// Publishes   cmd_vel; ~local_plan (nav_msgs/Path), ~candidates (MarkerArray: rollouts coloured by
//             cost and by energy)
// Stops       with one zero velocity, then silence, on stale odometry or scan, no pose, no odometry
//             for input_timeout_wall_s of wall time (a dead simulator or driver; a wall timer, as its
//             sim clock stops too) or a cycle longer than max_cycle_s (overrun: its command is
//             dropped); with zero every cycle while no trajectory is valid or it has stood still away
//             from the goal for standstill_patience_s (progress_monitor.hpp; the reason logged once).
//             Either way it aborts the goal with the reason after no_valid_patience_s of failing;
//             and a goal whose plan left has not shrunk by xy_goal_tolerance for progress_timeout_s.
//             A jump of the robot (> 1 m in one cycle: a reset) plans the goal again from there.
//             Also publishes dwa_local_planner's ~trajectory_cloud and ~cost_cloud with
//             publish_traj_pc / publish_cost_grid_pc, and ~parameter_report (std_msgs/String, latched:
//             the start-up line, then the older-names and ignored-parameters lines if any).
// Profile     at each goal reached and every 30 s of wall time, one INFO line "cycle stages over N
//             cycles (median/p99 ms): ..." (the local grid's update, the planner's stages, publishing)
#pragma once

#include <memory>
#include <optional>
#include <string>

#include <actionlib/server/simple_action_server.h>
#include <dynamic_reconfigure/server.h>
#include <geometry_msgs/PoseStamped.h>
#include <move_base_msgs/MoveBaseAction.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include "energy_dwa_local_planner/EnergyDWAPlannerConfig.h"
#include "energy_dwa_local_planner/LoadEstimate.h"
#include "energy_dwa_local_planner/planning/dwa_planner.hpp"
#include "energy_dwa_local_planner/planning/local_grid.hpp"
#include "energy_dwa_local_planner/planning/progress_monitor.hpp"
#include "energy_dwa_local_planner/ros/load_estimate_input.hpp"
#include "energy_dwa_local_planner/ros/odometry_velocity.hpp"
#include "energy_dwa_local_planner/map/scenario.hpp"

namespace edwa {

class PlannerNode {
 public:
  PlannerNode(ros::NodeHandle& nh, ros::NodeHandle& pnh);  // throws InvalidInput for bad parameters

 private:
  void onMap(const nav_msgs::OccupancyGrid::ConstPtr& msg);
  void onScan(const sensor_msgs::LaserScan::ConstPtr& msg);
  void onLoadEstimate(const energy_dwa_local_planner::LoadEstimate::ConstPtr& msg);
  void onPath(const nav_msgs::Path::ConstPtr& msg);
  void onSimpleGoal(const geometry_msgs::PoseStamped::ConstPtr& msg);
  void onActionGoal();
  void onPreempt();
  void onReconfigure(energy_dwa_local_planner::EnergyDWAPlannerConfig& config, uint32_t level);
  void newGoal(const geometry_msgs::PoseStamped& target);  // checked, then startGoal
  bool goalInMap(const geometry_msgs::PoseStamped& target, Pose2D& goal, std::string& why);
  bool goalOnMap(const Pose2D& goal, std::string& why) const;
  void startGoal(const Pose2D& goal);
  void cycle(const ros::TimerEvent&);
  void watchdog(const ros::WallTimerEvent&);
  void stop();
  void halt(const std::string& why);               // zero velocity once, until a command is sent again
  void fail(const ros::Time& now, const std::string& why);  // aborts after no_valid_patience_s of failing
  void finish(bool success, const std::string& why);
  bool robotPose(Pose2D& out);
  void publishDebug(const Pose2D& robot, const PlanningResult& result, bool failing);

  ros::NodeHandle nh_, pnh_;
  SgvConfig sgv_;
  VehicleSpec vehicle_;
  PlannerParams params_, start_params_;  // start_params_: what restore_defaults goes back to
  std::unique_ptr<DwaPlanner> planner_;
  ProgressMonitor monitor_{PlannerParams()};
  // Where each planning cycle's time goes (logged at each goal reached and every 30 s of wall time).
  HostCycleTimer cycle_timer_;
  char profile_line_[2048] = {};
  void logProfile(bool force);
  bool publish_traj_pc_ = false, publish_cost_grid_pc_ = false;
  std::string cloud_frame_;
  std::unique_ptr<LocalGrid> grid_;
  LocalGridParams grid_params_;
  std::optional<Scenario> scenario_;
  std::string map_frame_, base_frame_;
  double odom_timeout_s_ = 0.5, scan_timeout_s_ = 1.0;
  double input_timeout_wall_s_ = 1.0;  // wall s without odometry: the simulator or driver is dead
  double max_cycle_s_ = 0.5;           // a longer planning cycle is an overrun (its command is dropped)
  double progress_timeout_s_ = 60.0;   // abort a goal not xy_goal_tolerance closer for this long (0: never)
  std::shared_ptr<const OccupancyMap> map_;

  tf2_ros::Buffer tf_;
  tf2_ros::TransformListener tf_listener_;
  ros::Subscriber map_sub_, scan_sub_, load_sub_, path_sub_, simple_goal_sub_;
  ros::Publisher cmd_pub_, local_plan_pub_, global_plan_pub_, markers_pub_, footprint_pub_, traj_cloud_pub_, cost_cloud_pub_,
      report_pub_;
  ros::Timer timer_;
  ros::WallTimer watchdog_;
  actionlib::SimpleActionServer<move_base_msgs::MoveBaseAction> action_;
  std::unique_ptr<dynamic_reconfigure::Server<energy_dwa_local_planner::EnergyDWAPlannerConfig>> reconfigure_;
  bool reconfigure_ready_ = false;

  ros_conv::LoadEstimateInput load_input_;  // the plugin's: which estimate the energy critic uses
  ros_conv::OdometryVelocity odom_;  // the plugin's: fresh by arrival time, implausible twists ignored
  BodyVelocity velocity_;
  ros::Time last_scan_;
  nav_msgs::Path::ConstPtr latest_path_;
  bool active_ = false;
  bool action_goal_ = false;
  Pose2D goal_, monitored_goal_;
  ros::Time invalid_since_;  // failing since (zero while not)
  bool halted_ = false;      // zero velocity sent for a missing input, nothing since
  ros::WallTime goal_wall_;
  ros::Time progress_since_;
  double best_distance_m_ = 0.0;
  Pose2D last_robot_;
  bool have_last_robot_ = false;
  bool load_warned_ = false;
};

}  // namespace edwa
