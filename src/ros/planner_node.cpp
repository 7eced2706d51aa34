#include "energy_dwa_local_planner/ros/planner_node.hpp"

#include <cmath>
#include <cstdio>

#include <sensor_msgs/PointCloud2.h>
#include <std_msgs/String.h>
#include <tf2/utils.h>
#include <visualization_msgs/MarkerArray.h>

#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/planning/torque_predictor_factory.hpp"
#include "energy_dwa_local_planner/ros/conversions.hpp"
#include "energy_dwa_local_planner/ros/planner_debug.hpp"
#include "energy_dwa_local_planner/ros/planner_params_ros.hpp"

namespace edwa {

namespace {

template <typename T>
T param(ros::NodeHandle& nh, const std::string& name, const T& fallback) {
  T value;
  nh.param<T>(name, value, fallback);
  return value;
}

// A ROS occupancy grid as the core's map (100 occupied, 0 free, −1 unknown; both row-major from
// the bottom-left cell).
OccupancyMap toMap(const nav_msgs::OccupancyGrid& g) {
  std::vector<OccupancyMap::Cell> cells(g.data.size());
  for (std::size_t i = 0; i < g.data.size(); ++i)
    cells[i] = g.data[i] < 0 ? OccupancyMap::Cell::kUnknown
                             : (g.data[i] >= 65 ? OccupancyMap::Cell::kOccupied : OccupancyMap::Cell::kFree);
  return OccupancyMap(static_cast<int>(g.info.width), static_cast<int>(g.info.height), g.info.resolution,
                      g.info.origin.position.x, g.info.origin.position.y, std::move(cells));
}

}  // namespace

PlannerNode::PlannerNode(ros::NodeHandle& nh, ros::NodeHandle& pnh)
    : nh_(nh), pnh_(pnh), tf_listener_(tf_), action_(nh_, "move_base", false) {
  const std::string config_dir = param<std::string>(pnh_, "config_dir", "");
  sgv_ = loadSgvConfig(config_dir.empty() ? defaultSgvConfigPath() : config_dir + "/sgv.yaml");
  const PlannerParams file = loadPlannerParams(config_dir.empty() ? defaultPlannerConfigPath() : config_dir + "/planner.yaml");
  ros_conv::ParamReport report;
  params_ = ros_conv::plannerParams(pnh_, file, ros_conv::plannerNodeOptionNames(), &report);
  if (!report.renamedLine().empty()) ROS_WARN("planner_node: %s", report.renamedLine().c_str());
  if (!report.ignoredLine().empty()) ROS_WARN("planner_node: %s", report.ignoredLine().c_str());
  monitor_.reconfigure(params_);
  start_params_ = params_;
  const std::string world = param<std::string>(pnh_, "world", "");
  if (!world.empty()) scenario_ = loadScenario(scenarioPath(world), sgv_);
  vehicle_ = sgv_.vehicle(param<std::string>(pnh_, "vehicle", scenario_ ? scenario_->vehicle : std::string()));
  map_frame_ = param<std::string>(pnh_, "map_frame", "map");
  base_frame_ = param<std::string>(pnh_, "base_frame", "base_link");
  odom_timeout_s_ = param<double>(pnh_, "odom_timeout_s", 0.5);
  scan_timeout_s_ = param<double>(pnh_, "scan_timeout_s", 1.0);
  requirePositive(odom_timeout_s_, "~odom_timeout_s");
  requirePositive(scan_timeout_s_, "~scan_timeout_s");
  grid_params_.window_m = param<double>(pnh_, "local_window_m", grid_params_.window_m);
  grid_params_.obstacle_range_m = param<double>(pnh_, "obstacle_range_m", grid_params_.obstacle_range_m);
  grid_params_.raytrace_range_m = param<double>(pnh_, "raytrace_range_m", grid_params_.raytrace_range_m);
  grid_params_.validate("~");
  publish_traj_pc_ = param<bool>(pnh_, "publish_traj_pc", false);
  publish_cost_grid_pc_ = param<bool>(pnh_, "publish_cost_grid_pc", false);
  cloud_frame_ = param<std::string>(pnh_, "global_frame_id", map_frame_);
  const std::string odom_topic = param<std::string>(pnh_, "odom_topic", "odom");
  planner_ = std::make_unique<DwaPlanner>(params_, vehicle_, sgv_, makeTorquePredictor(params_, vehicle_, sgv_));

  cmd_pub_ = nh_.advertise<geometry_msgs::Twist>("cmd_vel", 5);
  local_plan_pub_ = pnh_.advertise<nav_msgs::Path>("local_plan", 2);
  global_plan_pub_ = pnh_.advertise<nav_msgs::Path>("global_plan", 2);
  footprint_pub_ = pnh_.advertise<geometry_msgs::PolygonStamped>("footprint", 2);
  markers_pub_ = pnh_.advertise<visualization_msgs::MarkerArray>("candidates", 2);
  traj_cloud_pub_ = pnh_.advertise<sensor_msgs::PointCloud2>("trajectory_cloud", 1);
  cost_cloud_pub_ = pnh_.advertise<sensor_msgs::PointCloud2>("cost_cloud", 1);
  map_sub_ = nh_.subscribe("map", 1, &PlannerNode::onMap, this);
  scan_sub_ = nh_.subscribe("scan", 5, &PlannerNode::onScan, this);
  odom_sub_ = nh_.subscribe(odom_topic, 10, &PlannerNode::onOdom, this);
  load_sub_ = nh_.subscribe("load_estimate", 2, &PlannerNode::onLoadEstimate, this);
  path_sub_ = pnh_.subscribe("plan", 2, &PlannerNode::onPath, this);
  simple_goal_sub_ = nh_.subscribe("move_base_simple/goal", 2, &PlannerNode::onSimpleGoal, this);
  action_.registerGoalCallback([this] { onActionGoal(); });
  action_.registerPreemptCallback([this] { onPreempt(); });
  action_.start();
  reconfigure_ = std::make_unique<dynamic_reconfigure::Server<energy_dwa_local_planner::EnergyDWAPlannerConfig>>(pnh_);
  reconfigure_->updateConfig(ros_conv::toConfig(params_));
  reconfigure_->setCallback([this](auto& config, uint32_t level) { onReconfigure(config, level); });
  reconfigure_ready_ = true;
  timer_ = nh_.createTimer(ros::Duration(1.0 / params_.controller_frequency), &PlannerNode::cycle, this);
  char started[512];
  std::snprintf(started, sizeof(started), "%d x %d samples over %.2f s at %.0f Hz, energy_scale %g (%s, %s), vehicle %s%s",
                params_.vx_samples, params_.vth_samples, params_.sim_time, params_.controller_frequency,
                params_.energy_scale, toString(params_.energy_predictor), toString(params_.energy_normalization),
                vehicle_.name.c_str(), scenario_ ? (", plans from world " + scenario_->name).c_str() : "");
  ROS_INFO("planner_node: %s", started);
  std_msgs::String startup;  // the same lines, latched
  startup.data = started;
  for (const std::string& line : {report.renamedLine(), report.ignoredLine()})
    if (!line.empty()) startup.data += "\n" + line;
  report_pub_ = pnh_.advertise<std_msgs::String>("parameter_report", 1, true);
  report_pub_.publish(startup);
  ROS_INFO("planner_node: no load estimate yet: the energy critic assumes the unloaded SGV (%.0f kg)", vehicle_.own.mass_kg);
}

void PlannerNode::onReconfigure(energy_dwa_local_planner::EnergyDWAPlannerConfig& config, uint32_t) {
  if (!reconfigure_ready_) return;
  try {
    // restore_defaults (as dwa_local_planner's): back to the parameters the node started with.
    if (config.restore_defaults) config = ros_conv::toConfig(start_params_);
    const PlannerParams next = ros_conv::plannerParams(config, params_);
    if (next.energy_predictor != params_.energy_predictor)
      planner_->reconfigure(next, makeTorquePredictor(next, vehicle_, sgv_));
    else
      planner_->reconfigure(next);
    params_ = next;
    monitor_.reconfigure(params_);
    timer_.setPeriod(ros::Duration(1.0 / params_.controller_frequency));
    ROS_INFO("planner_node: reconfigured (energy_scale %g)", params_.energy_scale);
  } catch (const InvalidInput& err) {
    ROS_ERROR("planner_node: rejected reconfiguration, keeping the previous parameters: %s", err.what());
    config = ros_conv::toConfig(params_);
  }
}

void PlannerNode::onMap(const nav_msgs::OccupancyGrid::ConstPtr& msg) {
  try {
    grid_ = std::make_unique<LocalGrid>(std::make_shared<const OccupancyMap>(toMap(*msg)), grid_params_);
    ROS_INFO("planner_node: map %u x %u at %.3f m", msg->info.width, msg->info.height, msg->info.resolution);
  } catch (const InvalidInput& err) {
    ROS_ERROR("planner_node: unusable map: %s", err.what());
  }
}

void PlannerNode::onScan(const sensor_msgs::LaserScan::ConstPtr& msg) {
  if (!grid_) return;
  geometry_msgs::TransformStamped t;
  try {
    t = tf_.lookupTransform(map_frame_, msg->header.frame_id, msg->header.stamp, ros::Duration(0.05));
  } catch (const tf2::TransformException& err) {
    ROS_WARN_THROTTLE(2.0, "planner_node: scan dropped, no transform %s -> %s: %s", map_frame_.c_str(),
                      msg->header.frame_id.c_str(), err.what());
    return;
  }
  LaserScanData scan;
  scan.angle_min_rad = msg->angle_min;
  scan.angle_increment_rad = msg->angle_increment;
  scan.range_min_m = msg->range_min;
  scan.range_max_m = msg->range_max;
  scan.ranges = msg->ranges;
  const Pose2D sensor{t.transform.translation.x, t.transform.translation.y, tf2::getYaw(t.transform.rotation)};
  grid_->addScan(sensor, scan);
  last_scan_ = msg->header.stamp;
}

void PlannerNode::onOdom(const nav_msgs::Odometry::ConstPtr& msg) {
  const double v = msg->twist.twist.linear.x, w = msg->twist.twist.angular.z;
  if (!std::isfinite(v) || !std::isfinite(w)) {
    ROS_WARN_THROTTLE(2.0, "planner_node: ignoring non-finite odometry twist");
    return;
  }
  velocity_ = {v, w};
  last_odom_ = msg->header.stamp;
}

void PlannerNode::onLoadEstimate(const energy_dwa_local_planner::LoadEstimate::ConstPtr& msg) {
  if (msg->quality == energy_dwa_local_planner::LoadEstimate::QUALITY_BAD || !std::isfinite(msg->mass_kg) || msg->mass_kg <= 0) {
    planner_->useNominalLoad();
    ROS_WARN("planner_node: load estimate not trusted (%s): the energy critic assumes the unloaded SGV", msg->status.c_str());
    return;
  }
  InertialParams p{msg->mass_kg, msg->com_x_m, msg->com_y_m, msg->inertia_z_kgm2};
  try {
    p.validate("load_estimate");
  } catch (const InvalidInput& err) {
    planner_->useNominalLoad();
    ROS_WARN("planner_node: load estimate rejected (%s): the energy critic assumes the unloaded SGV", err.what());
    return;
  }
  planner_->setLoad(p, true);
  ROS_INFO("planner_node: energy critic uses the estimated load: m %.1f kg, CoM (%.3f, %.3f) m (%s)", p.mass_kg,
           p.com_x_m, p.com_y_m, msg->method.c_str());
}

void PlannerNode::onPath(const nav_msgs::Path::ConstPtr& msg) {
  latest_path_ = msg;
  if (active_ && !msg->poses.empty()) startGoal(goal_);  // replanned: use it for the current goal
}

void PlannerNode::onSimpleGoal(const geometry_msgs::PoseStamped::ConstPtr& msg) {
  if (action_.isActive()) action_.setPreempted(move_base_msgs::MoveBaseResult(), "a new goal on move_base_simple/goal");
  action_goal_ = false;
  startGoal(ros_conv::fromPose(msg->pose));
}

void PlannerNode::onActionGoal() {
  const auto goal = action_.acceptNewGoal();
  action_goal_ = true;
  startGoal(ros_conv::fromPose(goal->target_pose.pose));
}

void PlannerNode::onPreempt() {
  stop();
  active_ = false;
  action_.setPreempted();
}

void PlannerNode::startGoal(const Pose2D& goal) {
  goal_ = goal;
  Pose2D robot;
  const bool have_pose = robotPose(robot);
  std::vector<Pose2D> plan;
  const auto near = [&](double x, double y) { return std::hypot(x - goal.x_m, y - goal.y_m) < 0.5; };
  if (latest_path_ && !latest_path_->poses.empty() &&
      near(latest_path_->poses.back().pose.position.x, latest_path_->poses.back().pose.position.y)) {
    for (const auto& p : latest_path_->poses) plan.push_back(ros_conv::fromPose(p.pose));
    plan.back().yaw_rad = goal.yaw_rad;
  } else if (scenario_) {
    for (const Section& s : scenario_->sections)
      if (near(s.goal.x_m, s.goal.y_m)) {
        if (have_pose) plan.push_back(robot);
        for (const PlanarWaypoint& w : s.waypoints) plan.push_back({w.x_m, w.y_m, 0.0});
        plan.back() = goal;
        break;
      }
  }
  if (plan.empty()) {  // no plan for this goal: the straight line
    if (have_pose) plan.push_back(robot);
    plan.push_back(goal);
  }
  std::string why;
  if (!planner_->setPlan(plan, &why)) {
    ROS_ERROR("planner_node: cannot use the plan: %s", why.c_str());
    finish(false, "unusable plan: " + why);
    return;
  }
  // A replanned path for the same goal continues the failure episode; another goal starts afresh.
  if (!active_ || std::hypot(goal.x_m - monitored_goal_.x_m, goal.y_m - monitored_goal_.y_m) > params_.xy_goal_tolerance ||
      std::abs(wrapAngle(goal.yaw_rad - monitored_goal_.yaw_rad)) > params_.yaw_goal_tolerance) {
    monitor_.reset();
    invalid_since_ = ros::Time();
  }
  monitored_goal_ = goal;
  active_ = true;
  ROS_INFO("planner_node: goal (%.2f, %.2f, %.2f) with a %zu-pose plan", goal.x_m, goal.y_m, goal.yaw_rad, plan.size());
}

bool PlannerNode::robotPose(Pose2D& out) {
  try {
    const auto t = tf_.lookupTransform(map_frame_, base_frame_, ros::Time(0), ros::Duration(0.05));
    out = {t.transform.translation.x, t.transform.translation.y, tf2::getYaw(t.transform.rotation)};
    return true;
  } catch (const tf2::TransformException& err) {
    ROS_WARN_THROTTLE(2.0, "planner_node: no robot pose (%s -> %s): %s", map_frame_.c_str(), base_frame_.c_str(), err.what());
    return false;
  }
}

void PlannerNode::stop() { cmd_pub_.publish(geometry_msgs::Twist()); }

void PlannerNode::finish(bool success, const std::string& why) {
  stop();
  active_ = false;
  if (action_goal_ && action_.isActive()) {
    if (success) action_.setSucceeded(move_base_msgs::MoveBaseResult(), why);
    else action_.setAborted(move_base_msgs::MoveBaseResult(), why);
  }
  ROS_INFO("planner_node: %s", why.c_str());
}

void PlannerNode::cycle(const ros::TimerEvent&) {
  Pose2D here;  // the footprint also between goals: RViz shows where the SGV is
  if (footprint_pub_.getNumSubscribers() > 0 && robotPose(here))
    footprint_pub_.publish(ros_conv::footprintPolygon(planner_->footprint(), here, map_frame_, ros::Time()));  // latest tf
  if (!active_) return;
  const ros::Time now = ros::Time::now();
  const auto stale = [&](const ros::Time& t, double limit) { return t.isZero() || (now - t).toSec() > limit; };
  Pose2D robot;
  std::string blocked;
  if (!grid_) blocked = "no map yet";
  else if (stale(last_odom_, odom_timeout_s_)) blocked = "odometry is stale";
  else if (stale(last_scan_, scan_timeout_s_)) blocked = "the scan is stale";
  else if (!robotPose(robot)) blocked = "no robot pose";
  PlanningResult result;
  if (blocked.empty()) {
    grid_->update(robot.x_m, robot.y_m);
    result = planner_->computeVelocity(robot, velocity_, *grid_);
    if (result.status == PlannerStatus::kGoalReached) {
      finish(true, "goal reached");
      return;
    }
    // No admissible trajectory, or standing still away from the goal beyond standstill_patience_s:
    // failing, with the reason logged once per episode (progress_monitor.hpp).
    const ProgressVerdict& verdict =
        monitor_.update(now.toSec(), robot, std::hypot(goal_.x_m - robot.x_m, goal_.y_m - robot.y_m), result,
                        planner_->rollouts().batch);
    publishDebug(robot, result, verdict.failing);
    if (verdict.resumed) ROS_INFO("planner_node: making progress again");
    if (verdict.failing) {
      if (verdict.first)
        ROS_WARN("planner_node: cannot make progress: %s; stopped, aborting the goal if this lasts %s s",
                 verdict.reason.c_str(), formatNumber(params_.no_valid_patience_s).c_str());
      blocked = verdict.reason;
    }
  } else {
    ROS_WARN_THROTTLE(1.0, "planner_node: stopped: %s", blocked.c_str());
  }
  if (!blocked.empty()) {
    stop();
    if (invalid_since_.isZero()) invalid_since_ = now;
    if ((now - invalid_since_).toSec() > params_.no_valid_patience_s)
      finish(false, "aborted after failing for " + formatNumber(params_.no_valid_patience_s) + " s: " + blocked);
    return;
  }
  invalid_since_ = ros::Time();
  ROS_DEBUG_THROTTLE(1.0, "planner_node: %s, cmd (%.3f, %.3f), %d admissible, v %.3f", toString(result.status),
                     result.command.v_mps, result.command.omega_rps, result.admissible, velocity_.v_mps);
  geometry_msgs::Twist cmd;
  cmd.linear.x = result.command.v_mps;
  cmd.angular.z = result.command.omega_rps;
  cmd_pub_.publish(cmd);
  if (action_goal_ && action_.isActive()) {
    move_base_msgs::MoveBaseFeedback fb;
    fb.base_position.header.stamp = now;
    fb.base_position.header.frame_id = map_frame_;
    fb.base_position.pose = ros_conv::toPose(robot);
    action_.publishFeedback(fb);
  }
}

void PlannerNode::publishDebug(const Pose2D&, const PlanningResult& result, bool failing) {
  const ros::Time now = ros::Time::now();
  const bool searched = result.status == PlannerStatus::kFollowing || result.status == PlannerStatus::kNoValidTrajectory;
  if (result.chosen >= 0 && !failing && local_plan_pub_.getNumSubscribers() > 0)
    local_plan_pub_.publish(ros_conv::chosenTrajectory(planner_->rollouts(), result.chosen, map_frame_, now));
  if (global_plan_pub_.getNumSubscribers() > 0)  // the part of the plan the planner follows
    global_plan_pub_.publish(ros_conv::toPath(planner_->localPlan(), map_frame_, now));
  if (!searched) return;
  if (markers_pub_.getNumSubscribers() > 0) markers_pub_.publish(ros_conv::candidateMarkers(*planner_, map_frame_, now));
  if (publish_traj_pc_) traj_cloud_pub_.publish(ros_conv::trajectoryCloud(planner_->rollouts(), cloud_frame_, now));
  if (publish_cost_grid_pc_) cost_cloud_pub_.publish(ros_conv::costGridCloud(*planner_, grid_->field(), cloud_frame_, now));
}

}  // namespace edwa
