#include "energy_dwa_local_planner/ros/mission_node.hpp"

#include <chrono>
#include <cmath>

#include <actionlib/client/simple_action_client.h>
#include <move_base_msgs/MoveBaseAction.h>

#include <std_srvs/Empty.h>

#include "energy_dwa_local_planner/SetSection.h"
#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/mission/mission_report.hpp"
#include "energy_dwa_local_planner/ros/conversions.hpp"

namespace edwa {

namespace {

template <typename T>
T param(ros::NodeHandle& nh, const std::string& name, const T& fallback) {
  T value;
  nh.param<T>(name, value, fallback);
  return value;
}

SectionResult toSectionResult(const energy_dwa_local_planner::MissionSection& m) {
  SectionResult r;
  r.name = m.section;
  r.from = m.from_station;
  r.to = m.to_station;
  r.total_mass_kg = m.total_mass_kg;
  r.real_com_x_m = m.real_com_x_m;
  r.real_com_y_m = m.real_com_y_m;
  r.est_mass_kg = m.est_mass_kg;
  r.est_com_x_m = m.est_com_x_m;
  r.est_com_y_m = m.est_com_y_m;
  r.est_quality = m.est_mass_kg > 0 ? "received" : "none";
  r.time_s = m.time_s;
  r.distance_m = m.distance_m;
  r.route_length_m = m.route_length_m;
  r.energy_j = m.energy_j;
  r.energy_right_j = m.energy_right_j;
  r.energy_left_j = m.energy_left_j;
  r.breakdown = ros_conv::fromMsg(m.breakdown);
  r.dod_end = m.dod_end;
  r.peaks = {m.peak_v_mps, m.peak_omega_rps, m.peak_odom_v_mps, m.peak_odom_omega_rps, m.peak_command_v_mps,
             m.peak_command_omega_rps};
  r.collisions = m.collisions;
  r.success = m.success;
  r.reason = m.reason;
  return r;
}

}  // namespace

MissionNode::MissionNode(ros::NodeHandle& nh, ros::NodeHandle& pnh) : nh_(nh), pnh_(pnh) {
  const std::string world = param<std::string>(pnh_, "world", "");
  if (world.empty()) throw InvalidInput("~world", "''", "a scenario name (worlds/<name>) or a scenario.yaml path");
  const SgvConfig sgv = loadSgvConfig(defaultSgvConfigPath());
  scenario_ = loadScenario(scenarioPath(world), sgv);
  power_model_ = toString(sgv.power_model);
  variant_ = param<std::string>(pnh_, "variant", "E");
  report_stem_ = param<std::string>(pnh_, "report_stem", "");
  sections_ = param<int>(pnh_, "sections", 0);
  if (sections_ < 0 || sections_ > static_cast<int>(scenario_.sections.size()))
    throw InvalidInput("~sections", std::to_string(sections_),
                       "0 (all) .. " + std::to_string(scenario_.sections.size()) + " (the world's sections)");
  if (sections_ == 0) sections_ = static_cast<int>(scenario_.sections.size());
  timeout_factor_ = param<double>(pnh_, "timeout_factor", 4.0);
  requirePositive(timeout_factor_, "~timeout_factor");
  via_handover_m_ = param<double>(pnh_, "via_handover_m", 1.5);
  requirePositive(via_handover_m_, "~via_handover_m");
  planner_namespace_ = param<std::string>(pnh_, "planner_namespace", "/planner_node");

  truth_ = nh_.serviceClient<energy_dwa_local_planner::GetGroundTruth>("sgv/get_ground_truth");
  power_sub_ = nh_.subscribe<energy_dwa_local_planner::SgvPower>(
      "sgv/power", 10, [this](const energy_dwa_local_planner::SgvPower::ConstPtr& m) {
        std::lock_guard<std::mutex> lock(mutex_);
        power_ = *m;
        have_power_ = true;
      });
  estimate_sub_ = nh_.subscribe<energy_dwa_local_planner::LoadEstimate>(
      "load_estimate", 2, [this](const energy_dwa_local_planner::LoadEstimate::ConstPtr& m) {
        std::lock_guard<std::mutex> lock(mutex_);
        estimate_ = *m;
        have_estimate_ = true;
      });
  result_pub_ = pnh_.advertise<energy_dwa_local_planner::MissionSection>("section_result", 16, true);
}

bool MissionNode::groundTruth(energy_dwa_local_planner::GetGroundTruth::Response& out, bool reset_peaks) {
  energy_dwa_local_planner::GetGroundTruth srv;
  srv.request.reset_peaks = reset_peaks;
  if (!truth_.call(srv)) return false;
  out = srv.response;
  return true;
}

bool MissionNode::waitForSection(const std::string& name, double timeout_s) {
  const ros::Time until = ros::Time::now() + ros::Duration(timeout_s);
  energy_dwa_local_planner::GetGroundTruth::Response gt;
  while (ros::ok() && ros::Time::now() < until) {
    if (groundTruth(gt) && gt.section == name) return true;
    ros::Duration(0.1).sleep();
  }
  return false;
}

energy_dwa_local_planner::MissionSection MissionNode::driveSection(std::size_t k) {
  const Section& s = scenario_.sections[k];
  energy_dwa_local_planner::MissionSection out;
  out.world = scenario_.name;
  out.variant = variant_;
  out.section = s.name;
  out.from_station = s.from;
  out.to_station = s.to;
  out.route_length_m = s.routeLengthM(scenario_.sectionStart(k));
  // sim_node's auto_stations enters the next section once the SGV has stood at the station.
  if (!waitForSection(s.name, 10.0)) {
    out.reason = "the simulator did not enter the section (the previous one ended away from its station)";
    return out;
  }
  energy_dwa_local_planner::GetGroundTruth::Response gt0, gt;
  if (!groundTruth(gt0, true)) {  // the section's peaks start now
    out.reason = "sgv/get_ground_truth failed";
    return out;
  }
  out.total_mass_kg = gt0.mass_kg;
  out.real_com_x_m = gt0.com_x_m;
  out.real_com_y_m = gt0.com_y_m;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    have_estimate_ = false;  // count only this section's estimate
  }
  MoveBaseClient& client = *client_;
  // Legs: to the first via point, from there to the next, ..., to the goal. A via leg is handed
  // over to the next (a new goal, which move_base takes as a preemption and plans afresh) within
  // ~via_handover_m of its end, before the local planner brakes for it, so a loop back to the
  // station is driven without stopping on the way (as mission_bench does).
  std::vector<std::size_t> leg_end = s.via;
  leg_end.push_back(s.waypoints.size() - 1);
  std::size_t leg = 0;
  const auto legGoal = [&](std::size_t l) {
    move_base_msgs::MoveBaseGoal goal;
    goal.target_pose.header.frame_id = "map";
    goal.target_pose.header.stamp = ros::Time::now();
    Pose2D target = s.goal;
    if (l + 1 < leg_end.size()) {
      const PlanarWaypoint &a = s.waypoints[leg_end[l]], &b = s.waypoints[leg_end[l] + 1];
      target = {a.x_m, a.y_m, std::atan2(b.y_m - a.y_m, b.x_m - a.x_m)};  // facing the way on
    }
    goal.target_pose.pose = ros_conv::toPose(target);
    return goal;
  };
  client.sendGoal(legGoal(0));
  const double timeout_s = timeout_factor_ * out.route_length_m / 0.5 + 20.0;
  const ros::Time start = ros::Time::now(), until = start + ros::Duration(timeout_s);
  double last_x = gt0.pose.x, last_y = gt0.pose.y;
  bool done = false;
  while (ros::ok() && ros::Time::now() < until) {
    done = client.waitForResult(ros::Duration(0.1));
    if (groundTruth(gt)) {
      out.distance_m += std::hypot(gt.pose.x - last_x, gt.pose.y - last_y);
      last_x = gt.pose.x;
      last_y = gt.pose.y;
      std::lock_guard<std::mutex> lock(mutex_);
      trace_.push_back({gt.sim_time_s, gt.pose.x, gt.pose.y, gt.v_mps, gt.omega_rps, power_.power_right_w,
                        power_.power_left_w, static_cast<int>(k)});
      if (have_estimate_ && out.est_mass_kg == 0.0) {
        out.est_mass_kg = estimate_.mass_kg;
        out.est_com_x_m = estimate_.com_x_m;
        out.est_com_y_m = estimate_.com_y_m;
      }
    }
    if (leg + 1 < leg_end.size()) {
      const PlanarWaypoint& via = s.waypoints[leg_end[leg]];
      // A via leg that ends early (move_base reached or gave up on it) also hands over.
      if (done || std::hypot(gt.pose.x - via.x_m, gt.pose.y - via.y_m) < via_handover_m_) {
        client.sendGoal(legGoal(++leg));
        done = false;
        continue;
      }
    }
    if (done) break;
  }
  out.time_s = (ros::Time::now() - start).toSec();
  if (!groundTruth(gt)) gt = gt0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    out.dod_end = power_.depth_of_discharge;
  }
  out.energy_j = gt.total_energy_j - gt0.total_energy_j;
  out.breakdown = ros_conv::toMsg(ros_conv::fromMsg(gt.breakdown) - ros_conv::fromMsg(gt0.breakdown));
  // Per motor from the same ground-truth answers as the total (the power topic's last message
  // lags the section's end by up to a publishing period, more on a loaded machine).
  out.energy_right_j = out.breakdown.electrical_right_j;
  out.energy_left_j = out.breakdown.electrical_left_j;
  out.collisions = gt.collisions - gt0.collisions;
  out.peak_v_mps = gt.peak_v_mps;
  out.peak_omega_rps = gt.peak_omega_rps;
  out.peak_odom_v_mps = gt.peak_odom_v_mps;
  out.peak_odom_omega_rps = gt.peak_odom_omega_rps;
  out.peak_command_v_mps = gt.peak_command_v_mps;
  out.peak_command_omega_rps = gt.peak_command_omega_rps;
  const bool at_goal = std::hypot(gt.pose.x - s.goal.x_m, gt.pose.y - s.goal.y_m) < 0.35;
  if (!done) {
    client.cancelGoal();
    out.reason = "timeout after " + formatNumber(timeout_s) + " s";
  } else if (client.getState() != actionlib::SimpleClientGoalState::SUCCEEDED) {
    out.reason = "move_base: " + client.getState().toString() + " " + client.getState().getText();
  } else if (!at_goal) {
    out.reason = "succeeded away from the station";
  } else if (out.collisions > 0) {
    out.reason = std::to_string(out.collisions) + " collision(s)";
  }
  out.success = out.reason.empty();
  return out;
}

