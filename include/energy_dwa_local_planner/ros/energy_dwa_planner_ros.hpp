// EnergyDWAPlannerROS: the energy-aware DWA as a nav_core::BaseLocalPlanner plugin for move_base
// (pluginlib name energy_dwa_local_planner/EnergyDWAPlannerROS, DESIGN.md §2 and §8). A thin
// layer: it feeds DwaPlanner the robot pose from the local costmap, the velocity from odometry,
// the plan in the costmap's global frame, the costmap as an ObstacleField and the load, and hands
// its command to move_base. Built only where nav_core and costmap_2d are installed.
//
// Parameters  under ~/<name> (move_base: /move_base/EnergyDWAPlannerROS): dwa_local_planner's names
//             and meanings (config/planner.yaml lists them; it is also the default; the README's
//             table maps every dwa_local_planner parameter), plus energy_scale, energy_predictor,
//             energy_normalization, energy_model_path, standstill_patience_s and config_dir,
//             vehicle (else the preset of `world`'s scenario, else sgv.yaml's default), odom_topic
//             (odom), load_topic (load_estimate), odom_timeout_s (0.5), publish_traj_pc,
//             publish_cost_grid_pc, global_frame_id (their frame; default the costmap's).
//             controller_frequency is move_base's (searched from move_base's namespace up). At
//             start one warning line names every parameter found that is not used, with the
//             reason, and one names the older dwa names read as their current ones. Invalid
//             values stop initialize() with a message naming the parameter and value; live changes
//             (dynamic_reconfigure, cfg/EnergyDWAPlanner.cfg, unclamped) are validated the same way
//             and rejected whole, naming the value typed.
// Failure     computeVelocityCommands returns false (zero command) when no candidate is admissible,
//             and when the robot has stood still away from the goal for standstill_patience_s, so
//             move_base's controller_patience and recovery behaviours work as with
//             dwa_local_planner; the reason is logged once per episode (progress_monitor.hpp).
//             After each recovery behaviour (move_base's ~recovery_status) a moving command is
//             passed on again; standing still keeps failing, so move_base reaches its abort.
// Subscribes  odom (nav_msgs/Odometry), load_estimate (LoadEstimate: until one arrives, and while
//             it is QUALITY_BAD, the energy critic assumes the unloaded SGV)
// Publishes   ~/<name>/local_plan (nav_msgs/Path: the chosen trajectory), ~/<name>/global_plan
//             (the part of the plan in the costmap), ~/<name>/candidates (MarkerArray: every 4th
//             candidate coloured by cost, namespace "cost", and by energy, namespace "energy",
//             each with a legend), ~/<name>/footprint (geometry_msgs/PolygonStamped: the body the
//             planner checks collisions with, where it planned from; rviz/energy_dwa.rviz shows them),
//             ~/<name>/trajectory_cloud and ~/<name>/cost_cloud (sensor_msgs/PointCloud2, with
//             publish_traj_pc / publish_cost_grid_pc, as dwa_local_planner's),
//             ~/<name>/parameter_report (std_msgs/String, latched: the start-up line, then the
//             older-names and ignored-parameters lines when there are any)
// Profile     at each goal reached and every 30 s of wall time one INFO line "cycle stages over N cycles
//             (median/p99 ms): ..." gives where computeVelocityCommands' time went since start:
//             the whole call, robot pose and odometry, the costmap copy, each of the planner's
//             stages (DwaPlanner::stageNames()), progress check and publishing.
//
// Thread safety: move_base calls setPlan / computeVelocityCommands / isGoalReached from its
// controller thread while odometry, load and reconfigure callbacks arrive on the spinner's; one
// mutex guards the planner.
#pragma once

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <boost/thread/recursive_mutex.hpp>
#include <costmap_2d/costmap_2d_ros.h>
#include <dynamic_reconfigure/server.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/Twist.h>
#include <nav_core/base_local_planner.h>
#include <ros/ros.h>
#include <tf2_ros/buffer.h>

