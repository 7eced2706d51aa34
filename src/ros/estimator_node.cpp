#include "energy_dwa_local_planner/ros/estimator_node.hpp"

#include <cmath>

#include <diagnostic_msgs/DiagnosticArray.h>

#include "energy_dwa_local_planner/LoadEstimate.h"
#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/dynamics/physical_ranges.hpp"
#include "energy_dwa_local_planner/estimation/least_squares_estimator.hpp"
#include "energy_dwa_local_planner/estimation/mlp_load_estimator.hpp"
#include "energy_dwa_local_planner/estimation/mlp_window_estimator.hpp"
#include "energy_dwa_local_planner/ros/stamps.hpp"
#include "energy_dwa_local_planner/sgv_config.hpp"
#include "energy_dwa_local_planner/map/scenario.hpp"

namespace edwa {

namespace {

template <typename T>
T param(ros::NodeHandle& nh, const std::string& name, const T& fallback) {
  T value;
  nh.param<T>(name, value, fallback);
  return value;
}

}  // namespace

EstimatorNode::EstimatorNode(ros::NodeHandle& nh, ros::NodeHandle& pnh) : nh_(nh), pnh_(pnh) {
  const std::string config_dir = param<std::string>(pnh_, "config_dir", "");
  const SgvConfig sgv = loadSgvConfig(config_dir.empty() ? defaultSgvConfigPath() : config_dir + "/sgv.yaml");
  // The unloaded SGV: ~vehicle, else the vehicle of ~world's scenario, else the config's default.
  std::string vehicle_name = param<std::string>(pnh_, "vehicle", "");
  const std::string world = param<std::string>(pnh_, "world", "");
  if (vehicle_name.empty() && !world.empty()) vehicle_name = loadScenario(scenarioPath(world), sgv).vehicle;
  const VehicleSpec& vehicle = sgv.vehicle(vehicle_name);
  right_joint_ = param<std::string>(pnh_, "right_joint", "wheel_right_joint");
  left_joint_ = param<std::string>(pnh_, "left_joint", "wheel_left_joint");
  base_frame_ = param<std::string>(pnh_, "base_frame", "base_link");
  sync_tolerance_s_ = param<double>(pnh_, "sync_tolerance_s", 0.005);
  requirePositive(sync_tolerance_s_, "~sync_tolerance_s");

  SessionParams session;
  session.motion_threshold_mps = param<double>(pnh_, "motion_threshold_mps", session.motion_threshold_mps);
  session.min_motion_s = param<double>(pnh_, "min_motion_s", session.min_motion_s);
  session.timeout_s = param<double>(pnh_, "timeout_s", session.timeout_s);
  session.validate("~");
  const std::string method = param<std::string>(pnh_, "method", "least_squares");
  std::unique_ptr<LoadEstimator> estimator;
  if (method == "least_squares") {
    LeastSquaresParams ls;
    ls.sample_period_s = param<double>(pnh_, "sample_period_s", ls.sample_period_s);
    ls.window_s = param<double>(pnh_, "window_s", ls.window_s);
    ls.force_noise_std_n = param<double>(pnh_, "force_noise_std_n", ls.force_noise_std_n);
    ls.rolling_model = param<bool>(pnh_, "rolling_model", ls.rolling_model);
    ls.validate("~");
    estimator = std::make_unique<LeastSquaresEstimator>(ls, vehicle, sgv.resistance);
  } else if (method == "mlp") {
    MlpEstimatorParams mp;
    mp.model_path = param<std::string>(pnh_, "model_path", mp.model_path);
    mp.sample_period_s = param<double>(pnh_, "sample_period_s", mp.sample_period_s);
    mp.known_mass_kg = param<double>(pnh_, "known_mass_kg", mp.known_mass_kg);
    mp.validate("~");
    estimator = std::make_unique<MlpLoadEstimator>(mp, vehicle);
  } else if (method == "mlp_window") {
    MlpWindowParams wp;
    wp.model_path = param<std::string>(pnh_, "model_path", wp.model_path);
    wp.sample_period_s = param<double>(pnh_, "sample_period_s", wp.sample_period_s);
    wp.max_start_speed_mps = param<double>(pnh_, "max_start_speed_mps", wp.max_start_speed_mps);
    wp.validate("~");
    estimator = std::make_unique<MlpWindowEstimator>(wp, vehicle);
    // Trained for one vehicle and one manoeuvre: say so where a user sees it.
    ROS_WARN("estimator_node: method mlp_window is trained for table4_sgv and the standard start manoeuvre from "
             "standstill only (README, 'mlp_window'); least_squares, the default, takes any vehicle and motion");
  } else {
    throw InvalidInput("~method", "'" + method + "'", "least_squares, mlp or mlp_window");
  }
  session_ = std::make_unique<EstimationSession>(session, std::move(estimator));

  estimate_pub_ = nh_.advertise<energy_dwa_local_planner::LoadEstimate>("load_estimate", 1, true);
  diag_pub_ = nh_.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 5);
  odom_sub_ = nh_.subscribe("odom", 50, &EstimatorNode::onOdom, this);
  joints_sub_ = nh_.subscribe("joint_states", 50, &EstimatorNode::onJoints, this);
  loads_sub_ = nh_.subscribe("sgv/load_changed", 5, &EstimatorNode::onLoadChanged, this);
  estimate_srv_ = pnh_.advertiseService("estimate", &EstimatorNode::onEstimate, this);
  diag_timer_ = nh_.createTimer(ros::Duration(1.0), &EstimatorNode::publishDiagnostics, this);
  restart("start-up", ros::Time());
  ROS_INFO("estimator_node: method %s, vehicle %s, joints %s / %s", method.c_str(), vehicle.name.c_str(),
           right_joint_.c_str(), left_joint_.c_str());
}

