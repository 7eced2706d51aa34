#include "energy_dwa_local_planner/planning/planner_params.hpp"

#include <cmath>
#include <cstdlib>

#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/common/yaml_reader.hpp"

#ifndef EDWA_SOURCE_DIR
#define EDWA_SOURCE_DIR "."
#endif

namespace edwa {

void PlannerParams::validate(const std::string& p) const {
  requireFinite(max_vel_x, p + "max_vel_x");
  requireFinite(min_vel_x, p + "min_vel_x");
  if (!(max_vel_x > 0.0)) throw InvalidInput(p + "max_vel_x", formatNumber(max_vel_x), "> 0");
  if (!(min_vel_x <= max_vel_x)) throw InvalidInput(p + "min_vel_x", formatNumber(min_vel_x), "<= max_vel_x (" + formatNumber(max_vel_x) + ")");
  requirePositive(max_vel_theta, p + "max_vel_theta");
  requireInRange(min_vel_theta, 0.0, max_vel_theta, p + "min_vel_theta");
  requirePositive(acc_lim_x, p + "acc_lim_x");
  requirePositive(acc_lim_theta, p + "acc_lim_theta");
  requireNonNegative(trans_stopped_vel, p + "trans_stopped_vel");
  requireNonNegative(theta_stopped_vel, p + "theta_stopped_vel");
  requireInRange(sim_time, 0.1, 10.0, p + "sim_time");
  requirePositive(sim_granularity, p + "sim_granularity");
  requireInRange(sim_dt, 0.005, 1.0, p + "sim_dt");
  if (vx_samples < 1 || vx_samples > 200) throw InvalidInput(p + "vx_samples", std::to_string(vx_samples), "1..200");
  if (vth_samples < 1 || vth_samples > 400) throw InvalidInput(p + "vth_samples", std::to_string(vth_samples), "1..400");
  requireInRange(controller_frequency, 0.5, 200.0, p + "controller_frequency");
  requireNonNegative(path_distance_bias, p + "path_distance_bias");
  requireNonNegative(goal_distance_bias, p + "goal_distance_bias");
  requireNonNegative(occdist_scale, p + "occdist_scale");
  requireNonNegative(forward_point_distance, p + "forward_point_distance");
  requireNonNegative(forward_velocity_scale, p + "forward_velocity_scale");
  requireNonNegative(energy_scale, p + "energy_scale");
  requireInRange(footprint_padding, 0.0, 1.0, p + "footprint_padding");
  requireNonNegative(inflation_radius, p + "inflation_radius");
  requireNonNegative(cost_scaling_factor, p + "cost_scaling_factor");
  requireNonNegative(oscillation_reset_dist, p + "oscillation_reset_dist");
  requireNonNegative(oscillation_reset_angle, p + "oscillation_reset_angle");
  requirePositive(xy_goal_tolerance, p + "xy_goal_tolerance");
  requirePositive(yaw_goal_tolerance, p + "yaw_goal_tolerance");
  requirePositive(no_valid_patience_s, p + "no_valid_patience_s");
  if (steps() > 1000) throw InvalidInput(p + "sim_time", formatNumber(sim_time), "at most 1000 rollout steps of sim_dt");
}

double PlannerParams::stepDt() const {
  // Steps no longer than sim_dt, and short enough that poses are at most sim_granularity apart.
  const double dt = std::min(sim_dt, sim_granularity / std::max(max_vel_x, 1e-6));
  return sim_time / std::ceil(sim_time / dt - 1e-9);
}

int PlannerParams::steps() const { return static_cast<int>(std::lround(sim_time / stepDt())); }

EnergyPredictor parseEnergyPredictor(const std::string& text, const std::string& field) {
  if (text == "mlp") return EnergyPredictor::kMlp;
  if (text == "physics") return EnergyPredictor::kPhysics;
  throw InvalidInput(field, "'" + text + "'", "mlp or physics");
}

EnergyNormalization parseEnergyNormalization(const std::string& text, const std::string& field) {
  if (text == "to_goal") return EnergyNormalization::kToGoal;
  if (text == "per_horizon") return EnergyNormalization::kPerHorizon;
  if (text == "per_metre") return EnergyNormalization::kPerMetre;
  throw InvalidInput(field, "'" + text + "'", "to_goal, per_horizon or per_metre");
}

const char* toString(EnergyPredictor p) { return p == EnergyPredictor::kMlp ? "mlp" : "physics"; }
const char* toString(EnergyNormalization n) {
  switch (n) {
    case EnergyNormalization::kToGoal: return "to_goal";
    case EnergyNormalization::kPerHorizon: return "per_horizon";
    case EnergyNormalization::kPerMetre: return "per_metre";
  }
  return "?";
}

PlannerParams loadPlannerParams(const std::string& path) {
  const YamlReader y = YamlReader::fromFile(path);
  y.allowOnly({"max_vel_x", "min_vel_x", "max_vel_theta", "min_vel_theta", "acc_lim_x", "acc_lim_theta",
               "trans_stopped_vel", "theta_stopped_vel", "sim_time", "sim_granularity", "sim_dt", "vx_samples",
               "vth_samples", "controller_frequency", "path_distance_bias", "goal_distance_bias", "occdist_scale",
               "forward_point_distance", "forward_velocity_scale", "energy_scale", "footprint_padding",
               "inflation_radius", "cost_scaling_factor", "oscillation_reset_dist", "oscillation_reset_angle",
               "xy_goal_tolerance", "yaw_goal_tolerance", "latch_xy_goal_tolerance", "prune_plan", "energy_predictor",
               "energy_normalization", "energy_model_path", "no_valid_patience_s", "use_dwa"});
  PlannerParams p;
  const auto num = [&](const char* k, double& v) { v = y.number(k, v); };
  num("max_vel_x", p.max_vel_x);
  num("min_vel_x", p.min_vel_x);
  num("max_vel_theta", p.max_vel_theta);
  num("min_vel_theta", p.min_vel_theta);
  num("acc_lim_x", p.acc_lim_x);
  num("acc_lim_theta", p.acc_lim_theta);
  num("trans_stopped_vel", p.trans_stopped_vel);
  num("theta_stopped_vel", p.theta_stopped_vel);
  num("sim_time", p.sim_time);
  num("sim_granularity", p.sim_granularity);
  num("sim_dt", p.sim_dt);
  double vx = p.vx_samples, vth = p.vth_samples;
  num("vx_samples", vx);
  num("vth_samples", vth);
  if (vx != std::floor(vx)) throw InvalidInput(y.where("vx_samples"), formatNumber(vx), "a whole number");
  if (vth != std::floor(vth)) throw InvalidInput(y.where("vth_samples"), formatNumber(vth), "a whole number");
  p.vx_samples = static_cast<int>(vx);
  p.vth_samples = static_cast<int>(vth);
  num("controller_frequency", p.controller_frequency);
  num("path_distance_bias", p.path_distance_bias);
  num("goal_distance_bias", p.goal_distance_bias);
  num("occdist_scale", p.occdist_scale);
  num("forward_point_distance", p.forward_point_distance);
  num("forward_velocity_scale", p.forward_velocity_scale);
  num("energy_scale", p.energy_scale);
  num("footprint_padding", p.footprint_padding);
  num("inflation_radius", p.inflation_radius);
  num("cost_scaling_factor", p.cost_scaling_factor);
  num("oscillation_reset_dist", p.oscillation_reset_dist);
  num("oscillation_reset_angle", p.oscillation_reset_angle);
  num("xy_goal_tolerance", p.xy_goal_tolerance);
  num("yaw_goal_tolerance", p.yaw_goal_tolerance);
  num("no_valid_patience_s", p.no_valid_patience_s);
  p.latch_xy_goal_tolerance = y.flag("latch_xy_goal_tolerance", p.latch_xy_goal_tolerance);
  p.prune_plan = y.flag("prune_plan", p.prune_plan);
  p.use_dwa = y.flag("use_dwa", p.use_dwa);
  p.energy_predictor = parseEnergyPredictor(y.text("energy_predictor", toString(p.energy_predictor)), y.where("energy_predictor"));
  p.energy_normalization = parseEnergyNormalization(y.text("energy_normalization", toString(p.energy_normalization)),
                                                    y.where("energy_normalization"));
  p.energy_model_path = y.text("energy_model_path", p.energy_model_path);
  p.validate(path + ": ");
  return p;
}

std::string defaultPlannerConfigPath() {
  const char* dir = std::getenv("EDWA_CONFIG_DIR");
  return std::string(dir && *dir ? dir : EDWA_SOURCE_DIR "/config") + "/planner.yaml";
}

}  // namespace edwa
