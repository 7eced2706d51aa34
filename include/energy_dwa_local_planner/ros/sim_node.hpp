// SimNode: the ODE simulator as a ROS node on simulated time (/clock). A thin layer: it turns
// SgvSimulator's inputs and outputs into topics, transforms and services, and runs the stations
// of the scenario (a new load set when the vehicle stands at a section's goal).
//
// Subscribes  cmd_vel (geometry_msgs/Twist)
// Publishes   /clock, odom (nav_msgs/Odometry, odom → base_link), /tf (odom → base_link from the
//             encoders, map → odom from ground truth), /tf_static (base_link → laser), scan,
//             joint_states (wheel_right_joint, wheel_left_joint: rad, rad/s, N·m), map (latched),
//             sgv/power (SgvPower), sgv/load_changed (LoadChanged, latched), sgv/ground_truth
// Services    sgv/set_loads (SetLoads), sgv/reset (std_srvs/Trigger), sgv/get_ground_truth,
//             sgv/set_section (SetSection: the SGV at rest at a section's start, with its loads)
// Energy breakdown: sgv/power and sgv/get_ground_truth both carry `breakdown` (EnergyBreakdown.msg,
//             SgvSimulator::energyBreakdown(): idle, copper, drivetrain, wheel and caster rolling,
//             braking, kinetic, residual, turning; J since the last reset). The service's is in
//             step with its total_energy_j, so the difference of two calls is an interval's breakdown
//             (what mission_node reports per section).
//
// Command sync (~command_sync, for tests and benchmarks): while a controller is sending commands,
// simulated time does not run more than ~command_period_s (its control period) past the last
// command; at each clock tick after that it waits up to ~command_sync_max_wait_s of wall time for
// the next one before stepping on. So every control period gets its command however long the
// planner takes to compute it (within a few ticks), the results hardly depend on the machine's
// speed or load, and the simulation runs as fast as the slowest node allows; a controller that
// needs time to pass before it commands again (move_base between a new goal and its plan) gets it
// slowly. After 1 s of simulated time without a command (no goal, a recovery behaviour) time runs
// at most at real time until the next one, as a robot waits for its planners.
#pragma once

#include <memory>
#include <string>

#include <geometry_msgs/Twist.h>
#include <ros/ros.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>

#include "energy_dwa_local_planner/GetGroundTruth.h"
#include "energy_dwa_local_planner/SetLoads.h"
#include "energy_dwa_local_planner/SetSection.h"
#include "energy_dwa_local_planner/sim/sgv_simulator.hpp"

namespace edwa {

class SimNode {
 public:
  // Reads ~world, ~config_dir, ~realtime_factor, ... (see launch/sim.launch); throws InvalidInput.
  SimNode(ros::NodeHandle& nh, ros::NodeHandle& pnh);
  ~SimNode();
  // Steps until shutdown; returns the process exit code (3 when the simulation diverged).
  int spin();

 private:
  void restart();
  void enterSection(std::size_t k);
  void advanceStations();
  void onCommand(const geometry_msgs::Twist::ConstPtr& msg);
  void waitForCommand();
  bool onSetLoads(energy_dwa_local_planner::SetLoads::Request& req, energy_dwa_local_planner::SetLoads::Response& res);
  bool onReset(std_srvs::Trigger::Request& req, std_srvs::Trigger::Response& res);
  bool onSetSection(energy_dwa_local_planner::SetSection::Request& req, energy_dwa_local_planner::SetSection::Response& res);
  void restartAt(std::size_t section);
  bool onGroundTruth(energy_dwa_local_planner::GetGroundTruth::Request& req,
                     energy_dwa_local_planner::GetGroundTruth::Response& res);
  ros::Time now() const;
  void publishClock();
  void publishMap();
  void publishStaticTransforms();
  void publishLoadChanged(const std::string& section);
  void publishState();
  void publishPower();
  void publishScan();

  ros::NodeHandle nh_, pnh_;
  SgvConfig sgv_;
  Scenario scenario_;
  std::shared_ptr<const OccupancyMap> map_;
  std::unique_ptr<SgvSimulator> sim_;
  double realtime_factor_ = 1.0;
  bool auto_stations_ = true;
  double station_tolerance_m_ = 0.35;
  std::string map_frame_, odom_frame_, base_frame_, laser_frame_;
  int clock_steps_ = 5, odom_steps_ = 20, power_steps_ = 100;
  std::size_t section_index_ = 0;
  double stopped_since_s_ = -1.0;
  bool left_station_ = false;  // the SGV has been away from the section's goal since entering it
  double time_offset_s_ = 0.0;
  bool repace_ = false;  // restartAt(): spin() re-anchors its real-time pacing
  bool command_sync_ = false;
  double command_period_s_ = 0.05, command_sync_max_wait_s_ = 0.025;
  double last_command_s_ = -1.0;  // sim time of the last command received (this episode's clock)
  bool commands_flowing_ = false;
  unsigned long sync_waits_ = 0, sync_timeouts_ = 0;

  ros::Publisher clock_pub_, odom_pub_, joints_pub_, scan_pub_, power_pub_, truth_pub_, loads_pub_, map_pub_;
  ros::Subscriber cmd_sub_;
  ros::ServiceServer set_loads_srv_, reset_srv_, truth_srv_, set_section_srv_;
  tf2_ros::TransformBroadcaster tf_;
  tf2_ros::StaticTransformBroadcaster static_tf_;
};

}  // namespace edwa