void EstimatorNode::restart(const std::string& why, const ros::Time& from) {
  session_->start();
  session_from_s_ = from.toSec();
  last_status_ = "waiting for motion (" + why + ")";
  ROS_INFO("estimator_node: new estimate requested (%s); waiting for motion", why.c_str());
  if (from.isZero()) return;
  // Samples of the new load already handled (its message came after them): feed them again.
  if (!recent_.empty() && recent_.front().t_s > session_from_s_ && recent_.back().t_s - recent_.front().t_s >= 0.9 * kReplayS)
    ROS_WARN("estimator_node: the load change of t %.3f s was handled only after t %.3f s; the samples between "
             "are lost to the estimate", session_from_s_, recent_.front().t_s);
  int replayed = 0;
  for (const MotionSample& s : recent_) {
    if (s.t_s < session_from_s_) continue;
    ++replayed;
    feed(s);
  }
  if (replayed > 0) ROS_INFO("estimator_node: %d samples from t %.3f s fed again", replayed, session_from_s_);
}

void EstimatorNode::reject(const std::string& reason) {
  ++rejected_[reason];
  ROS_WARN_THROTTLE(5.0, "estimator_node: rejected a message: %s (%lu so far)", reason.c_str(), rejected_[reason]);
}

void EstimatorNode::onJoints(const sensor_msgs::JointState::ConstPtr& msg) {
  int ir = -1, il = -1;
  for (std::size_t i = 0; i < msg->name.size(); ++i) {
    if (msg->name[i] == right_joint_) ir = static_cast<int>(i);
    if (msg->name[i] == left_joint_) il = static_cast<int>(i);
  }
  if (ir < 0 || il < 0) return reject("joint_states without " + (ir < 0 ? right_joint_ : left_joint_));
  if (msg->effort.size() != msg->name.size()) return reject("joint_states with " + std::to_string(msg->effort.size()) + " efforts for " + std::to_string(msg->name.size()) + " joints");
  const double r = msg->effort[static_cast<std::size_t>(ir)], l = msg->effort[static_cast<std::size_t>(il)];
  if (!(std::abs(r) <= physical_range::kMaxTorqueNm) || !(std::abs(l) <= physical_range::kMaxTorqueNm))
    return reject("joint effort not finite or beyond physical_range::kMaxTorqueNm");
  if (ros_conv::aheadOfClock(msg->header.stamp, ros::Time::now())) return reject("joint_states stamped ahead of the clock");
  if (!last_joint_stamp_.isZero() && msg->header.stamp <= last_joint_stamp_) return reject("stale or out-of-order joint_states");
  last_joint_stamp_ = msg->header.stamp;
  efforts_.push_back({msg->header.stamp, r, l});
  while (efforts_.size() > 20) efforts_.pop_front();
  pair();
}

void EstimatorNode::onOdom(const nav_msgs::Odometry::ConstPtr& msg) {
  const double v = msg->twist.twist.linear.x, w = msg->twist.twist.angular.z;
  if (!(std::abs(v) <= physical_range::kMaxOdometrySpeedMps) || !(std::abs(w) <= physical_range::kMaxOdometryTurnRateRps))
    return reject("odometry twist not finite or beyond physical_range::kMaxOdometrySpeedMps / kMaxOdometryTurnRateRps");
  if (ros_conv::aheadOfClock(msg->header.stamp, ros::Time::now())) return reject("odom stamped ahead of the clock");
  if (!last_odom_stamp_.isZero() && msg->header.stamp <= last_odom_stamp_) return reject("stale or out-of-order odom");
  last_odom_stamp_ = msg->header.stamp;
  twists_.push_back({msg->header.stamp, v, w});
  pair();
}

