#include "energy_dwa_local_planner/ros/energy_dwa_planner_ros.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <optional>
#include <string>

#include <move_base_msgs/RecoveryStatus.h>
#include <pluginlib/class_list_macros.hpp>
#include <pluginlib/exceptions.hpp>
#include <sensor_msgs/PointCloud2.h>
#include <std_msgs/String.h>
#include <visualization_msgs/MarkerArray.h>

#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/map/scenario.hpp"
#include "energy_dwa_local_planner/planning/torque_predictor_factory.hpp"
#include "energy_dwa_local_planner/ros/conversions.hpp"
#include "energy_dwa_local_planner/ros/plan_transform.hpp"
#include "energy_dwa_local_planner/ros/planner_debug.hpp"
#include "energy_dwa_local_planner/ros/planner_host.hpp"

PLUGINLIB_EXPORT_CLASS(edwa::EnergyDWAPlannerROS, nav_core::BaseLocalPlanner)

namespace edwa {

namespace {

constexpr double kPlanTfTimeoutS = 0.2;  // setPlan waits this long for the plan → costmap transform
// The plan is re-expressed in the costmap's frame when that transform (e.g. map → odom after a
// localisation update) has moved by more than this since the plan was set.
constexpr double kPlanShiftM = 0.01;
constexpr double kPlanShiftRad = 0.002;
constexpr double kProfileLogS = 30.0;  // wall time between the cycle profile's log lines
// The host's stages of HostCycleTimer, before and after the planner's.
constexpr int kPoseStage = 0, kCostmapStage = 1;
constexpr int kPublishStage = 0;

bool atGoal(PlannerStatus s) {
  return s == PlannerStatus::kStoppingAtGoal || s == PlannerStatus::kRotatingToGoal || s == PlannerStatus::kGoalReached;
}

}  // namespace

EnergyDWAPlannerROS::~EnergyDWAPlannerROS() {
  reconfigure_.reset();  // no reconfigure callback into a half-destroyed planner
  if (initialized_) logProfile(true);
}

void EnergyDWAPlannerROS::configureTimer() {
  timer_.configure("plugin cycle", {"pose and odometry", "costmap copy"}, planner_->stageNames(), {"progress and publish"});
}

void EnergyDWAPlannerROS::logProfile(bool force) {
  if (!force && !timer_.logDue(kProfileLogS)) return;
  const std::uint64_t cycles = timer_.profile().cycles(0);
  if (cycles == 0) return;
  timer_.profile().format(profile_line_, sizeof profile_line_);
  ROS_INFO("EnergyDWAPlannerROS: cycle stages over %llu cycles (median/p99 ms): %s",
           static_cast<unsigned long long>(cycles), profile_line_);
}

void EnergyDWAPlannerROS::initialize(std::string name, tf2_ros::Buffer* tf, costmap_2d::Costmap2DROS* costmap_ros) {
  if (initialized_) {
    ROS_WARN("EnergyDWAPlannerROS: already initialised, doing nothing");
    return;
  }
  if (!tf || !costmap_ros) throw pluginlib::PluginlibException("EnergyDWAPlannerROS: initialize() needs tf and a costmap");
  name_ = name;
  tf_ = tf;
  costmap_ros_ = costmap_ros;
  global_frame_ = costmap_ros_->getGlobalFrameID();
  ros::NodeHandle nh, pnh("~/" + name), host("~");
  std::string odom_topic, load_topic, vehicle_source;
  ros_conv::ParamReport report;
  try {
    ros_conv::HostConfig config = ros_conv::loadHostConfig(pnh);
    sgv_ = std::move(config.sgv);
    params_ = ros_conv::plannerParams(pnh, config.file, ros_conv::pluginOptionNames(), &report);
    // The control period is move_base's: it calls at its controller_frequency (default 20 Hz),
    // searched from its own namespace upwards (a different one in this planner's namespace is
    // named in the warning line).
    std::string key;
    double rate = 20.0;
    if (host.searchParam("controller_frequency", key)) host.getParam(key, rate);
    requireInRange(rate, 0.5, 200.0, key.empty() ? host.resolveName("controller_frequency") : key);
    XmlRpc::XmlRpcValue own;
    if (!pnh.getParam(pnh.getNamespace(), own)) own = XmlRpc::XmlRpcValue();
    ros_conv::useHostRate(params_, rate, own, report);
    params_.validate(pnh.getNamespace() + "/");
    // The SGV: the `vehicle` parameter, else the preset the world's scenario drives, else the default.
    const std::string vehicle = pnh.param<std::string>("vehicle", ""), world = pnh.param<std::string>("world", "");
    std::optional<Scenario> scenario;  // only for its vehicle, and only when ~vehicle is not set
    if (vehicle.empty() && !world.empty()) scenario = loadScenario(scenarioPath(world), sgv_);
    vehicle_ = ros_conv::hostVehicle(sgv_, vehicle, scenario ? &*scenario : nullptr, &vehicle_source);
    odom_timeout_s_ = pnh.param<double>("odom_timeout_s", 0.5);
    requirePositive(odom_timeout_s_, pnh.resolveName("odom_timeout_s"));
    odom_topic = pnh.param<std::string>("odom_topic", "odom");
    load_topic = pnh.param<std::string>("load_topic", "load_estimate");
    publish_traj_pc_ = pnh.param<bool>("publish_traj_pc", false);
    publish_cost_grid_pc_ = pnh.param<bool>("publish_cost_grid_pc", false);
    cloud_frame_ = pnh.param<std::string>("global_frame_id", global_frame_);
    planner_ = std::make_unique<DwaPlanner>(params_, vehicle_, sgv_, makeTorquePredictor(params_, vehicle_, sgv_));
    load_input_.setVehicle(vehicle_);
  } catch (const std::exception& err) {  // InvalidInput names the parameter and the value
    ROS_FATAL("EnergyDWAPlannerROS: invalid configuration: %s", err.what());
    throw pluginlib::PluginlibException(std::string("EnergyDWAPlannerROS: invalid configuration: ") + err.what());
  }
  start_params_ = params_;
  monitor_.reconfigure(params_);
  configureTimer();
  view_ = std::make_unique<Costmap2DView>(costmap_ros_->getCostmap());

  // The planner checks collisions with the SGV's true body, not the costmap's footprint; a
  // costmap footprint of another size inflates differently from what the planner assumes.
  const std::vector<geometry_msgs::Point>& fp = costmap_ros_->getUnpaddedRobotFootprint();
  if (!fp.empty()) {
    double x0 = fp[0].x, x1 = fp[0].x, y0 = fp[0].y, y1 = fp[0].y;
    for (const auto& p : fp) x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
    if (std::abs((x1 - x0) - vehicle_.body_length_m) > 0.05 || std::abs((y1 - y0) - vehicle_.body_width_m) > 0.05)
      ROS_WARN("EnergyDWAPlannerROS: the costmap's footprint is %.2f x %.2f m but the SGV '%s' is %.2f x %.2f m; the "
               "planner checks collisions with the SGV's body: set the costmap's footprint to match",
               x1 - x0, y1 - y0, vehicle_.name.c_str(), vehicle_.body_length_m, vehicle_.body_width_m);
  }

  char started[512];
  std::snprintf(started, sizeof(started),
                "%d x %d samples over %.2f s at %.0f Hz (move_base's controller_frequency), energy_scale %g (%s, %s), "
                "vehicle %s (%s), costmap frame %s, odometry %s",
                params_.vx_samples, params_.vth_samples, params_.sim_time, params_.controller_frequency, params_.energy_scale,
                toString(params_.energy_predictor), toString(params_.energy_normalization), vehicle_.name.c_str(),
                vehicle_source.c_str(), global_frame_.c_str(), nh.resolveName(odom_topic).c_str());
  report_pub_ = ros_conv::publishStartup(pnh, "EnergyDWAPlannerROS", started, report);
  ROS_INFO("EnergyDWAPlannerROS: no load estimate yet on %s: the energy critic assumes the unloaded SGV (%.0f kg)",
           nh.resolveName(load_topic).c_str(), vehicle_.own.mass_kg);

  local_plan_pub_ = pnh.advertise<nav_msgs::Path>("local_plan", 1);
  global_plan_pub_ = pnh.advertise<nav_msgs::Path>("global_plan", 1);
  markers_pub_ = pnh.advertise<visualization_msgs::MarkerArray>("candidates", 1);
  footprint_pub_ = pnh.advertise<geometry_msgs::PolygonStamped>("footprint", 1);
  traj_cloud_pub_ = pnh.advertise<sensor_msgs::PointCloud2>("trajectory_cloud", 1);
  cost_cloud_pub_ = pnh.advertise<sensor_msgs::PointCloud2>("cost_cloud", 1);
  odom_.subscribe(nh, odom_topic);
  load_sub_ = nh.subscribe(load_topic, 2, &EnergyDWAPlannerROS::onLoadEstimate, this);
  // move_base announces each recovery behaviour it runs on ~recovery_status: after one (the
  // costmaps cleared, say) a command that moves is passed on again (progress_monitor.hpp).
  recovery_sub_ = host.subscribe<move_base_msgs::RecoveryStatus>(
      "recovery_status", 4, [this](const move_base_msgs::RecoveryStatus::ConstPtr& m) {
        std::lock_guard<std::mutex> lock(mutex_);
        monitor_.retry();
        ROS_INFO("EnergyDWAPlannerROS: move_base ran recovery behaviour %u of %u (%s): a command that moves is "
                 "passed on again",
                 m->current_recovery_number + 1, m->total_number_of_recoveries, m->recovery_behavior_name.c_str());
      });
  reconfigure_ = std::make_unique<dynamic_reconfigure::Server<energy_dwa_local_planner::EnergyDWAPlannerConfig>>(
      reconfigure_mutex_, pnh);
  {
    boost::recursive_mutex::scoped_lock lock(reconfigure_mutex_);
    reconfigure_->updateConfig(ros_conv::toConfig(params_));
  }
  reconfigure_->setCallback([this](auto& config, uint32_t level) { onReconfigure(config, level); });
  reconfigure_ready_ = true;
  initialized_ = true;
}

bool EnergyDWAPlannerROS::rejectPlan(const std::string& why) {
  have_plan_ = false;
  planner_->setPlan({}, nullptr);  // drops the previous plan
  ROS_ERROR("EnergyDWAPlannerROS: plan rejected: %s", why.c_str());
  return false;
}

bool EnergyDWAPlannerROS::setPlan(const std::vector<geometry_msgs::PoseStamped>& plan) {
  if (!initialized_) {
    ROS_ERROR("EnergyDWAPlannerROS: setPlan() before initialize()");
    return false;
  }
  try {
    std::lock_guard<std::mutex> lock(mutex_);
    std::string why;
    if (!ros_conv::planFromMsg(plan, plan_source_, plan_frame_, why)) return rejectPlan(why);
    if (!ros_conv::lookupPlanar(*tf_, global_frame_, plan_frame_, kPlanTfTimeoutS, plan_to_global_, why))
      return rejectPlan(why);
    ros_conv::transformPoses(plan_to_global_, plan_source_, plan_global_);
    // move_base hands over a new plan for every replanning, also after this planner failed and
    // after each recovery: the failure episode goes on unless the goal is another one.
    const bool same_goal = have_plan_ && !plan_global_.empty() &&
                           std::hypot(plan_global_.back().x_m - goal_.x_m, plan_global_.back().y_m - goal_.y_m) <=
                               params_.xy_goal_tolerance &&
                           std::abs(wrapAngle(plan_global_.back().yaw_rad - goal_.yaw_rad)) <= params_.yaw_goal_tolerance;
    if (!planner_->setPlan(plan_global_, &why)) return rejectPlan(why);
    if (!same_goal) monitor_.reset();
    goal_ = plan_global_.back();
    have_plan_ = true;
    goal_logged_ = false;
    last_status_ = PlannerStatus::kNoPlan;
    ROS_DEBUG("EnergyDWAPlannerROS: new plan, %zu poses in %s", plan.size(), plan_frame_.c_str());
    return true;
  } catch (const std::exception& err) {
    ROS_ERROR("EnergyDWAPlannerROS: plan rejected: %s", err.what());
  } catch (...) {
    ROS_ERROR("EnergyDWAPlannerROS: plan rejected: unknown error");
  }
  have_plan_ = false;
  return false;
}

bool EnergyDWAPlannerROS::computeVelocityCommands(geometry_msgs::Twist& cmd_vel) {
  cmd_vel = geometry_msgs::Twist();
  if (!initialized_) {
    ROS_ERROR_THROTTLE(1.0, "EnergyDWAPlannerROS: computeVelocityCommands() before initialize()");
    return false;
  }
  try {
    return plan(cmd_vel);
  } catch (const std::exception& err) {
    ROS_ERROR_THROTTLE(1.0, "EnergyDWAPlannerROS: no command: %s", err.what());
  } catch (...) {
    ROS_ERROR_THROTTLE(1.0, "EnergyDWAPlannerROS: no command: unknown error");
  }
  cmd_vel = geometry_msgs::Twist();
  return false;
}

bool EnergyDWAPlannerROS::plan(geometry_msgs::Twist& cmd_vel) {
  std::lock_guard<std::mutex> lock(mutex_);
  timer_.begin();
  struct CycleEnd {  // every return of this cycle is timed
    EnergyDWAPlannerROS& self;
    ~CycleEnd() {
      self.timer_.end();
      self.logProfile(false);
    }
  } cycle_end{*this};
  if (!have_plan_) {
    ROS_ERROR_THROTTLE(1.0, "EnergyDWAPlannerROS: no command: no usable plan");
    return false;
  }
  geometry_msgs::PoseStamped pose;
  if (!costmap_ros_->getRobotPose(pose)) {  // logs the tf error itself
    ROS_ERROR_THROTTLE(1.0, "EnergyDWAPlannerROS: no command: no robot pose in %s", global_frame_.c_str());
    return false;
  }
  const Pose2D robot = ros_conv::fromPose(pose.pose);
  BodyVelocity velocity;
  std::string why;
  if (!odom_.latest(ros::Time::now(), odom_timeout_s_, velocity, why) || !followPlanFrame(why)) {
    ROS_ERROR_THROTTLE(1.0, "EnergyDWAPlannerROS: no command: %s", why.c_str());
    return false;
  }
  timer_.markBefore(kPoseStage);
  view_->update(robot.x_m, robot.y_m);
  timer_.markBefore(kCostmapStage);
  const PlanningResult result = planner_->computeVelocity(robot, velocity, *view_);
  timer_.plannerDone(planner_->lastStages());
  last_status_ = result.status;
  const ProgressVerdict& verdict =
      monitor_.update(ros::Time::now().toSec(), robot, std::hypot(goal_.x_m - robot.x_m, goal_.y_m - robot.y_m), result,
                      planner_->rollouts().batch);
  publish(robot, result, verdict.failing);
  timer_.markAfter(kPublishStage);
  if (verdict.resumed)
    ROS_INFO("EnergyDWAPlannerROS: making progress again, %.1f s after it failed", ros::Time::now().toSec() - monitor_.episodeStartS());
  if (verdict.failing) {
    // Once per episode: move_base then publishes zero velocity, replans and, after its
    // controller_patience, runs its recovery behaviours ("Failed to find a valid control" at the end).
    if (verdict.first)
      ROS_WARN("EnergyDWAPlannerROS: cannot make progress: %s; no velocity command until it can (move_base's "
               "controller_patience and recovery behaviours take over)",
               verdict.reason.c_str());
    else
      ROS_DEBUG_THROTTLE(1.0, "EnergyDWAPlannerROS: still failing: %s", verdict.reason.c_str());
    return false;
  }
  cmd_vel.linear.x = result.command.v_mps;
  cmd_vel.angular.z = result.command.omega_rps;
  ROS_DEBUG_THROTTLE(1.0, "EnergyDWAPlannerROS: %s, cmd (%.3f, %.3f), %d admissible", toString(result.status),
                     result.command.v_mps, result.command.omega_rps, result.admissible);
  return true;
}

// The plan was put into the costmap's frame when it was set; when that frame moves relative to
// the plan's (a localisation update shifts map → odom), put it there again. Not while stopping or
// turning at the goal: re-setting the plan would drop the latched xy tolerance.
bool EnergyDWAPlannerROS::followPlanFrame(std::string& why) {
  if (plan_frame_ == global_frame_ || atGoal(last_status_)) return true;
  Pose2D now;
  if (!ros_conv::lookupPlanar(*tf_, global_frame_, plan_frame_, 0.0, now, why)) return false;
  if (!ros_conv::differs(now, plan_to_global_, kPlanShiftM, kPlanShiftRad)) return true;
  plan_to_global_ = now;
  ros_conv::transformPoses(plan_to_global_, plan_source_, plan_global_);
  if (planner_->setPlan(plan_global_, &why)) return true;
  have_plan_ = false;
  return false;
}

bool EnergyDWAPlannerROS::isGoalReached() {
  if (!initialized_) {
    ROS_ERROR("EnergyDWAPlannerROS: isGoalReached() before initialize()");
    return false;
  }
  try {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!have_plan_ || !planner_->goalReached()) return false;
    // As dwa_local_planner: only once the robot has actually stopped.
    BodyVelocity u;
    std::string why;
    if (!odom_.latest(ros::Time::now(), odom_timeout_s_, u, why)) return false;
    if (std::abs(u.v_mps) > params_.trans_stopped_vel || std::abs(u.omega_rps) > params_.theta_stopped_vel) return false;
    if (!goal_logged_) {
      ROS_INFO("EnergyDWAPlannerROS: goal reached");
      logProfile(true);  // where the cycles' time went, up to this goal
    }
    goal_logged_ = true;
    return true;
  } catch (const std::exception& err) {
    ROS_ERROR_THROTTLE(1.0, "EnergyDWAPlannerROS: isGoalReached: %s", err.what());
  }
  return false;
}

