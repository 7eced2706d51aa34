#include "energy_dwa_local_planner/ros/planner_params_ros.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "energy_dwa_local_planner/common/invalid_input.hpp"

namespace edwa::ros_conv {

namespace {

using XmlRpc::XmlRpcValue;

// dwa_local_planner's parameters (and base_local_planner's names such configurations carry) that
// do not apply to this planner, with the reason the warning line gives.
const char* const kLateral = "the SGV is a differential drive: no lateral motion";
const char* const kAccTrans = "dwa_local_planner does not apply it either: acc_lim_x limits the translation";
const std::vector<std::pair<std::string, const char*>>& ignoredParams() {
  static const std::vector<std::pair<std::string, const char*>> list = {
      {"max_vel_y", kLateral},      {"min_vel_y", kLateral},       {"acc_lim_y", kLateral},
      {"vy_samples", kLateral},     {"holonomic_robot", kLateral}, {"acc_lim_trans", kAccTrans},
      {"acc_limit_trans", kAccTrans},
      {"cheat_factor", "an undocumented factor: the alignment terms switch off within forward_point_distance of the "
                       "goal, as with its default 1"},
  };
  return list;
}

bool contains(const std::vector<std::string>& names, const std::string& name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

bool isNumber(const XmlRpcValue& v) {
  return v.getType() == XmlRpcValue::TypeDouble || v.getType() == XmlRpcValue::TypeInt;
}

double number(const XmlRpcValue& v) {
  return v.getType() == XmlRpcValue::TypeInt ? static_cast<int>(v) : static_cast<double>(v);
}

// One value into a field of PlannerParams, or InvalidInput naming the parameter and the value.
void assign(const XmlRpcValue& v, const std::string& field, double& out) {
  if (!isNumber(v)) throw InvalidInput(field, valueText(v), "a number");
  out = number(v);
}

void assign(const XmlRpcValue& v, const std::string& field, int& out) {
  if (!isNumber(v)) throw InvalidInput(field, valueText(v), "an integer");
  const double x = number(v);
  if (x != std::floor(x) || std::abs(x) > 1e9) throw InvalidInput(field, valueText(v), "an integer");
  out = static_cast<int>(x);
}

void assign(const XmlRpcValue& v, const std::string& field, bool& out) {
  if (v.getType() != XmlRpcValue::TypeBoolean) throw InvalidInput(field, valueText(v), "true or false");
  out = static_cast<bool>(v);
}

void assign(const XmlRpcValue& v, const std::string& field, std::string& out) {
  if (v.getType() != XmlRpcValue::TypeString) throw InvalidInput(field, valueText(v), "a string");
  out = static_cast<std::string>(v);
}

// Sets the PlannerParams field called `name` from `v`; false if there is none of that name.
bool assignByName(PlannerParams& p, const std::string& name, const XmlRpcValue& v, const std::string& field) {
#define EDWA_ASSIGN(param) \
  if (name == #param) {    \
    assign(v, field, p.param); \
    return true;           \
  }
  EDWA_PLANNER_PARAMS(EDWA_ASSIGN)
  EDWA_ASSIGN(controller_frequency)
  EDWA_ASSIGN(energy_model_path)
#undef EDWA_ASSIGN
  std::string text;
  if (name == "energy_predictor") {
    assign(v, field, text);
    p.energy_predictor = parseEnergyPredictor(text, field);
    return true;
  }
  if (name == "energy_normalization") {
    assign(v, field, text);
    p.energy_normalization = parseEnergyNormalization(text, field);
    return true;
  }
  if (name == "critics") {  // a list of names (as DWB's), or one text of them (dynamic_reconfigure's)
    if (v.getType() == XmlRpcValue::TypeString) {
      p.critics = parseCriticList(static_cast<std::string>(v));
      return true;
    }
    if (v.getType() != XmlRpcValue::TypeArray) throw InvalidInput(field, valueText(v), "a list of critic names");
    std::vector<std::string> names;
    for (int i = 0; i < v.size(); ++i) {
      if (v[i].getType() != XmlRpcValue::TypeString)
        throw InvalidInput(field + "[" + std::to_string(i) + "]", valueText(v[i]), "a critic name (a string)");
      names.push_back(static_cast<std::string>(v[i]));
    }
    p.critics = names;
    return true;
  }
  return false;
}

}  // namespace

std::string valueText(const XmlRpcValue& v) {
  switch (v.getType()) {
    case XmlRpcValue::TypeBoolean: return static_cast<bool>(v) ? "true" : "false";
    case XmlRpcValue::TypeInt: return std::to_string(static_cast<int>(v));
    case XmlRpcValue::TypeDouble: return formatNumber(static_cast<double>(v));
    case XmlRpcValue::TypeString: return "'" + static_cast<std::string>(v) + "'";
    default: {
      std::ostringstream text;
      text << v;
      return text.str();
    }
  }
}

const std::vector<std::string>& pluginOptionNames() {
  static const std::vector<std::string> names = {"config_dir",      "vehicle",         "world",          "odom_topic",
                                                 "load_topic",      "odom_timeout_s",  "publish_traj_pc", "publish_cost_grid_pc",
                                                 "global_frame_id", "restore_defaults"};
  return names;
}

const std::vector<std::string>& plannerNodeOptionNames() {
  static const std::vector<std::string> names = {
      "config_dir",     "world",          "vehicle",          "map_frame",        "base_frame",
      "odom_topic",     "odom_timeout_s", "scan_timeout_s",   "local_window_m",   "obstacle_range_m",
      "raytrace_range_m", "publish_traj_pc", "publish_cost_grid_pc", "global_frame_id", "restore_defaults"};
  return names;
}

void useHostRate(PlannerParams& p, double host_rate_hz, const XmlRpcValue& ns, ParamReport& report) {
  // A value in this planner's namespace (turtlebot-style configurations put one there) would size
  // the dynamic window and the one-period command for a rate move_base does not run at.
  if (ns.getType() == XmlRpcValue::TypeStruct && ns.hasMember("controller_frequency")) {
    const XmlRpcValue& own = ns["controller_frequency"];
    if (!isNumber(own) || number(own) != host_rate_hz)
      report.ignore("controller_frequency", own,
                    "the planner runs at move_base's controller_frequency, " + formatNumber(host_rate_hz) + " Hz");
  }
  p.controller_frequency = host_rate_hz;
}

const std::vector<std::pair<std::string, std::string>>& renamedParams() {
  // dwa_local_planner's DWAPlannerROS warns about the first six ("deprecated (and will not load
  // properly)"); vtheta_samples is base_local_planner's TrajectoryPlannerROS name.
  static const std::vector<std::pair<std::string, std::string>> list = {
      {"max_trans_vel", "max_vel_trans"}, {"min_trans_vel", "min_vel_trans"},   {"max_rot_vel", "max_vel_theta"},
      {"min_rot_vel", "min_vel_theta"},   {"rot_stopped_vel", "theta_stopped_vel"}, {"vtheta_samples", "vth_samples"},
  };
  return list;
}

void ParamReport::ignore(const std::string& name, const XmlRpcValue& value, const std::string& reason) {
  ignored.emplace_back(name + " " + valueText(value), reason);
}

std::string ParamReport::renamedLine() const {
  std::string line;
  for (const auto& [old_name, current] : renamed) line += (line.empty() ? "" : ", ") + old_name + " -> " + current;
  return line.empty() ? line : "older names read as their current ones: " + line;
}

std::string ParamReport::ignoredLine() const {
  // Grouped by reason, in the order the reasons first appear.
  std::vector<std::string> reasons;
  for (const auto& [item, reason] : ignored)
    if (!contains(reasons, reason)) reasons.push_back(reason);
  std::string line;
  for (const std::string& reason : reasons) {
    std::string names;
    for (const auto& [item, r] : ignored)
      if (r == reason) names += (names.empty() ? "" : ", ") + item;
    line += (line.empty() ? "" : "; ") + names + " (" + reason + ")";
  }
  return line.empty() ? line : "ignored parameters: " + line;
}

PlannerParams plannerParams(const XmlRpcValue& ns, const PlannerParams& base, const std::string& where,
                            const std::vector<std::string>& host_names, ParamReport* report) {
  PlannerParams p = base;
  ParamReport local;
  ParamReport& out = report ? *report : local;
  if (ns.getType() != XmlRpcValue::TypeStruct) {
    p.validate(where);
    return p;
  }
  const auto has = [&](const std::string& name) { return ns.hasMember(name); };
  // The current names first, so an older name never overrides them.
  for (auto it = ns.begin(); it != ns.end(); ++it) assignByName(p, it->first, it->second, where + it->first);
  for (auto it = ns.begin(); it != ns.end(); ++it) {
    const std::string& name = it->first;
    if (contains(plannerParamNames(), name) || contains(host_names, name)) continue;
    const auto renamed = std::find_if(renamedParams().begin(), renamedParams().end(),
                                      [&](const auto& r) { return r.first == name; });
    if (renamed != renamedParams().end()) {
      if (has(renamed->second)) {
        out.ignore(name, it->second, "an older name of " + renamed->second + ", which is set too and used");
      } else {
        assignByName(p, renamed->second, it->second, where + name);
        out.renamed.emplace_back(name, renamed->second);
      }
      continue;
    }
    const auto ignored = std::find_if(ignoredParams().begin(), ignoredParams().end(),
                                      [&](const auto& r) { return r.first == name; });
    if (ignored != ignoredParams().end()) {
      out.ignore(name, it->second, ignored->second);
      continue;
    }
    out.ignore(name, it->second, "not a parameter of dwa_local_planner or of this planner");
  }
  p.validate(where);
  return p;
}

PlannerParams plannerParams(const ros::NodeHandle& nh, const PlannerParams& base, const std::vector<std::string>& host_names,
                            ParamReport* report) {
  XmlRpcValue ns;
  if (!nh.getParam(nh.getNamespace(), ns)) ns = XmlRpcValue();
  return plannerParams(ns, base, nh.getNamespace() + "/", host_names, report);
}

PlannerParams plannerParams(const energy_dwa_local_planner::EnergyDWAPlannerConfig& c, const PlannerParams& base) {
  PlannerParams p = base;
#define EDWA_FROM(name) p.name = c.name;
  EDWA_PLANNER_PARAMS(EDWA_FROM)
#undef EDWA_FROM
  p.energy_predictor = parseEnergyPredictor(c.energy_predictor, "energy_predictor");
  p.energy_normalization = parseEnergyNormalization(c.energy_normalization, "energy_normalization");
  p.critics = parseCriticList(c.critics);
  p.validate();
  return p;
}

energy_dwa_local_planner::EnergyDWAPlannerConfig toConfig(const PlannerParams& p) {
  energy_dwa_local_planner::EnergyDWAPlannerConfig c = energy_dwa_local_planner::EnergyDWAPlannerConfig::__getDefault__();
#define EDWA_TO(name) c.name = p.name;
  EDWA_PLANNER_PARAMS(EDWA_TO)
#undef EDWA_TO
  c.energy_predictor = toString(p.energy_predictor);
  c.energy_normalization = toString(p.energy_normalization);
  c.critics = criticListText(p.critics);
  return c;
}

}  // namespace edwa::ros_conv