int MissionNode::run() {
  if (!truth_.waitForExistence(ros::Duration(30.0))) {
    ROS_ERROR("mission_node: no sgv/get_ground_truth service (is sim_node running?)");
    return sections_;
  }
  // In wall time: simulated time may run far faster than real time while nothing drives.
  client_ = std::make_unique<MoveBaseClient>(nh_, "move_base", true);
  const ros::WallTime server_until = ros::WallTime::now() + ros::WallDuration(60.0);
  while (ros::ok() && !client_->isServerConnected() && ros::WallTime::now() < server_until)
    ros::WallDuration(0.05).sleep();
  if (!client_->isServerConnected()) {
    ROS_ERROR("mission_node: no move_base action server after 60 s (wall time)");
    return sections_;
  }
  const auto wall0 = std::chrono::steady_clock::now();
  std::vector<energy_dwa_local_planner::MissionSection> results;
  int failed = 0;
  for (std::size_t k = 0; k < static_cast<std::size_t>(sections_) && ros::ok(); ++k) {
    energy_dwa_local_planner::MissionSection r = driveSection(k);
    // After a failure the SGV is not where the next section starts: put it there (sim_node's
    // sgv/set_section) and clear move_base's costmaps of what it saw, so the rest goes on.
    if (!r.success && k + 1 < static_cast<std::size_t>(sections_)) {
      energy_dwa_local_planner::SetSection set;
      set.request.section = scenario_.sections[k + 1].name;
      std_srvs::Empty clear;
      if (ros::service::call("sgv/set_section", set) && set.response.success) {
        ros::service::call("move_base/clear_costmaps", clear);
        r.reason += "; section " + set.request.section + " was started from its start after a reset";
        ROS_WARN("mission_node: section %s failed; the SGV was put at the start of section %s", r.section.c_str(),
                 set.request.section.c_str());
      }
    }
    r.header.stamp = ros::Time::now();
    result_pub_.publish(r);
    results.push_back(r);
    failed += r.success ? 0 : 1;
    ROS_INFO("mission_node: section %s (%s -> %s): %s, %.1f s, %.1f m, %.0f J, %d collision(s)%s%s", r.section.c_str(),
             r.from_station.c_str(), r.to_station.c_str(), r.success ? "ok" : "FAILED", r.time_s, r.distance_m,
             r.energy_j, r.collisions, r.reason.empty() ? "" : ": ", r.reason.c_str());
  }
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  if (!report_stem_.empty()) {
    try {
      writeReport(results, wall_s);
      ROS_INFO("mission_node: wrote %s.json and %s_trace.csv", report_stem_.c_str(), report_stem_.c_str());
    } catch (const InvalidInput& err) {
      ROS_ERROR("mission_node: cannot write the report: %s", err.what());
    }
  }
  return failed;
}

void MissionNode::writeReport(const std::vector<energy_dwa_local_planner::MissionSection>& results,
                              double wall_s) const {
  // The energy_scale that ran: the planner's own parameter (0 for a planner without one, such as
  // dwa_local_planner: the general DWA).
  double delta = 0.0;
  ros::NodeHandle planner(planner_namespace_);
  planner.param("energy_scale", delta, 0.0);
  MissionResult m;
  m.variant.name = variant_;
  m.variant.energy_scale = delta;
  m.wall_s = wall_s;
  for (const auto& r : results) m.sections.push_back(toSectionResult(r));
  for (const Trace& t : trace_)
    m.trace.push_back({static_cast<float>(t.t), static_cast<float>(t.x), static_cast<float>(t.y), static_cast<float>(t.v),
                       static_cast<float>(t.w), static_cast<float>(t.p_right), static_cast<float>(t.p_left), t.section});
  MissionReportWriter report(report_stem_, scenario_, delta, 1, power_model_);
  report.add(m, true);
  report.close(wall_s);
}

}  // namespace edwa
