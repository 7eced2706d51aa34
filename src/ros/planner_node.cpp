#include "energy_dwa_local_planner/ros/planner_node.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include <sensor_msgs/PointCloud2.h>
#include <std_msgs/String.h>
#include <tf2/utils.h>
#include <tf2_geometry_msgs/tf2_geometry_msgs.h>
#include <visualization_msgs/MarkerArray.h>

#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/planning/torque_predictor_factory.hpp"
#include "energy_dwa_local_planner/ros/conversions.hpp"
#include "energy_dwa_local_planner/ros/planner_debug.hpp"
#include "energy_dwa_local_planner/ros/planner_host.hpp"
#include "energy_dwa_local_planner/ros/planner_params_ros.hpp"
#include "energy_dwa_local_planner/ros/stamps.hpp"

namespace edwa {

namespace {

constexpr double kGoalTfTimeoutS = 0.2;  // a goal in another frame waits this long for its transform
constexpr double kJumpM = 1.0;           // m between two cycles: the robot was moved (reset), not driven
constexpr std::size_t kMaxScanRays = 100000; // a scan with more rays is refused (real scanners have a few thousand)

template <typename T>
T param(ros::NodeHandle& nh, const std::string& name, const T& fallback) {
  T value;
  nh.param<T>(name, value, fallback);
  return value;
}

// A ROS occupancy grid as the core's map (100 occupied, 0 free, −1 unknown; both row-major from
// the bottom-left cell).
OccupancyMap toMap(const nav_msgs::OccupancyGrid& g) {
  const geometry_msgs::Quaternion& q = g.info.origin.orientation;
  if (!(std::abs(q.x) < 1e-6 && std::abs(q.y) < 1e-6 && std::abs(q.z) < 1e-6))
    throw InvalidInput("map.info.origin.orientation", "(" + formatNumber(q.x) + ", " + formatNumber(q.y) + ", " +
                       formatNumber(q.z) + ", " + formatNumber(q.w) + ")", "no rotation (rotated maps are not supported)");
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
  ros_conv::HostConfig config = ros_conv::loadHostConfig(pnh_);
  sgv_ = std::move(config.sgv);
  ros_conv::ParamReport report;
  params_ = ros_conv::plannerParams(pnh_, config.file, ros_conv::plannerNodeOptionNames(), &report);
  monitor_.reconfigure(params_);
  start_params_ = params_;
  const std::string world = param<std::string>(pnh_, "world", "");
  if (!world.empty()) scenario_ = loadScenario(scenarioPath(world), sgv_);
  vehicle_ = ros_conv::hostVehicle(sgv_, param<std::string>(pnh_, "vehicle", ""), scenario_ ? &*scenario_ : nullptr);
  map_frame_ = param<std::string>(pnh_, "map_frame", "map");
  base_frame_ = param<std::string>(pnh_, "base_frame", "base_link");
  odom_timeout_s_ = param<double>(pnh_, "odom_timeout_s", 0.5);
  scan_timeout_s_ = param<double>(pnh_, "scan_timeout_s", 1.0);
  requirePositive(odom_timeout_s_, "~odom_timeout_s");
  requirePositive(scan_timeout_s_, "~scan_timeout_s");
  input_timeout_wall_s_ = param<double>(pnh_, "input_timeout_wall_s", input_timeout_wall_s_);
  requireInRange(input_timeout_wall_s_, 0.05, 3600.0, "~input_timeout_wall_s");
  max_cycle_s_ = param<double>(pnh_, "max_cycle_s", max_cycle_s_);
  requireInRange(max_cycle_s_, 0.001, 60.0, "~max_cycle_s");
  progress_timeout_s_ = param<double>(pnh_, "progress_timeout_s", progress_timeout_s_);
  requireInRange(progress_timeout_s_, 0.0, 1e6, "~progress_timeout_s");
  grid_params_.window_m = param<double>(pnh_, "local_window_m", grid_params_.window_m);
  grid_params_.obstacle_range_m = param<double>(pnh_, "obstacle_range_m", grid_params_.obstacle_range_m);
  grid_params_.raytrace_range_m = param<double>(pnh_, "raytrace_range_m", grid_params_.raytrace_range_m);
  grid_params_.validate("~");
  publish_traj_pc_ = param<bool>(pnh_, "publish_traj_pc", false);
  publish_cost_grid_pc_ = param<bool>(pnh_, "publish_cost_grid_pc", false);
  cloud_frame_ = param<std::string>(pnh_, "global_frame_id", map_frame_);
  const std::string odom_topic = param<std::string>(pnh_, "odom_topic", "odom");
  planner_ = std::make_unique<DwaPlanner>(params_, vehicle_, sgv_, makeTorquePredictor(params_, vehicle_, sgv_));
  load_input_.setVehicle(vehicle_);
  cycle_timer_.configure("planner_node cycle", {"local grid"}, planner_->stageNames(), {"progress and publish"});

  cmd_pub_ = nh_.advertise<geometry_msgs::Twist>("cmd_vel", 5);
  local_plan_pub_ = pnh_.advertise<nav_msgs::Path>("local_plan", 2);
  global_plan_pub_ = pnh_.advertise<nav_msgs::Path>("global_plan", 2);
  footprint_pub_ = pnh_.advertise<geometry_msgs::PolygonStamped>("footprint", 2);
  markers_pub_ = pnh_.advertise<visualization_msgs::MarkerArray>("candidates", 2);
  traj_cloud_pub_ = pnh_.advertise<sensor_msgs::PointCloud2>("trajectory_cloud", 1);
  cost_cloud_pub_ = pnh_.advertise<sensor_msgs::PointCloud2>("cost_cloud", 1);
  map_sub_ = nh_.subscribe("map", 1, &PlannerNode::onMap, this);
  scan_sub_ = nh_.subscribe("scan", 5, &PlannerNode::onScan, this);
  odom_.subscribe(nh_, odom_topic);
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
  // On wall time: with /use_sim_time a dead simulator also stops the clock, and with it timer_.
  watchdog_ = nh_.createWallTimer(ros::WallDuration(0.1), &PlannerNode::watchdog, this);
  char started[512];
  std::snprintf(started, sizeof(started), "%d x %d samples over %.2f s at %.0f Hz, energy_scale %g (%s, %s), vehicle %s%s",
                params_.vx_samples, params_.vth_samples, params_.sim_time, params_.controller_frequency,
                params_.energy_scale, toString(params_.energy_predictor), toString(params_.energy_normalization),
                vehicle_.name.c_str(), scenario_ ? (", plans from world " + scenario_->name).c_str() : "");
  report_pub_ = ros_conv::publishStartup(pnh_, "planner_node", started, report);
  ROS_INFO("planner_node: no load estimate yet: the energy critic assumes the unloaded SGV (%.0f kg)", vehicle_.own.mass_kg);
}

void PlannerNode::onReconfigure(energy_dwa_local_planner::EnergyDWAPlannerConfig& config, uint32_t) {
  if (!reconfigure_ready_) return;
  std::string error;
  if (ros_conv::applyReconfigure(config, {*planner_, params_, start_params_, monitor_, vehicle_, sgv_}, nullptr, &error)) {
    timer_.setPeriod(ros::Duration(1.0 / params_.controller_frequency));
    ROS_INFO("planner_node: reconfigured (energy_scale %g)", params_.energy_scale);
  } else {
    ROS_ERROR("planner_node: rejected reconfiguration, keeping the previous parameters: %s", error.c_str());
  }
}

void PlannerNode::onMap(const nav_msgs::OccupancyGrid::ConstPtr& msg) {
  try {
    auto map = std::make_shared<const OccupancyMap>(toMap(*msg));
    grid_ = std::make_unique<LocalGrid>(map, grid_params_);
    map_ = std::move(map);
    ROS_INFO("planner_node: map %u x %u at %.3f m", msg->info.width, msg->info.height, msg->info.resolution);
  } catch (const InvalidInput& err) {
    ROS_ERROR("planner_node: unusable map: %s", err.what());
  }
}

void PlannerNode::onScan(const sensor_msgs::LaserScan::ConstPtr& msg) {
  if (!grid_) return;
  if (ros_conv::aheadOfClock(msg->header.stamp, ros::Time::now())) {
    ROS_WARN_THROTTLE(2.0, "planner_node: scan dropped: stamped %.3f s, ahead of the clock (%.3f s)",
                      msg->header.stamp.toSec(), ros::Time::now().toSec());
    return;
  }
  // A real scanner has a few thousand rays; each ray is traced through the local grid.
  if (msg->ranges.size() > kMaxScanRays || !std::isfinite(msg->angle_min) || !std::isfinite(msg->angle_increment) ||
      !std::isfinite(msg->range_max)) {
    ROS_WARN_THROTTLE(2.0, "planner_node: scan dropped: %zu ranges, angle_min %g, angle_increment %g, range_max %g "
                      "(expected at most %zu ranges and finite angles and range_max)",
                      msg->ranges.size(), msg->angle_min, msg->angle_increment, msg->range_max, kMaxScanRays);
    return;
  }
  geometry_msgs::TransformStamped t;
  try {
    t = tf_.lookupTransform(map_frame_, msg->header.frame_id, msg->header.stamp, ros::Duration(0.05));
  } catch (const std::exception& err) {  // tf2's, or ros::Duration's runtime_error for a stamp out of range
    ROS_WARN_THROTTLE(2.0, "planner_node: scan dropped, no transform %s -> %s at %.3f s: %s", map_frame_.c_str(),
                      msg->header.frame_id.c_str(), msg->header.stamp.toSec(), err.what());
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

void PlannerNode::onLoadEstimate(const energy_dwa_local_planner::LoadEstimate::ConstPtr& msg) {
  // The plugin's rule (LoadEstimateInput): GOOD or WEAK estimates this vehicle can carry.
  const ros_conv::LoadEstimateInput::Decision d = load_input_.onEstimate(*msg);
  try {
    if (d.estimated()) planner_->setLoad(d.load, true);
    else planner_->useNominalLoad();
  } catch (const InvalidInput& err) {
    planner_->useNominalLoad();
    ROS_ERROR("planner_node: load not usable (%s): the energy critic assumes the unloaded SGV", err.what());
    return;
  }
  if (!d.changed) return;
  if (d.estimated())
    ROS_INFO("planner_node: energy critic uses the estimated load: m %.1f kg, CoM (%.3f, %.3f) m (%s)", d.load.mass_kg,
             d.load.com_x_m, d.load.com_y_m, d.detail.c_str());
  else
    ROS_WARN("planner_node: load estimate not used (%s): the energy critic assumes the unloaded SGV", d.detail.c_str());
}

void PlannerNode::onPath(const nav_msgs::Path::ConstPtr& msg) {
  latest_path_ = msg;
  if (active_ && !msg->poses.empty()) startGoal(goal_);  // replanned: use it for the current goal
}

void PlannerNode::onSimpleGoal(const geometry_msgs::PoseStamped::ConstPtr& msg) {
  if (action_.isActive()) action_.setPreempted(move_base_msgs::MoveBaseResult(), "a new goal on move_base_simple/goal");
  action_goal_ = false;
  newGoal(*msg);
}

void PlannerNode::onActionGoal() {
  const auto goal = action_.acceptNewGoal();
  action_goal_ = true;
  newGoal(goal->target_pose);
}

void PlannerNode::newGoal(const geometry_msgs::PoseStamped& target) {
  Pose2D goal;
  std::string why;
  if (!goalInMap(target, goal, why) || !goalOnMap(goal, why)) {
    ROS_ERROR("planner_node: goal rejected: %s", why.c_str());
    active_ = true;  // so that finish() ends it (and an action goal gets the reason)
    finish(false, "goal rejected: " + why);
    return;
  }
  progress_since_ = ros::Time::now();
  best_distance_m_ = std::numeric_limits<double>::infinity();
  have_last_robot_ = false;
  halted_ = false;
  goal_wall_ = ros::WallTime::now();
  startGoal(goal);
}

// The goal in map_frame_: as given when it is in that frame (or in none), else transformed with
// tf2 at its stamp (the latest transform for stamp 0); a frame tf2 cannot reach is an error.
bool PlannerNode::goalInMap(const geometry_msgs::PoseStamped& target, Pose2D& goal, std::string& why) {
  const geometry_msgs::Pose& p = target.pose;
  const double q = p.orientation.x * p.orientation.x + p.orientation.y * p.orientation.y +
                   p.orientation.z * p.orientation.z + p.orientation.w * p.orientation.w;
  if (!std::isfinite(p.position.x) || !std::isfinite(p.position.y) || !std::isfinite(q) || q < 1e-6) {
    why = "target_pose = (" + formatNumber(p.position.x) + ", " + formatNumber(p.position.y) + "), orientation (" +
          formatNumber(p.orientation.x) + ", " + formatNumber(p.orientation.y) + ", " + formatNumber(p.orientation.z) +
          ", " + formatNumber(p.orientation.w) + "): expected finite coordinates and a non-zero orientation quaternion";
    return false;
  }
  std::string frame = target.header.frame_id;
  if (!frame.empty() && frame[0] == '/') frame.erase(0, 1);
  if (frame.empty() || frame == map_frame_) {
    goal = ros_conv::fromPose(p);
    return true;
  }
  // A stamp beyond 2^31 s makes tf2 throw std::runtime_error (from ros::Duration), not a tf2
  // exception: such a goal is refused before tf2 sees it (found by test_hostile_messages).
  if (ros_conv::aheadOfClock(target.header.stamp, ros::Time::now())) {
    why = "target_pose.header.stamp = " + formatNumber(target.header.stamp.toSec()) + " s: expected at most " +
          formatNumber(ros_conv::kMaxStampAheadS) + " s ahead of the clock (" + formatNumber(ros::Time::now().toSec()) +
          " s), or 0 for the latest transform";
    return false;
  }
  try {
    geometry_msgs::PoseStamped in = target, out;
    in.header.frame_id = frame;
    tf_.transform(in, out, map_frame_, ros::Duration(kGoalTfTimeoutS));
    goal = ros_conv::fromPose(out.pose);
    ROS_INFO("planner_node: goal in frame '%s' is (%.2f, %.2f, %.2f) in %s", frame.c_str(), goal.x_m, goal.y_m,
             goal.yaw_rad, map_frame_.c_str());
    return true;
  } catch (const tf2::TransformException& err) {
    why = "target_pose.header.frame_id = '" + target.header.frame_id + "': expected " + map_frame_ +
          " or a frame with a transform to it (" + err.what() + ")";
    return false;
  } catch (const std::runtime_error& err) {  // ros::Time / ros::Duration out of range inside tf2
    why = "target_pose.header.stamp = " + formatNumber(target.header.stamp.toSec()) + " s: " + err.what();
    return false;
  }
}

// The SGV must be able to stand at the goal: inside the map and off its occupied cells.
bool PlannerNode::goalOnMap(const Pose2D& goal, std::string& why) const {
  if (!map_) return true;  // checked against the lidar as it drives
  const std::string problem = map_->bodyProblem(goal, vehicle_.body_length_m, vehicle_.body_width_m);
  if (problem.empty()) return true;
  why = "goal = (" + formatNumber(goal.x_m) + ", " + formatNumber(goal.y_m) + ", " + formatNumber(goal.yaw_rad) +
        "): expected a pose where the SGV can stand (" + problem + ")";
  return false;
}

void PlannerNode::onPreempt() {
  stop();
  active_ = false;
  halted_ = false;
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

void PlannerNode::halt(const std::string& why) {
  if (halted_) return;
  halted_ = true;
  stop();
  ROS_WARN("planner_node: stopped (zero velocity published once, then none until it can plan): %s", why.c_str());
}

void PlannerNode::fail(const ros::Time& now, const std::string& why) {
  if (invalid_since_.isZero()) invalid_since_ = now;
  if ((now - invalid_since_).toSec() > params_.no_valid_patience_s)
    finish(false, "aborted after failing for " + formatNumber(params_.no_valid_patience_s) + " s: " + why);
}

void PlannerNode::watchdog(const ros::WallTimerEvent&) {
  if (!active_) return;
  const ros::WallTime now = ros::WallTime::now();
  const ros::WallTime since = std::max(odom_.receivedWall(), goal_wall_);
  const double silent_s = (now - since).toSec();
  if (silent_s <= input_timeout_wall_s_) return;
  char why[256];
  std::snprintf(why, sizeof(why),
                "no odometry for %.1f s of wall time (input_timeout_wall_s %s): the simulator or the base driver is "
                "dead, or the clock stopped",
                silent_s, formatNumber(input_timeout_wall_s_).c_str());
  halt(why);
  if (silent_s > input_timeout_wall_s_ + params_.no_valid_patience_s)
    finish(false, "aborted after failing for " + formatNumber(params_.no_valid_patience_s) + " s: " + why);
}

void PlannerNode::logProfile(bool force) {
  if (!force && !cycle_timer_.logDue(30.0)) return;
  const std::uint64_t cycles = cycle_timer_.profile().cycles(0);
  if (cycles == 0) return;
  cycle_timer_.profile().format(profile_line_, sizeof profile_line_);
  ROS_INFO("planner_node: cycle stages over %llu cycles (median/p99 ms): %s", static_cast<unsigned long long>(cycles),
           profile_line_);
}

void PlannerNode::finish(bool success, const std::string& why) {
  if (!halted_) stop();
  halted_ = false;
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
  // In double seconds: a ros::Duration throws beyond 2^31 s.
  const auto stale = [&](const ros::Time& t, double limit) { return t.isZero() || now.toSec() - t.toSec() > limit; };
  Pose2D robot;
  std::string missing, odom_why;  // an input is missing or stale: zero velocity once, then silence
  if (!grid_) missing = "no map yet";
  else if (!odom_.latest(now, odom_timeout_s_, velocity_, odom_why)) missing = odom_why;
  else if (stale(last_scan_, scan_timeout_s_))
    missing = "the scan is stale (scan_timeout_s " + formatNumber(scan_timeout_s_) + ")";
  else if (!robotPose(robot)) missing = "no robot pose";
  if (!missing.empty()) {
    halt(missing);
    fail(now, missing);
    return;
  }
  // A jump no drive makes in one cycle (a simulator reset, a relocalisation): plan again from here,
  // so that nothing of the old approach (a latched goal tolerance) carries over, and forget the
  // lidar's obstacles (scans stamped across the jump were placed with a pose tf2 interpolated
  // between the old and the new one: phantom walls).
  if (have_last_robot_ && std::hypot(robot.x_m - last_robot_.x_m, robot.y_m - last_robot_.y_m) > kJumpM) {
    ROS_WARN("planner_node: the robot moved %.2f m between two cycles (a reset?): planning again from here, lidar "
             "obstacles cleared",
             std::hypot(robot.x_m - last_robot_.x_m, robot.y_m - last_robot_.y_m));
    grid_->clearObstacles();
    startGoal(goal_);
    if (!active_) return;
    best_distance_m_ = std::numeric_limits<double>::infinity();
    progress_since_ = now;
  }
  last_robot_ = robot;
  have_last_robot_ = true;
  std::string blocked;
  PlanningResult result;
  cycle_timer_.begin();
  struct CycleEnd {  // every return of this planning cycle is timed
    PlannerNode& self;
    ~CycleEnd() {
      self.cycle_timer_.end();
      self.logProfile(false);
    }
  } cycle_end{*this};
  {
    grid_->clearFootprint(robot, planner_->footprint().length_m, planner_->footprint().width_m);
    grid_->update(robot.x_m, robot.y_m);
    cycle_timer_.markBefore(0);
    result = planner_->computeVelocity(robot, velocity_, *grid_);
    cycle_timer_.plannerDone(planner_->lastStages());
    const double took_s = (ros::Time::now() - now).toSec();
    if (took_s > max_cycle_s_) {  // the command is for a robot that has moved on: not sent
      char why[192];
      std::snprintf(why, sizeof(why), "planner overrun: the cycle took %.2f s (max_cycle_s %s); reduce vx_samples, "
                    "vth_samples or sim_time", took_s, formatNumber(max_cycle_s_).c_str());
      halt(why);
      fail(ros::Time::now(), why);
      return;
    }
    if (took_s > 1.0 / params_.controller_frequency)
      ROS_WARN_THROTTLE(5.0, "planner_node: the cycle took %.3f s, longer than its period %.3f s (controller_frequency): "
                        "commands come late", took_s, 1.0 / params_.controller_frequency);
    if (result.status == PlannerStatus::kGoalReached) {
      finish(true, "goal reached");
      logProfile(true);  // where the cycles' time went, up to this goal
      return;
    }
    // Every goal ends: one whose plan left to drive has not shrunk by xy_goal_tolerance for
    // progress_timeout_s is aborted (at the goal, stopping and turning are progress).
    const double remaining = planner_->remainingPlanM();
    if (remaining < best_distance_m_ - params_.xy_goal_tolerance || result.status == PlannerStatus::kStoppingAtGoal ||
        result.status == PlannerStatus::kRotatingToGoal) {
      best_distance_m_ = std::min(best_distance_m_, remaining);
      progress_since_ = now;
    } else if (progress_timeout_s_ > 0.0 && (now - progress_since_).toSec() > progress_timeout_s_) {
      char why[256];
      std::snprintf(why, sizeof(why), "aborted: no progress for %s s (progress_timeout_s): still %.2f m of the plan to "
                    "drive, %.2f m from the goal", formatNumber(progress_timeout_s_).c_str(), remaining,
                    std::hypot(goal_.x_m - robot.x_m, goal_.y_m - robot.y_m));
      finish(false, why);
      return;
    }
    // No admissible trajectory, or standing still away from the goal beyond standstill_patience_s:
    // failing, with the reason logged once per episode (progress_monitor.hpp).
    const ProgressVerdict& verdict =
        monitor_.update(now.toSec(), robot, std::hypot(goal_.x_m - robot.x_m, goal_.y_m - robot.y_m), result,
                        planner_->rollouts().batch);
    publishDebug(robot, result, verdict.failing);
    cycle_timer_.markAfter(0);
    if (verdict.resumed) ROS_INFO("planner_node: making progress again");
    if (verdict.failing) {
      if (verdict.first)
        ROS_WARN("planner_node: cannot make progress: %s; stopped, aborting the goal if this lasts %s s",
                 verdict.reason.c_str(), formatNumber(params_.no_valid_patience_s).c_str());
      blocked = verdict.reason;
    }
  }
  if (!blocked.empty()) {
    stop();  // the planner fails: zero every cycle, as move_base does while its controller fails
    halted_ = false;
    fail(now, blocked);
    return;
  }
  invalid_since_ = ros::Time();
  if (halted_) ROS_INFO("planner_node: planning again");
  halted_ = false;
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
  if (publish_traj_pc_) traj_cloud_pub_.publish(ros_conv::trajectoryCloud(*planner_, cloud_frame_, now));
  if (publish_cost_grid_pc_) cost_cloud_pub_.publish(ros_conv::costGridCloud(*planner_, grid_->field(), cloud_frame_, now));
}

}  // namespace edwa