void EnergyDWAPlannerROS::publish(const Pose2D& robot, const PlanningResult& result, bool failing) {
  const ros::Time now = ros::Time::now();
  const bool searched = result.status == PlannerStatus::kFollowing || result.status == PlannerStatus::kNoValidTrajectory;
  // dwa_local_planner's clouds, on request, after every search.
  if (searched && publish_traj_pc_) traj_cloud_pub_.publish(ros_conv::trajectoryCloud(*planner_, cloud_frame_, now));
  if (searched && publish_cost_grid_pc_) cost_cloud_pub_.publish(ros_conv::costGridCloud(*planner_, view_->field(), cloud_frame_, now));
  // Empty when nothing was chosen (at the goal, blocked, failing), so RViz clears the old one.
  if (local_plan_pub_.getNumSubscribers() > 0)
    local_plan_pub_.publish(ros_conv::chosenTrajectory(planner_->rollouts(), failing ? -1 : result.chosen, global_frame_, now));
  if (global_plan_pub_.getNumSubscribers() > 0)
    global_plan_pub_.publish(ros_conv::toPath(planner_->localPlan(), global_frame_, now));
  if (footprint_pub_.getNumSubscribers() > 0)
    // Stamp 0: RViz draws it with the latest frame transform instead of waiting for one at `now`
    // (the points are already where the planner planned from).
    footprint_pub_.publish(ros_conv::footprintPolygon(planner_->footprint(), robot, global_frame_, ros::Time()));
  if (markers_pub_.getNumSubscribers() == 0) return;
  // Candidates while DWA searches (also when all were rejected: that shows why); cleared once at
  // the goal, where the SGV only stops and turns.
  if (searched) {
    markers_pub_.publish(ros_conv::candidateMarkers(*planner_, global_frame_, now));
    markers_shown_ = true;
  } else if (markers_shown_) {
    visualization_msgs::MarkerArray clear;
    clear.markers.resize(1);
    clear.markers[0].header.frame_id = global_frame_;
    clear.markers[0].header.stamp = now;
    clear.markers[0].action = visualization_msgs::Marker::DELETEALL;
    markers_pub_.publish(clear);
    markers_shown_ = false;
  }
}

