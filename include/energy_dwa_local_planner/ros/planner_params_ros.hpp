// PlannerParams from ROS: private parameters with dwa_local_planner's names (so an existing DWA
// configuration works unchanged) and dynamic_reconfigure's EnergyDWAPlannerConfig. Shared by the
// nav_core plugin and planner_node. Both validate (InvalidInput names the parameter and value).
//
// Every name found under the namespace is accounted for (README, "Coming from dwa_local_planner"):
//   honoured   PlannerParams' own (planner_params.hpp's list), the energy_* strings, and the
//              host's options (`host_names`: odom_topic, publish_traj_pc, ...);
//   renamed    dwa_local_planner's and base_local_planner's older names (max_trans_vel,
//              min_rot_vel, vtheta_samples, ...), read as the current name unless that is set too;
//   ignored    what does not apply to this planner (the lateral velocities of a holonomic base,
//              acc_lim_trans, cheat_factor), with the reason, and every unknown name.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <ros/node_handle.h>
#include <xmlrpcpp/XmlRpcValue.h>

#include "energy_dwa_local_planner/EnergyDWAPlannerConfig.h"
#include "energy_dwa_local_planner/planning/planner_params.hpp"

namespace edwa::ros_conv {

// How the names under a namespace were taken; the host logs the lines once at start.
struct ParamReport {
  std::vector<std::pair<std::string, std::string>> renamed;  // (older name, the name it was read as)
  std::vector<std::pair<std::string, std::string>> ignored;  // ("name value", reason), grouped by reason
  // "older names read as their current ones: max_trans_vel -> max_vel_trans, ..." ('' if none)
  std::string renamedLine() const;
  // "ignored parameters: max_vel_y 0, vy_samples 0 (the SGV is a differential drive ...); ..." ('')
  std::string ignoredLine() const;
  void ignore(const std::string& name, const XmlRpc::XmlRpcValue& value, const std::string& reason);
};

// The hosts' own options beside PlannerParams' (read by the host, not by plannerParams): the nav_core
// plugin's under ~/<name>, planner_node's under ~.
const std::vector<std::string>& pluginOptionNames();
const std::vector<std::string>& plannerNodeOptionNames();

// The plugin runs at move_base's rate (`host_rate_hz`, its controller_frequency): sets it, and
// names a different controller_frequency found in `ns` (the planner's namespace) as ignored.
void useHostRate(PlannerParams& params, double host_rate_hz, const XmlRpc::XmlRpcValue& ns, ParamReport& report);

// dwa_local_planner's older names this planner still reads, as (older, current) pairs.
const std::vector<std::pair<std::string, std::string>>& renamedParams();

// Starts from `base` (e.g. config/planner.yaml) and applies every parameter in `ns` (a struct,
// as ros::NodeHandle::getParam returns a namespace). `where` prefixes names in errors (e.g.
// "/move_base/EnergyDWAPlannerROS/"); `host_names` are the host's own options (not read here).
PlannerParams plannerParams(const XmlRpc::XmlRpcValue& ns, const PlannerParams& base, const std::string& where,
                            const std::vector<std::string>& host_names, ParamReport* report);
// The same for the parameters under `nh`'s namespace.
PlannerParams plannerParams(const ros::NodeHandle& nh, const PlannerParams& base, const std::vector<std::string>& host_names,
                            ParamReport* report);

PlannerParams plannerParams(const energy_dwa_local_planner::EnergyDWAPlannerConfig& config, const PlannerParams& base);
energy_dwa_local_planner::EnergyDWAPlannerConfig toConfig(const PlannerParams& params);

// Text of a parameter value for messages ("0.26", "true", "'fast'").
std::string valueText(const XmlRpc::XmlRpcValue& value);

}  // namespace edwa::ros_conv
