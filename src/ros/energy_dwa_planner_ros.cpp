#include "energy_dwa_local_planner/ros/energy_dwa_planner_ros.hpp"

#include <algorithm>
#include <cmath>
#include <exception>

#include <pluginlib/class_list_macros.hpp>
#include <pluginlib/exceptions.hpp>
#include <visualization_msgs/MarkerArray.h>

#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/planning/torque_predictor_factory.hpp"
#include "energy_dwa_local_planner/ros/conversions.hpp"
#include "energy_dwa_local_planner/ros/plan_transform.hpp"
#include "energy_dwa_local_planner/ros/planner_debug.hpp"
#include "energy_dwa_local_planner/ros/planner_params_ros.hpp"

PLUGINLIB_EXPORT_CLASS(edwa::EnergyDWAPlannerROS, nav_core::BaseLocalPlanner)

namespace edwa {

namespace {

constexpr double kPlanTfTimeoutS = 0.2;  // setPlan waits this long for the plan → costmap transform
// The plan is re-expressed in the costmap's frame when that transform (e.g. map → odom after a
// localisation update) has moved by more than this since the plan was set.
constexpr double kPlanShiftM = 0.01;
constexpr double kPlanShiftRad = 0.002;

bool atGoal(PlannerStatus s) {
  return s == PlannerStatus::kStoppingAtGoal || s == PlannerStatus::kRotatingToGoal || s == PlannerStatus::kGoalReached;
}

}  // namespace

EnergyDWAPlannerROS::~EnergyDWAPlannerROS() {
  reconfigure_.reset();  // no reconfigure callback into a half-destroyed planner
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
  ros::NodeHandle nh, pnh("~/" + name);
  std::string odom_topic, load_topic;
  try {
    const std::string config_dir = pnh.param<std::string>("config_dir", "");
    sgv_ = loadSgvConfig(config_dir.empty() ? defaultSgvConfigPath() : config_dir + "/sgv.yaml");
    PlannerParams base = loadPlannerParams(config_dir.empty() ? defaultPlannerConfigPath() : config_dir + "/planner.yaml");
    // move_base's controller_frequency (the dynamic window spans one period), unless set here.
    std::string key;
    if (pnh.searchParam("controller_frequency", key)) pnh.getParam(key, base.controller_frequency);
    params_ = ros_conv::plannerParams(pnh, base);
    vehicle_ = sgv_.vehicle(pnh.param<std::string>("vehicle", ""));
    odom_timeout_s_ = pnh.param<double>("odom_timeout_s", 0.5);
    requirePositive(odom_timeout_s_, pnh.resolveName("odom_timeout_s"));
    odom_topic = pnh.param<std::string>("odom_topic", "odom");
    load_topic = pnh.param<std::string>("load_topic", "load_estimate");
    planner_ = std::make_unique<DwaPlanner>(params_, vehicle_, sgv_, makeTorquePredictor(params_, vehicle_, sgv_));
  } catch (const std::exception& err) {  // InvalidInput names the parameter and the value
    ROS_FATAL("EnergyDWAPlannerROS: invalid configuration: %s", err.what());
    throw pluginlib::PluginlibException(std::string("EnergyDWAPlannerROS: invalid configuration: ") + err.what());
  }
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

  ROS_INFO("EnergyDWAPlannerROS: %d x %d samples over %.2f s at %.0f Hz, energy_scale %g (%s, %s), vehicle %s, "
           "costmap frame %s, odometry %s",
           params_.vx_samples, params_.vth_samples, params_.sim_time, params_.controller_frequency, params_.energy_scale,
           toString(params_.energy_predictor), toString(params_.energy_normalization), vehicle_.name.c_str(),
           global_frame_.c_str(), nh.resolveName(odom_topic).c_str());
  ROS_INFO("EnergyDWAPlannerROS: no load estimate yet on %s: the energy critic assumes the unloaded SGV (%.0f kg)",
           nh.resolveName(load_topic).c_str(), vehicle_.own.mass_kg);

  local_plan_pub_ = pnh.advertise<nav_msgs::Path>("local_plan", 1);
  global_plan_pub_ = pnh.advertise<nav_msgs::Path>("global_plan", 1);
  markers_pub_ = pnh.advertise<visualization_msgs::MarkerArray>("candidates", 1);
  footprint_pub_ = pnh.advertise<geometry_msgs::PolygonStamped>("footprint", 1);
  odom_.subscribe(nh, odom_topic);
  load_sub_ = nh.subscribe(load_topic, 2, &EnergyDWAPlannerROS::onLoadEstimate, this);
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
    if (!planner_->setPlan(plan_global_, &why)) return rejectPlan(why);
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
  view_->update(robot.x_m, robot.y_m);
  const PlanningResult result = planner_->computeVelocity(robot, velocity, *view_);
  last_status_ = result.status;
  publish(robot, result);
  if (!result.ok()) {
    ROS_WARN_THROTTLE(1.0, "EnergyDWAPlannerROS: no command: %s (%d of %d candidates admissible)", toString(result.status),
                      result.admissible, planner_->rollouts().batch);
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
    if (!goal_logged_) ROS_INFO("EnergyDWAPlannerROS: goal reached");
    goal_logged_ = true;
    return true;
  } catch (const std::exception& err) {
    ROS_ERROR_THROTTLE(1.0, "EnergyDWAPlannerROS: isGoalReached: %s", err.what());
  }
  return false;
}

void EnergyDWAPlannerROS::publish(const Pose2D& robot, const PlanningResult& result) {
  const ros::Time now = ros::Time::now();
  // Empty when nothing was chosen (at the goal, or blocked), so RViz clears the old one.
  if (local_plan_pub_.getNumSubscribers() > 0)
    local_plan_pub_.publish(ros_conv::chosenTrajectory(planner_->rollouts(), result.chosen, global_frame_, now));
  if (global_plan_pub_.getNumSubscribers() > 0)
    global_plan_pub_.publish(ros_conv::toPath(planner_->localPlan(), global_frame_, now));
  if (footprint_pub_.getNumSubscribers() > 0)
    // Stamp 0: RViz draws it with the latest frame transform instead of waiting for one at `now`
    // (the points are already where the planner planned from).
    footprint_pub_.publish(ros_conv::footprintPolygon(planner_->footprint(), robot, global_frame_, ros::Time()));
  if (markers_pub_.getNumSubscribers() == 0) return;
  // Candidates while DWA searches (also when all were rejected: that shows why); cleared once at
  // the goal, where the SGV only stops and turns.
  const bool fresh = result.status == PlannerStatus::kFollowing || result.status == PlannerStatus::kNoValidTrajectory;
  if (fresh) {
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
  if (d.estimated()) planner_->setLoad(d.load, true);
  else planner_->useNominalLoad();
}

void EnergyDWAPlannerROS::onReconfigure(energy_dwa_local_planner::EnergyDWAPlannerConfig& config, uint32_t) {
  if (!reconfigure_ready_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  try {
    const PlannerParams next = ros_conv::plannerParams(config, params_);
    // A new predictor kind is swapped into the same planner: plan, load and state are kept.
    if (next.energy_predictor != params_.energy_predictor)
      planner_->reconfigure(next, makeTorquePredictor(next, vehicle_, sgv_));
    else
      planner_->reconfigure(next);
    params_ = next;
    ROS_INFO("EnergyDWAPlannerROS: reconfigured (energy_scale %g, %s, %s)", params_.energy_scale,
             toString(params_.energy_predictor), toString(params_.energy_normalization));
  } catch (const std::exception& err) {
    ROS_ERROR("EnergyDWAPlannerROS: rejected reconfiguration, keeping the previous parameters: %s", err.what());
    config = ros_conv::toConfig(params_);
  }
}

}  // namespace edwa