void EnergyDWAPlannerROS::onLoadEstimate(const energy_dwa_local_planner::LoadEstimate::ConstPtr& msg) {
  std::lock_guard<std::mutex> lock(mutex_);
  const ros_conv::LoadEstimateInput::Decision d = load_input_.onEstimate(*msg);
  applyLoad();
  if (!d.changed) return;
  if (d.estimated())
    ROS_INFO("EnergyDWAPlannerROS: the energy critic uses the estimated load: m %.1f kg, CoM (%.3f, %.3f) m, I %.2f kg m^2 (%s)",
             d.load.mass_kg, d.load.com_x_m, d.load.com_y_m, d.load.inertia_com_kgm2, d.detail.c_str());
  else
    ROS_WARN("EnergyDWAPlannerROS: load estimate not used (%s): the energy critic assumes the unloaded SGV (%.0f kg)",
             d.detail.c_str(), vehicle_.own.mass_kg);
}

void EnergyDWAPlannerROS::applyLoad() {
  const ros_conv::LoadEstimateInput::Decision& d = load_input_.current();
  try {
    if (d.estimated()) planner_->setLoad(d.load, true);  // LoadEstimateInput checked it as setLoad does
    else planner_->useNominalLoad();
  } catch (const InvalidInput& err) {
    planner_->useNominalLoad();
    ROS_ERROR("EnergyDWAPlannerROS: load not usable (%s): the energy critic assumes the unloaded SGV", err.what());
  }
}

void EnergyDWAPlannerROS::onReconfigure(energy_dwa_local_planner::EnergyDWAPlannerConfig& config, uint32_t) {
  if (!reconfigure_ready_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  std::string error;
  const double rate = params_.controller_frequency;  // move_base's, not live-tunable
  if (ros_conv::applyReconfigure(config, {*planner_, params_, start_params_, monitor_, vehicle_, sgv_},
                                 [rate](PlannerParams& next) { next.controller_frequency = rate; }, &error)) {
    if (timer_.profile().names().size() != 4 + planner_->stageNames().size()) configureTimer();
    ROS_INFO("EnergyDWAPlannerROS: reconfigured (energy_scale %g, %s, %s)", params_.energy_scale,
             toString(params_.energy_predictor), toString(params_.energy_normalization));
  } else {
    ROS_ERROR("EnergyDWAPlannerROS: rejected reconfiguration, keeping the previous parameters: %s", error.c_str());
  }
}

}  // namespace edwa
