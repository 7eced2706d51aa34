#include "energy_dwa_local_planner/ros/planner_params_ros.hpp"

#include <sstream>

#include "energy_dwa_local_planner/common/invalid_input.hpp"

namespace edwa::ros_conv {

namespace {

const char* expected(const double&) { return "a number"; }
const char* expected(const int&) { return "an integer"; }
const char* expected(const bool&) { return "true or false"; }
const char* expected(const std::string&) { return "a string"; }

// nh.getParam, except that a value of the wrong type (vx_samples: 20.5, max_vel_x: fast) is an
// error naming the parameter and the value instead of being ignored.
template <typename T>
bool read(const ros::NodeHandle& nh, const std::string& name, T& value) {
  if (nh.getParam(name, value)) return true;
  if (!nh.hasParam(name)) return false;
  XmlRpc::XmlRpcValue raw;
  nh.getParam(name, raw);
  std::ostringstream text;
  text << raw;
  throw InvalidInput(nh.resolveName(name), text.str(), expected(value));
}

}  // namespace

// Every numeric and boolean parameter, by the name it has in PlannerParams, as a ROS parameter
// and in EnergyDWAPlannerConfig: one list for reading, reconfiguring and writing back.
#define EDWA_PLANNER_PARAMS(X) \
  X(max_vel_x) \
  X(min_vel_x) \
  X(max_vel_theta) \
  X(min_vel_theta) \
  X(acc_lim_x) \
  X(acc_lim_theta) \
  X(trans_stopped_vel) \
  X(theta_stopped_vel) \
  X(sim_time) \
  X(sim_granularity) \
  X(sim_dt) \
  X(vx_samples) \
  X(vth_samples) \
  X(path_distance_bias) \
  X(goal_distance_bias) \
  X(occdist_scale) \
  X(forward_point_distance) \
  X(forward_velocity_scale) \
  X(energy_scale) \
  X(footprint_padding) \
  X(inflation_radius) \
  X(cost_scaling_factor) \
  X(oscillation_reset_dist) \
  X(oscillation_reset_angle) \
  X(xy_goal_tolerance) \
  X(yaw_goal_tolerance) \
  X(latch_xy_goal_tolerance) \
  X(prune_plan) \
  X(use_dwa) \
  X(no_valid_patience_s)

PlannerParams plannerParams(const ros::NodeHandle& nh, const PlannerParams& base) {
  PlannerParams p = base;
#define EDWA_READ(name) read(nh, #name, p.name);
  EDWA_PLANNER_PARAMS(EDWA_READ)
#undef EDWA_READ
  // dwa_local_planner's other names for the same limits, and move_base's controller rate.
  read(nh, "max_rot_vel", p.max_vel_theta);
  read(nh, "max_vel_trans", p.max_vel_x);
  read(nh, "controller_frequency", p.controller_frequency);
  std::string text;
  if (read(nh, "energy_predictor", text)) p.energy_predictor = parseEnergyPredictor(text, nh.resolveName("energy_predictor"));
  if (read(nh, "energy_normalization", text))
    p.energy_normalization = parseEnergyNormalization(text, nh.resolveName("energy_normalization"));
  read(nh, "energy_model_path", p.energy_model_path);
  p.validate(nh.getNamespace() + "/");
  return p;
}

PlannerParams plannerParams(const energy_dwa_local_planner::EnergyDWAPlannerConfig& c, const PlannerParams& base) {
  PlannerParams p = base;
#define EDWA_FROM(name) p.name = c.name;
  EDWA_PLANNER_PARAMS(EDWA_FROM)
#undef EDWA_FROM
  p.energy_predictor = parseEnergyPredictor(c.energy_predictor, "energy_predictor");
  p.energy_normalization = parseEnergyNormalization(c.energy_normalization, "energy_normalization");
  p.validate();
  return p;
}

energy_dwa_local_planner::EnergyDWAPlannerConfig toConfig(const PlannerParams& p) {
  energy_dwa_local_planner::EnergyDWAPlannerConfig c;
#define EDWA_TO(name) c.name = p.name;
  EDWA_PLANNER_PARAMS(EDWA_TO)
#undef EDWA_TO
  c.energy_predictor = toString(p.energy_predictor);
  c.energy_normalization = toString(p.energy_normalization);
  return c;
}

}  // namespace edwa::ros_conv
