#include "energy_dwa_local_planner/planning/planner_params.hpp"

#include <algorithm>
#include <cmath>
#include <cctype>
#include <cstdlib>

#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/common/yaml_reader.hpp"
#include "energy_dwa_local_planner/planning/critic_registry.hpp"

#ifndef EDWA_SOURCE_DIR
#define EDWA_SOURCE_DIR "."
#endif

namespace edwa {

namespace {
// (0, hi]: the upper bounds are physical (no wheeled SGV is faster), and keep the grids' index
// arithmetic and the plan's extension finite (max_vel_x 1e300 crashed the obstacle critic).
void requireUpTo(double v, double hi, const std::string& field) {
  if (!(v > 0.0 && v <= hi)) throw InvalidInput(field, formatNumber(v), "a finite value in (0, " + formatNumber(hi) + "]");
}
}  // namespace

void PlannerParams::validate(const std::string& p) const {
  requireFinite(max_vel_x, p + "max_vel_x");
  requireFinite(min_vel_x, p + "min_vel_x");
  requireUpTo(max_vel_x, 100.0, p + "max_vel_x");
  // No reversing: the rollouts, the oscillation guard and the energy model plan forward motion, and
  // the SGV's lidar looks forward. A dwa_local_planner configuration with min_vel_x < 0 is refused
  // rather than quietly driven forwards only.
  if (min_vel_x < 0.0)
    throw InvalidInput(p + "min_vel_x", formatNumber(min_vel_x),
                       "a finite value >= 0 (this planner does not drive backwards: set min_vel_x to 0)");
  if (!(min_vel_x <= max_vel_x)) throw InvalidInput(p + "min_vel_x", formatNumber(min_vel_x), "<= max_vel_x (" + formatNumber(max_vel_x) + ")");
  requireUpTo(max_vel_trans, 100.0, p + "max_vel_trans");
  requireNonNegative(min_vel_trans, p + "min_vel_trans");
  if (min_vel_trans > max_vel_trans)
    throw InvalidInput(p + "min_vel_trans", formatNumber(min_vel_trans), "<= max_vel_trans (" + formatNumber(max_vel_trans) + ")");
  requireUpTo(max_vel_theta, 100.0, p + "max_vel_theta");
  requireNonNegative(min_vel_theta, p + "min_vel_theta");
  if (min_vel_theta > max_vel_theta)
    throw InvalidInput(p + "min_vel_theta", formatNumber(min_vel_theta), "<= max_vel_theta (" + formatNumber(max_vel_theta) + ")");
  requireUpTo(acc_lim_x, 1000.0, p + "acc_lim_x");
  requireUpTo(acc_lim_theta, 1000.0, p + "acc_lim_theta");
  requireNonNegative(trans_stopped_vel, p + "trans_stopped_vel");
  requireNonNegative(theta_stopped_vel, p + "theta_stopped_vel");
  requireInRange(sim_time, 0.1, 10.0, p + "sim_time");
  requireUpTo(sim_granularity, 10.0, p + "sim_granularity");
  requireUpTo(angular_sim_granularity, 10.0, p + "angular_sim_granularity");
  requireInRange(sim_dt, 0.005, 1.0, p + "sim_dt");
  if (vx_samples < 1 || vx_samples > 200) throw InvalidInput(p + "vx_samples", std::to_string(vx_samples), "an integer in [1, 200]");
  if (vth_samples < 1 || vth_samples > 400) throw InvalidInput(p + "vth_samples", std::to_string(vth_samples), "an integer in [1, 400]");
  requireInRange(controller_frequency, 0.5, 200.0, p + "controller_frequency");
  requireNonNegative(path_distance_bias, p + "path_distance_bias");
  requireNonNegative(goal_distance_bias, p + "goal_distance_bias");
  requireNonNegative(occdist_scale, p + "occdist_scale");
  requireNonNegative(twirling_scale, p + "twirling_scale");
  requireInRange(forward_point_distance, 0.0, 10.0, p + "forward_point_distance");
  requireInRange(alignment_bias_share, 0.0, 10.0, p + "alignment_bias_share");
  requireNonNegative(forward_velocity_scale, p + "forward_velocity_scale");
  requireNonNegative(energy_scale, p + "energy_scale");
  requireInRange(footprint_padding, 0.0, 1.0, p + "footprint_padding");
  requireInRange(inflation_radius, 0.0, 10.0, p + "inflation_radius");
  requireInRange(cost_scaling_factor, 0.0, 1000.0, p + "cost_scaling_factor");
  requireInRange(stop_time_buffer, 0.0, 10.0, p + "stop_time_buffer");
  requireInRange(stop_clearance, 0.0, 10.0, p + "stop_clearance");
  requireInRange(scaling_speed, 0.0, 100.0, p + "scaling_speed");
  requireInRange(max_scaling_factor, 0.0, 10.0, p + "max_scaling_factor");
  requireNonNegative(oscillation_reset_dist, p + "oscillation_reset_dist");
  requireNonNegative(oscillation_reset_angle, p + "oscillation_reset_angle");
  requireUpTo(xy_goal_tolerance, 100.0, p + "xy_goal_tolerance");
  requireUpTo(yaw_goal_tolerance, 10.0, p + "yaw_goal_tolerance");
  requireUpTo(no_valid_patience_s, 3600.0, p + "no_valid_patience_s");
  requireUpTo(standstill_patience_s, 3600.0, p + "standstill_patience_s");
  // The critics: registered names, each once, the obstacle critic among them (without it nothing
  // keeps the SGV off obstacles).
  std::string known;
  for (const std::string& n : criticNames()) known += (known.empty() ? "" : ", ") + n;
  for (std::size_t i = 0; i < critics.size(); ++i) {
    if (std::find(criticNames().begin(), criticNames().end(), critics[i]) == criticNames().end())
      throw InvalidInput(p + "critics", "'" + critics[i] + "' (entry " + std::to_string(i) + ")", "a critic name: one of " + known);
    if (std::find(critics.begin(), critics.begin() + static_cast<std::ptrdiff_t>(i), critics[i]) != critics.begin() + static_cast<std::ptrdiff_t>(i))
      throw InvalidInput(p + "critics", "'" + critics[i] + "' listed twice (entry " + std::to_string(i) + ")", "each critic at most once");
  }
  if (std::find(critics.begin(), critics.end(), "obstacle") == critics.end())
    throw InvalidInput(p + "critics", "[" + criticListText(critics) + "]",
                       "a list that includes obstacle (it rejects the candidates that collide)");
  if (steps() > 1000) throw InvalidInput(p + "sim_time", formatNumber(sim_time), "at most 1000 rollout steps of sim_dt");
  // The rollouts are arrays of batch x steps poses, allocated at configuration: bounded.
  const long long poses = static_cast<long long>(batchSize()) * steps();
  if (poses > kMaxRolloutPoses)
    throw InvalidInput(p + "vx_samples x vth_samples x steps", std::to_string(vx_samples) + " x " + std::to_string(vth_samples) +
                           " x " + std::to_string(steps()) + " = " + std::to_string(poses) + " rollout poses",
                       "at most " + std::to_string(kMaxRolloutPoses) + " (fewer samples, a shorter sim_time or a longer sim_dt)");
}

double PlannerParams::stepDt() const {
  // Steps no longer than sim_dt, and short enough that poses are at most sim_granularity apart
  // and turn at most angular_sim_granularity between them (as dwa_local_planner's rollouts).
  const double dt = std::min({sim_dt, sim_granularity / std::max(max_vel_x, 1e-6),
                              angular_sim_granularity / std::max(max_vel_theta, 1e-6)});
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

std::vector<std::string> parseCriticList(const std::string& text) {
  std::vector<std::string> out;
  std::string name;
  for (const char c : text + " ") {
    if (c == ',' || std::isspace(static_cast<unsigned char>(c))) {
      if (!name.empty()) out.push_back(name), name.clear();
    } else {
      name += c;
    }
  }
  return out;
}

std::string criticListText(const std::vector<std::string>& critics) {
  std::string text;
  for (const std::string& n : critics) text += (text.empty() ? "" : " ") + n;
  return text;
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

namespace {

void readField(const YamlReader& y, const char* key, double& v) { v = y.number(key, v); }
void readField(const YamlReader& y, const char* key, bool& v) { v = y.flag(key, v); }
void readField(const YamlReader& y, const char* key, int& v) { v = y.integer(key, v); }

}  // namespace

const std::vector<std::string>& plannerParamNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
#define EDWA_NAME(name) n.push_back(#name);
    EDWA_PLANNER_PARAMS(EDWA_NAME)
#undef EDWA_NAME
    for (const char* s : {"controller_frequency", "energy_predictor", "energy_normalization", "energy_model_path", "critics"}) n.push_back(s);
    return n;
  }();
  return names;
}

namespace {

// The parameters of `y` over `p` (a name absent from `y` keeps p's value), validated; errors name
// `origin` and the field.
PlannerParams readPlannerParams(const YamlReader& y, PlannerParams p, const std::string& origin) {
  const std::vector<std::string>& known = plannerParamNames();
  for (const std::string& key : y.keys())
    if (std::find(known.begin(), known.end(), key) == known.end()) {
      std::string list;
      for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
      throw InvalidInput(y.where(key), "unknown field", "one of: " + list);
    }
#define EDWA_READ(name) readField(y, #name, p.name);
  EDWA_PLANNER_PARAMS(EDWA_READ)
#undef EDWA_READ
  readField(y, "controller_frequency", p.controller_frequency);
  p.energy_predictor = parseEnergyPredictor(y.text("energy_predictor", toString(p.energy_predictor)), y.where("energy_predictor"));
  p.energy_normalization = parseEnergyNormalization(y.text("energy_normalization", toString(p.energy_normalization)),
                                                    y.where("energy_normalization"));
  p.energy_model_path = y.text("energy_model_path", p.energy_model_path);
  if (y.has("critics")) {  // a list of names, or one text of them (a --param value)
    p.critics.clear();
    if (y.isList("critics"))
      for (const YamlReader& item : y.sequence("critics")) p.critics.push_back(item.scalarText());
    else
      p.critics = parseCriticList(y.text("critics"));
  }
  p.validate(origin + ": ");
  return p;
}

}  // namespace

PlannerParams loadPlannerParams(const std::string& path) {
  return readPlannerParams(YamlReader::fromFile(path), PlannerParams{}, path);
}

PlannerParams overridePlannerParams(const PlannerParams& base, const std::vector<std::string>& assignments,
                                    const std::string& origin) {
  // Built as a YAML node and emitted, so a value is one scalar whatever it contains; then read by
  // the same code as config/planner.yaml, with its checks.
  YAML::Node node(YAML::NodeType::Map);
  for (const std::string& a : assignments) {
    const std::size_t eq = a.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == a.size())
      throw InvalidInput(origin, "'" + a + "'", "NAME=VALUE with NAME a planner parameter (config/planner.yaml)");
    const std::string name = a.substr(0, eq);
    if (node[name]) throw InvalidInput(origin + ": " + name, "given twice", "each parameter at most once");
    node[name] = a.substr(eq + 1);
  }
  YAML::Emitter out;
  out << node;
  return readPlannerParams(YamlReader::fromString(out.c_str(), origin), base, origin);
}

std::string defaultPlannerConfigPath() {
  const char* dir = std::getenv("EDWA_CONFIG_DIR");
  return std::string(dir && *dir ? dir : EDWA_SOURCE_DIR "/config") + "/planner.yaml";
}

}  // namespace edwa