void EstimatorNode::pair() {
  // Pair each odometry twist with the joint efforts of the same stamp, whichever came first.
  while (!twists_.empty()) {
    const Twist& t = twists_.front();
    const Effort* match = nullptr;
    for (const Effort& e : efforts_)
      if (std::abs(e.stamp.toSec() - t.stamp.toSec()) <= sync_tolerance_s_) match = &e;
    if (!match) {
      const bool hopeless = !efforts_.empty() && efforts_.back().stamp.toSec() - t.stamp.toSec() > sync_tolerance_s_;
      if (!hopeless && twists_.size() < 20) return;  // its efforts may still come
      reject("odom without joint_states within " + std::to_string(sync_tolerance_s_) + " s");
      twists_.pop_front();
      continue;
    }
    ++accepted_;
    const MotionSample sample{t.stamp.toSec(), {t.v, t.w}, {match->right, match->left}};
    twists_.pop_front();
    recent_.push_back(sample);
    while (recent_.front().t_s < sample.t_s - kReplayS) recent_.pop_front();
    feed(sample);
  }
}

void EstimatorNode::feed(const MotionSample& sample) {
  if (sample.t_s < session_from_s_) return;  // before the load change: the old load's
  const auto before = session_->state();
  if (session_->add(sample)) {
    const LoadEstimate& e = session_->result();
    if (e.outcome == EstimateOutcome::kTooLittleData) {
      last_status_ = "no estimate: " + e.status;
      ROS_WARN("estimator_node: %s", last_status_.c_str());
    } else {
      publish(e, ros::Time(sample.t_s));
    }
  } else if (before != session_->state()) {
    last_status_ = toString(session_->state());
    if (session_->state() == EstimationSession::State::kCollecting)
      ROS_INFO("estimator_node: collecting from t %.3f s, v %.3f m/s, omega %.3f rad/s", sample.t_s,
               sample.velocity.v_mps, sample.velocity.omega_rps);
  }
}

void EstimatorNode::onLoadChanged(const energy_dwa_local_planner::LoadChanged::ConstPtr& msg) {
  restart("load changed" + (msg->section.empty() ? std::string() : " for section " + msg->section), msg->header.stamp);
}

bool EstimatorNode::onEstimate(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
  restart("service request", ros::Time::now());
  res.success = true;
  res.message = "estimating from the next motion";
  return true;
}

void EstimatorNode::publish(const LoadEstimate& e, const ros::Time& stamp) {
  energy_dwa_local_planner::LoadEstimate m;
  m.header.stamp = stamp;
  m.header.frame_id = base_frame_;
  m.mass_kg = e.inertial.mass_kg;
  m.com_x_m = e.inertial.com_x_m;
  m.com_y_m = e.inertial.com_y_m;
  m.inertia_z_kgm2 = e.inertial.inertia_com_kgm2;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) m.covariance[static_cast<std::size_t>(4 * i + j)] = e.covariance(i, j);
  m.method = e.method;
  m.sample_count = static_cast<unsigned>(e.samples);
  m.window_s = e.window_s;
  m.condition_number = e.condition_number;
  m.com_x_identified = e.com_x_identified;
  m.quality = static_cast<std::uint8_t>(e.quality);
  m.status = e.status;
  estimate_pub_.publish(m);
  ++estimates_;
  last_status_ = std::string("published (") + toString(e.quality) + "): " + e.status;
  ROS_INFO("estimator_node: %s", last_status_.c_str());
}

void EstimatorNode::publishDiagnostics(const ros::TimerEvent&) {
  diagnostic_msgs::DiagnosticArray array;
  array.header.stamp = ros::Time::now();
  diagnostic_msgs::DiagnosticStatus s;
  s.name = "energy_dwa_local_planner: load estimator";
  s.hardware_id = "sgv";
  unsigned long rejected = 0;
  for (const auto& kv : rejected_) rejected += kv.second;
  s.level = rejected > accepted_ / 10 ? diagnostic_msgs::DiagnosticStatus::WARN : diagnostic_msgs::DiagnosticStatus::OK;
  s.message = last_status_;
  const auto kv = [](const std::string& k, const std::string& v) {
    diagnostic_msgs::KeyValue p;
    p.key = k;
    p.value = v;
    return p;
  };
  s.values.push_back(kv("state", toString(session_->state())));
  s.values.push_back(kv("accepted samples", std::to_string(accepted_)));
  s.values.push_back(kv("estimates published", std::to_string(estimates_)));
  for (const auto& r : rejected_) s.values.push_back(kv("rejected: " + r.first, std::to_string(r.second)));
  array.status.push_back(s);
  diag_pub_.publish(array);
}

}  // namespace edwa
