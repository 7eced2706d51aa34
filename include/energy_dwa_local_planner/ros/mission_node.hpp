// MissionNode: drives a scenario's route sections through the ROS stack (sim_node, estimator_node,
// planner_node or move_base) and reports each like mission_bench does (issue 7 item 5). For each
// section it waits until the simulator has entered it (sim_node's auto_stations sets the section's
// loads at its station), sends the section's goal to the MoveBase action, follows the ground truth
// at 10 Hz until the result, and publishes one MissionSection (with the simulator's energy
// breakdown over the section: the difference of two sgv/get_ground_truth calls). At the end it writes
// <report_stem>.json and <report_stem>_trace.csv in mission_bench's format, so
// scripts/mission_report.py renders either.
//
// Parameters  ~world (string, required)   scenario name or path
//             ~variant (string, "E")      label of the planner configuration in the report
//             ~sections (int, 0)          run the first N sections (0 = all)
//             ~report_stem (string, "")   where to write the report ('' = publish only)
//             ~timeout_factor (double, 4) section timeout = factor x route length / 0.5 m/s + 20 s (sim)
//             ~via_handover_m (double, 1.5) a leg ending on a via point gives way to the next this close (m)
//             ~planner_namespace (string, "/planner_node") where the local planner's energy_scale is
//                                         read for the report (move_base: /move_base/EnergyDWAPlannerROS)
// Action      move_base (move_base_msgs/MoveBase, client)
// Services    sgv/get_ground_truth (GetGroundTruth, client)
// Subscribes  sgv/power (SgvPower), load_estimate (LoadEstimate)
// Publishes   ~section_result (MissionSection, latched, one per section)
#pragma once

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <actionlib/client/simple_action_client.h>
#include <move_base_msgs/MoveBaseAction.h>
#include <ros/ros.h>

#include "energy_dwa_local_planner/GetGroundTruth.h"
#include "energy_dwa_local_planner/LoadEstimate.h"
#include "energy_dwa_local_planner/MissionSection.h"
#include "energy_dwa_local_planner/SgvPower.h"
#include "energy_dwa_local_planner/map/scenario.hpp"

namespace edwa {

using MoveBaseClient = actionlib::SimpleActionClient<move_base_msgs::MoveBaseAction>;

class MissionNode {
 public:
  MissionNode(ros::NodeHandle& nh, ros::NodeHandle& pnh);  // throws InvalidInput for bad parameters
  // Drives the sections (needs a running spinner for the subscriptions); returns how many failed.
  int run();

 private:
  struct Trace {
    double t, x, y, v, w, p_right, p_left;
    int section;
  };
  // sgv/get_ground_truth; with reset_peaks the simulator restarts its speed peaks after answering.
  bool groundTruth(energy_dwa_local_planner::GetGroundTruth::Response& out, bool reset_peaks = false);
  bool waitForSection(const std::string& name, double timeout_s);
  energy_dwa_local_planner::MissionSection driveSection(std::size_t k);
  void writeReport(const std::vector<energy_dwa_local_planner::MissionSection>& results, double wall_s) const;

  ros::NodeHandle nh_, pnh_;
  Scenario scenario_;
  std::string variant_, report_stem_, power_model_;
  int sections_ = 0;
  double timeout_factor_ = 4.0;
  double via_handover_m_ = 1.5;
  std::string planner_namespace_;
  ros::ServiceClient truth_;
  std::unique_ptr<MoveBaseClient> client_;
  ros::Subscriber power_sub_, estimate_sub_;
  ros::Publisher result_pub_;
  std::mutex mutex_;  // guards the two latest messages below
  energy_dwa_local_planner::SgvPower power_;
  energy_dwa_local_planner::LoadEstimate estimate_;
  bool have_power_ = false, have_estimate_ = false;
  std::vector<Trace> trace_;
};

}  // namespace edwa
