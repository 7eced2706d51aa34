// PlannerParams from ROS: private parameters with dwa_local_planner's names (so an existing DWA
// configuration works unchanged) and dynamic_reconfigure's EnergyDWAPlannerConfig. Shared by the
// nav_core plugin and planner_node. Both validate (InvalidInput names the parameter and value).
#pragma once

#include <ros/node_handle.h>

#include "energy_dwa_local_planner/EnergyDWAPlannerConfig.h"
#include "energy_dwa_local_planner/planning/planner_params.hpp"

namespace edwa::ros_conv {

// Starts from `base` (e.g. config/planner.yaml) and applies every parameter present under `nh`.
// dwa_local_planner's aliases are accepted: max_rot_vel / max_vel_trans for the limits.
PlannerParams plannerParams(const ros::NodeHandle& nh, const PlannerParams& base);
PlannerParams plannerParams(const energy_dwa_local_planner::EnergyDWAPlannerConfig& config, const PlannerParams& base);
energy_dwa_local_planner::EnergyDWAPlannerConfig toConfig(const PlannerParams& params);

}  // namespace edwa::ros_conv