#include "energy_dwa_local_planner/EnergyDWAPlannerConfig.h"
#include "energy_dwa_local_planner/LoadEstimate.h"
#include "energy_dwa_local_planner/planning/dwa_planner.hpp"
#include "energy_dwa_local_planner/planning/progress_monitor.hpp"
#include "energy_dwa_local_planner/ros/costmap_2d_view.hpp"
#include "energy_dwa_local_planner/ros/load_estimate_input.hpp"
#include "energy_dwa_local_planner/ros/odometry_velocity.hpp"
#include "energy_dwa_local_planner/ros/planner_params_ros.hpp"

namespace edwa {

class EnergyDWAPlannerROS : public nav_core::BaseLocalPlanner {
 public:
  EnergyDWAPlannerROS() = default;
  ~EnergyDWAPlannerROS() override;

  // Throws pluginlib::PluginlibException (which move_base reports and stops on) for invalid
  // parameters, naming the parameter and the value.
  void initialize(std::string name, tf2_ros::Buffer* tf, costmap_2d::Costmap2DROS* costmap_ros) override;
  // False, with the reason logged, for an empty or invalid plan or when it cannot be transformed
  // into the costmap's global frame; the previous plan is dropped then.
  bool setPlan(const std::vector<geometry_msgs::PoseStamped>& plan) override;
  // Never throws: any failure (no pose, stale odometry, tf, no valid trajectory) is a zero
  // command and false, with the reason logged (throttled).
  bool computeVelocityCommands(geometry_msgs::Twist& cmd_vel) override;
  // Within the xy tolerance (latched with latch_xy_goal_tolerance) and the yaw tolerance, and
  // stopped (trans_stopped_vel, theta_stopped_vel).
  bool isGoalReached() override;

 private:
  bool plan(geometry_msgs::Twist& cmd_vel);  // computeVelocityCommands' body; may throw
  void configureTimer();
  void logProfile(bool force);
  bool followPlanFrame(std::string& why);
  bool rejectPlan(const std::string& why);
  void publish(const Pose2D& robot, const PlanningResult& result, bool failing);
  void onLoadEstimate(const energy_dwa_local_planner::LoadEstimate::ConstPtr& msg);
  void onReconfigure(energy_dwa_local_planner::EnergyDWAPlannerConfig& config, uint32_t level);
  void applyLoad();

  bool initialized_ = false;
  std::string name_;
  tf2_ros::Buffer* tf_ = nullptr;
  costmap_2d::Costmap2DROS* costmap_ros_ = nullptr;
  std::string global_frame_;
  SgvConfig sgv_;
  VehicleSpec vehicle_;
  PlannerParams params_, start_params_;  // start_params_: what restore_defaults goes back to
  double odom_timeout_s_ = 0.5;
  bool publish_traj_pc_ = false, publish_cost_grid_pc_ = false;
  std::string cloud_frame_;

  std::mutex mutex_;  // guards everything below that the callbacks touch
  std::unique_ptr<DwaPlanner> planner_;
  std::unique_ptr<Costmap2DView> view_;
  ros_conv::LoadEstimateInput load_input_;
  // The plan as given (its own frame) and as the planner has it (the costmap's global frame).
  std::vector<Pose2D> plan_source_, plan_global_;
  std::string plan_frame_;
  Pose2D plan_to_global_;
  Pose2D goal_;  // the plan's last pose, global frame
  bool have_plan_ = false;
  bool goal_logged_ = false;
  bool markers_shown_ = false;
  PlannerStatus last_status_ = PlannerStatus::kNoPlan;
  ProgressMonitor monitor_{PlannerParams()};
  // Where each computeVelocityCommands' time goes (logged every kProfileLogS of wall time).
  HostCycleTimer timer_;
  char profile_line_[2048] = {};

  ros_conv::OdometryVelocity odom_;
  ros::Subscriber load_sub_, recovery_sub_;
  ros::Publisher local_plan_pub_, global_plan_pub_, markers_pub_, footprint_pub_, traj_cloud_pub_, cost_cloud_pub_, report_pub_;
  boost::recursive_mutex reconfigure_mutex_;  // the server's, so updateConfig() cannot deadlock
  std::unique_ptr<dynamic_reconfigure::Server<energy_dwa_local_planner::EnergyDWAPlannerConfig>> reconfigure_;
  bool reconfigure_ready_ = false;
};

}  // namespace edwa
