#include "energy_dwa_local_planner/ros/sim_node.hpp"

#include <chrono>
#include <cmath>
#include <thread>

#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Odometry.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/LaserScan.h>

#include "energy_dwa_local_planner/LoadChanged.h"
#include "energy_dwa_local_planner/SgvPower.h"
#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/ros/conversions.hpp"

namespace edwa {

namespace {

constexpr double kIdleAfterS = 1.0;  // s of simulated time without a command: no controller drives

template <typename T>
T param(ros::NodeHandle& nh, const std::string& name, const T& fallback) {
  T value;
  nh.param<T>(name, value, fallback);
  return value;
}

int stepsFor(double rate_hz, double step_s, const std::string& name) {
  requirePositive(rate_hz, "~" + name);
  return std::max(1, static_cast<int>(std::lround(1.0 / (rate_hz * step_s))));
}

}  // namespace

SimNode::SimNode(ros::NodeHandle& nh, ros::NodeHandle& pnh) : nh_(nh), pnh_(pnh) {
  const std::string config_dir = param<std::string>(pnh_, "config_dir", "");
  const std::string sgv_path = config_dir.empty() ? defaultSgvConfigPath() : config_dir + "/sgv.yaml";
  const std::string sim_path = config_dir.empty() ? defaultSimConfigPath() : config_dir + "/sim.yaml";
  sgv_ = loadSgvConfig(sgv_path);
  SimParams sim_params = loadSimParams(sim_path);
  const std::string world = param<std::string>(pnh_, "world", "warehouse");
  scenario_ = loadScenario(scenarioPath(world), sgv_);
  map_ = std::make_shared<const OccupancyMap>(OccupancyMap::load(scenario_.map_path));
  requireFreePoses(scenario_, *map_, sgv_.vehicle(scenario_.vehicle));
  sim_params.lidar.enabled = param<bool>(pnh_, "lidar", sim_params.lidar.enabled);
  const std::string noise = param<std::string>(pnh_, "noise", "");
  if (!noise.empty()) sim_params.sensors.noise = parseNoiseType(noise, "~noise");
  sim_params.seed = static_cast<std::uint64_t>(param<int>(pnh_, "seed", static_cast<int>(sim_params.seed)));

  realtime_factor_ = param<double>(pnh_, "realtime_factor", 1.0);
  requireNonNegative(realtime_factor_, "~realtime_factor");
  command_sync_ = param<bool>(pnh_, "command_sync", false);
  command_period_s_ = param<double>(pnh_, "command_period_s", 0.05);
  requireInRange(command_period_s_, 0.005, 1.0, "~command_period_s");
  command_sync_max_wait_s_ = param<double>(pnh_, "command_sync_max_wait_s", 0.025);
  requireInRange(command_sync_max_wait_s_, 0.0, 10.0, "~command_sync_max_wait_s");
  auto_stations_ = param<bool>(pnh_, "auto_stations", true);
  station_tolerance_m_ = param<double>(pnh_, "station_tolerance_m", 0.35);
  requirePositive(station_tolerance_m_, "~station_tolerance_m");
  map_frame_ = param<std::string>(pnh_, "map_frame", "map");
  odom_frame_ = param<std::string>(pnh_, "odom_frame", "odom");
  base_frame_ = param<std::string>(pnh_, "base_frame", "base_link");
  laser_frame_ = param<std::string>(pnh_, "laser_frame", "laser");
  const double step = sim_params.physics.step_s;
  clock_steps_ = stepsFor(param<double>(pnh_, "clock_rate_hz", 200.0), step, "clock_rate_hz");
  odom_steps_ = stepsFor(param<double>(pnh_, "odom_rate_hz", 50.0), step, "odom_rate_hz");
  power_steps_ = stepsFor(param<double>(pnh_, "power_rate_hz", 10.0), step, "power_rate_hz");

  sim_ = std::make_unique<SgvSimulator>(sgv_, sim_params, sgv_.vehicle(scenario_.vehicle), map_, scenario_.obstacles);

  clock_pub_ = nh_.advertise<rosgraph_msgs::Clock>("/clock", 10);
  odom_pub_ = nh_.advertise<nav_msgs::Odometry>("odom", 10);
  joints_pub_ = nh_.advertise<sensor_msgs::JointState>("joint_states", 10);
  scan_pub_ = nh_.advertise<sensor_msgs::LaserScan>("scan", 5);
  power_pub_ = nh_.advertise<energy_dwa_local_planner::SgvPower>("sgv/power", 10);
  truth_pub_ = nh_.advertise<nav_msgs::Odometry>("sgv/ground_truth", 10);
  loads_pub_ = nh_.advertise<energy_dwa_local_planner::LoadChanged>("sgv/load_changed", 1, true);
  map_pub_ = nh_.advertise<nav_msgs::OccupancyGrid>("map", 1, true);
  cmd_sub_ = nh_.subscribe("cmd_vel", 5, &SimNode::onCommand, this);
  set_loads_srv_ = nh_.advertiseService("sgv/set_loads", &SimNode::onSetLoads, this);
  reset_srv_ = nh_.advertiseService("sgv/reset", &SimNode::onReset, this);
  truth_srv_ = nh_.advertiseService("sgv/get_ground_truth", &SimNode::onGroundTruth, this);
  set_section_srv_ = nh_.advertiseService("sgv/set_section", &SimNode::onSetSection, this);

  publishMap();
  publishStaticTransforms();
  restart();
  ROS_INFO("sim_node: world '%s' (%s), %zu sections, controller %s, lidar %s, realtime factor %g%s",
           scenario_.name.c_str(), scenario_.path.c_str(), scenario_.sections.size(), sim_->controllerName(),
           sim_->lidarEnabled() ? "on" : "off", realtime_factor_,
           command_sync_ ? (", command sync every " + formatNumber(command_period_s_) + " s").c_str() : "");
}

SimNode::~SimNode() = default;

void SimNode::restart() { restartAt(0); }

void SimNode::restartAt(std::size_t k) {
  // ROS time must not run backwards: the simulator's clock restarts at 0, ours carries on.
  const double elapsed_s = sim_->time();
  sim_->reset(scenario_.sectionStart(k));  // throws InvalidInput for a pose off the map's free cells, unchanged
  time_offset_s_ += elapsed_s;
  last_command_s_ = -1.0;
  commands_flowing_ = false;
  section_index_ = k;
  stopped_since_s_ = -1.0;
  repace_ = true;  // the pacing's anchors belong to the old episode (its clock was not 0 then)
  enterSection(k);
  publishClock();
}

bool SimNode::onSetSection(energy_dwa_local_planner::SetSection::Request& req,
                           energy_dwa_local_planner::SetSection::Response& res) {
  for (std::size_t k = 0; k < scenario_.sections.size(); ++k)
    if (scenario_.sections[k].name == req.section) {
      try {
        restartAt(k);
      } catch (const InvalidInput& err) {
        res.success = false;
        res.message = err.what();
        ROS_ERROR("sim_node: set_section rejected: %s", err.what());
        return true;
      }
      res.success = true;
      res.message = "at the start of section " + req.section;
      return true;
    }
  res.success = false;
  res.message = "no section '" + req.section + "' in world '" + scenario_.name + "'";
  ROS_WARN("sim_node: set_section rejected: %s", res.message.c_str());
  return true;
}

void SimNode::enterSection(std::size_t k) {
  section_index_ = k;
  left_station_ = false;
  const Section& s = scenario_.sections[k];
  sim_->setSection(s.name);
  sim_->setLoads(s.loads);
  publishLoadChanged(s.name);
  ROS_INFO("sim_node: section %s (%s -> %s), %zu loads, total mass %.1f kg", s.name.c_str(), s.from.c_str(),
           s.to.c_str(), s.loads.size(), sim_->loadedVehicle().inertial.mass_kg);
}

void SimNode::onCommand(const geometry_msgs::Twist::ConstPtr& msg) {
  last_command_s_ = sim_->time();
  commands_flowing_ = true;
  if (!sim_->commandVelocity({msg->linear.x, msg->angular.z}))
    ROS_WARN_THROTTLE(1.0, "sim_node: ignoring /cmd_vel (linear.x %g, angular.z %g): expected finite values within "
                      "controller.max_speed_mps %g and max_turn_rate_rps %g; %lu ignored so far",
                      msg->linear.x, msg->angular.z, sim_->params().control.max_speed_mps,
                      sim_->params().control.max_turn_rate_rps, static_cast<unsigned long>(sim_->ignoredCommands()));
}

bool SimNode::onSetLoads(energy_dwa_local_planner::SetLoads::Request& req,
                         energy_dwa_local_planner::SetLoads::Response& res) {
  try {
    const std::vector<BoxLoad> loads = ros_conv::fromMsg(req.loads, sgv_);
    if (!req.section.empty()) scenario_.section(req.section);  // throws if unknown
    sim_->setLoads(loads);
    if (!req.section.empty()) sim_->setSection(req.section);
    publishLoadChanged(req.section.empty() ? sim_->section() : req.section);
    res.success = true;
    res.message = "loaded " + std::to_string(loads.size()) + " boxes";
  } catch (const InvalidInput& err) {
    res.success = false;
    res.message = err.what();
    ROS_WARN("sim_node: set_loads rejected: %s", err.what());
  }
  res.total_mass_kg = sim_->loadedVehicle().inertial.mass_kg;
  return true;
}

bool SimNode::onReset(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
  restart();
  res.success = true;
  res.message = "reset to the start of world '" + scenario_.name + "'";
  return true;
}

bool SimNode::onGroundTruth(energy_dwa_local_planner::GetGroundTruth::Request& req,
                            energy_dwa_local_planner::GetGroundTruth::Response& res) {
  const GroundTruth g = sim_->groundTruth();
  res.sim_time_s = time_offset_s_ + sim_->time();
  res.pose.x = g.pose.x_m;
  res.pose.y = g.pose.y_m;
  res.pose.theta = g.pose.yaw_rad;
  res.v_mps = g.velocity.v_mps;
  res.omega_rps = g.velocity.omega_rps;
  res.mass_kg = g.loaded.inertial.mass_kg;
  res.com_x_m = g.loaded.inertial.com_x_m;
  res.com_y_m = g.loaded.inertial.com_y_m;
  res.inertia_z_kgm2 = g.loaded.inertial.inertia_com_kgm2;
  res.section = sim_->section();
  res.collisions = sim_->collisions().events;
  res.total_energy_j = sim_->power().total_energy_j;
  res.breakdown = ros_conv::toMsg(sim_->energyBreakdown());
  const SpeedPeaks& peaks = sim_->speedPeaks();
  res.peak_v_mps = peaks.v_mps;
  res.peak_omega_rps = peaks.omega_rps;
  res.peak_odom_v_mps = peaks.odom_v_mps;
  res.peak_odom_omega_rps = peaks.odom_omega_rps;
  res.peak_command_v_mps = peaks.command_v_mps;
  res.peak_command_omega_rps = peaks.command_omega_rps;
  if (req.reset_peaks) sim_->resetSpeedPeaks();
  return true;
}

void SimNode::advanceStations() {
  if (!auto_stations_ || section_index_ + 1 >= scenario_.sections.size()) return;
  const Pose2D goal = scenario_.sections[section_index_].goal;
  const GroundTruth g = sim_->groundTruth();
  const bool at_goal = std::hypot(g.pose.x_m - goal.x_m, g.pose.y_m - goal.y_m) < station_tolerance_m_;
  // Arriving needs having been away: a section that loops back to its own station (the lab)
  // starts at its goal.
  if (!at_goal) left_station_ = true;
  const bool still = std::abs(g.velocity.v_mps) < 0.02 && std::abs(g.velocity.omega_rps) < 0.05;
  if (!(at_goal && still && left_station_)) {
    stopped_since_s_ = -1.0;
    return;
  }
  if (stopped_since_s_ < 0) stopped_since_s_ = sim_->time();
  if (sim_->time() - stopped_since_s_ >= 0.5) {  // stood at the station for half a second
    stopped_since_s_ = -1.0;
    enterSection(section_index_ + 1);
  }
}

void SimNode::waitForCommand() {
  // One clock tick of slack: a controller woken by this tick's clock has not answered yet.
  const double tick = clock_steps_ * sim_->params().physics.step_s;
  const double since = sim_->time() - last_command_s_;
  if (!command_sync_ || !commands_flowing_ || since < command_period_s_ + tick - 1e-9) return;
  if (since > kIdleAfterS) {  // no controller now (no goal, a recovery): run freely until one commands
    commands_flowing_ = false;
    return;
  }
  // Wait for the late command, but never freeze time: after the longest wait per tick, step on (a
  // controller that needs simulated time to pass, as move_base between a new goal and its plan,
  // gets it at command_sync_max_wait_s per tick).
  ++sync_waits_;
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(command_sync_max_wait_s_);
  const double before = last_command_s_;
  while (ros::ok() && last_command_s_ == before && std::chrono::steady_clock::now() < until) {
    std::this_thread::sleep_for(std::chrono::microseconds(100));
    ros::spinOnce();
  }
  if (last_command_s_ == before) ++sync_timeouts_;
}

ros::Time SimNode::now() const { return ros::Time(time_offset_s_ + sim_->time()); }

void SimNode::publishClock() {
  rosgraph_msgs::Clock c;
  c.clock = now();
  clock_pub_.publish(c);
}

void SimNode::publishMap() {
  nav_msgs::OccupancyGrid grid;
  grid.header.frame_id = map_frame_;
  grid.info.resolution = static_cast<float>(map_->resolution());
  grid.info.width = static_cast<unsigned>(map_->width());
  grid.info.height = static_cast<unsigned>(map_->height());
  grid.info.origin.position.x = map_->originX();
  grid.info.origin.position.y = map_->originY();
  grid.info.origin.orientation.w = 1.0;
  grid.data.reserve(map_->cells().size());
  for (OccupancyMap::Cell c : map_->cells())  // both row-major from the bottom-left cell
    grid.data.push_back(c == OccupancyMap::Cell::kOccupied ? 100 : (c == OccupancyMap::Cell::kFree ? 0 : -1));
  map_pub_.publish(grid);
}

void SimNode::publishStaticTransforms() {
  geometry_msgs::TransformStamped t;
  t.header.frame_id = base_frame_;
  t.child_frame_id = laser_frame_;
  const LidarParams& l = sim_->params().lidar;
  t.transform = ros_conv::toTransform({l.x_m, l.y_m, l.yaw_rad});
  t.transform.translation.z = l.z_m - sim_->vehicle().drive.wheel_radius_m;  // base_link is at axle height
  static_tf_.sendTransform(t);
}

void SimNode::publishLoadChanged(const std::string& section) {
  energy_dwa_local_planner::LoadChanged msg;
  msg.header.stamp = now();
  msg.header.frame_id = base_frame_;
  msg.section = section;
  for (const BoxLoad& b : sim_->loads()) msg.loads.push_back(ros_conv::toMsg(b));
  msg.total_mass_kg = sim_->loadedVehicle().inertial.mass_kg;
  loads_pub_.publish(msg);
}

void SimNode::publishState() {
  const ros::Time stamp = now();
  const Odometry& odom = sim_->odometry();
  const GroundTruth truth = sim_->groundTruth();

  nav_msgs::Odometry o;
  o.header.stamp = stamp;
  o.header.frame_id = odom_frame_;
  o.child_frame_id = base_frame_;
  o.pose.pose = ros_conv::toPose(odom.pose);
  o.twist.twist.linear.x = odom.velocity.v_mps;
  o.twist.twist.angular.z = odom.velocity.omega_rps;
  o.pose.covariance[0] = o.pose.covariance[7] = 1e-4;
  o.pose.covariance[35] = 1e-4;
  o.twist.covariance[0] = o.twist.covariance[35] = 1e-4;
  odom_pub_.publish(o);

  nav_msgs::Odometry t = o;
  t.header.frame_id = map_frame_;
  t.pose.pose = ros_conv::toPose(truth.pose);
  t.twist.twist.linear.x = truth.velocity.v_mps;
  t.twist.twist.angular.z = truth.velocity.omega_rps;
  truth_pub_.publish(t);

  geometry_msgs::TransformStamped odom_base, map_odom;
  odom_base.header.stamp = stamp;
  odom_base.header.frame_id = odom_frame_;
  odom_base.child_frame_id = base_frame_;
  odom_base.transform = ros_conv::toTransform(odom.pose);
  // Ground-truth localisation: T_map_odom = T_map_base · T_odom_base⁻¹.
  map_odom.header.stamp = stamp;
  map_odom.header.frame_id = map_frame_;
  map_odom.child_frame_id = odom_frame_;
  map_odom.transform = ros_conv::toTransform(ros_conv::compose(truth.pose, ros_conv::inverse(odom.pose)));
  tf_.sendTransform(std::vector<geometry_msgs::TransformStamped>{map_odom, odom_base});

  const WheelReadout& w = sim_->wheels();
  sensor_msgs::JointState js;
  js.header.stamp = stamp;
  js.name = {"wheel_right_joint", "wheel_left_joint"};
  js.position = {w.position_rad.right, w.position_rad.left};
  js.velocity = {w.velocity_rps.right, w.velocity_rps.left};
  js.effort = {w.effort_nm.right, w.effort_nm.left};
  joints_pub_.publish(js);
}

void SimNode::publishPower() {
  const PowerReadout p = sim_->power();
  energy_dwa_local_planner::SgvPower msg;
  msg.header.stamp = now();
  msg.power_right_w = p.power_w.right;
  msg.power_left_w = p.power_w.left;
  msg.current_right_a = p.current_a.right;
  msg.current_left_a = p.current_a.left;
  msg.energy_right_j = p.energy_j.right;
  msg.energy_left_j = p.energy_j.left;
  msg.total_energy_j = p.total_energy_j;
  msg.state_of_charge = p.state_of_charge;
  msg.depth_of_discharge = p.depth_of_discharge;
  msg.breakdown = ros_conv::toMsg(sim_->energyBreakdown());
  power_pub_.publish(msg);
}

void SimNode::publishScan() {
  const LaserScanData& s = sim_->scan();
  sensor_msgs::LaserScan msg;
  msg.header.stamp = ros::Time(time_offset_s_ + s.stamp_s);
  msg.header.frame_id = laser_frame_;
  msg.angle_min = static_cast<float>(s.angle_min_rad);
  msg.angle_increment = static_cast<float>(s.angle_increment_rad);
  msg.angle_max = static_cast<float>(s.angle_min_rad + s.angle_increment_rad * (s.ranges.size() - 1));
  msg.scan_time = static_cast<float>(1.0 / sim_->params().lidar.rate_hz);
  msg.time_increment = 0.0f;
  msg.range_min = static_cast<float>(s.range_min_m);
  msg.range_max = static_cast<float>(s.range_max_m);
  msg.ranges = s.ranges;
  scan_pub_.publish(msg);
}

int SimNode::spin() {
  // Pacing: simulated time from an anchor runs at most `rate` x wall time. Re-anchored when the
  // rate changes or the simulator restarts (reset, set_section: its clock goes back to 0, which
  // need not be below the old anchor — the first episode's anchor is 0 itself — so restartAt()
  // says so; before, the reset episode ran unpaced until it caught up with the old wall anchor).
  auto wall_anchor = std::chrono::steady_clock::now();
  double sim_anchor = sim_->time(), rate = 0.0;
  std::uint64_t last_scan = sim_->scanSequence();
  try {
    while (ros::ok()) {
      sim_->step();
      const std::uint64_t n = sim_->stepCount();
      if (n % static_cast<std::uint64_t>(odom_steps_) == 0) publishState();
      if (n % static_cast<std::uint64_t>(power_steps_) == 0) publishPower();
      if (sim_->scanSequence() != last_scan) {  // (a reset puts it back to 0, with no scan yet)
        last_scan = sim_->scanSequence();
        if (last_scan > 0) publishScan();
      }
      if (n % static_cast<std::uint64_t>(clock_steps_) == 0) {
        publishClock();
        advanceStations();
        ros::spinOnce();
        waitForCommand();
        // With command sync and no controller commanding (between goals, while move_base plans),
        // time runs at most at real time, as a robot waits for its planners.
        double want = realtime_factor_;
        if (command_sync_ && !commands_flowing_) want = want > 0.0 ? std::min(want, 1.0) : 1.0;
        if (want != rate || repace_ || sim_->time() < sim_anchor) {
          repace_ = false;
          rate = want;
          wall_anchor = std::chrono::steady_clock::now();
          sim_anchor = sim_->time();
        }
        if (rate > 0.0)
          std::this_thread::sleep_until(wall_anchor + std::chrono::duration<double>((sim_->time() - sim_anchor) / rate));
      }
    }
  } catch (const SimulationDiverged& err) {
    ROS_FATAL("sim_node: %s", err.what());
    return 3;
  }
  return 0;
}

}  // namespace edwa
