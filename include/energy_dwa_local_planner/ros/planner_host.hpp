// What the planner's two hosts (the nav_core plugin EnergyDWAPlannerROS and planner_node) set up
// and change the same way, written once (issue 14, item 3): the configuration files under
// ~config_dir, the SGV they plan for, a live reconfigure of a running planner that keeps the
// previous parameters when the new ones are invalid, and the start-up report. Each host keeps its
// own transport (costmap and move_base's calls, or its own map, scan and action server).
#pragma once

#include <functional>
#include <string>

#include <ros/node_handle.h>
#include <ros/publisher.h>

#include "energy_dwa_local_planner/EnergyDWAPlannerConfig.h"
#include "energy_dwa_local_planner/map/scenario.hpp"
#include "energy_dwa_local_planner/planning/dwa_planner.hpp"
#include "energy_dwa_local_planner/planning/planner_params.hpp"
#include "energy_dwa_local_planner/planning/progress_monitor.hpp"
#include "energy_dwa_local_planner/ros/planner_params_ros.hpp"
#include "energy_dwa_local_planner/sgv_config.hpp"

namespace edwa::ros_conv {

// ~config_dir's sgv.yaml and planner.yaml (the package's config/ when ~config_dir is empty or
// unset); `nh` is the host's private handle. Throws InvalidInput naming the file and field.
struct HostConfig {
  SgvConfig sgv;
  PlannerParams file;  // planner.yaml: the base the host's ROS parameters override
};
HostConfig loadHostConfig(const ros::NodeHandle& nh);

// The SGV a host plans for: `vehicle` (its ~vehicle) if set, else the preset `scenario` drives
// (its ~world, when given), else sgv.yaml's default_vehicle. `source` (if given) says which, for
// the start-up line. Throws InvalidInput for an unknown preset.
const VehicleSpec& hostVehicle(const SgvConfig& sgv, const std::string& vehicle, const Scenario* scenario,
                               std::string* source = nullptr);

// A running planner's state that a reconfigure changes.
struct ReconfigureTarget {
  DwaPlanner& planner;
  PlannerParams& params;        // the parameters in force; replaced on success
  const PlannerParams& start;   // what restore_defaults goes back to
  ProgressMonitor& monitor;
  const VehicleSpec& vehicle;   // for a new torque predictor
  const SgvConfig& sgv;
};

// Applies a dynamic_reconfigure request: restore_defaults (as dwa_local_planner's) goes back to
// `start`; `fix` may adjust the new parameters before they apply (the plugin keeps move_base's
// rate); a new energy_predictor kind is swapped into the same planner (plan, load and state kept).
// On an invalid request returns false with the reason in `error`, keeps the previous parameters
// and sets `config` back to them, so the reconfigure GUI shows what is in force.
bool applyReconfigure(energy_dwa_local_planner::EnergyDWAPlannerConfig& config, ReconfigureTarget target,
                      const std::function<void(PlannerParams&)>& fix, std::string* error);

// Logs the parameter report's lines (warnings) and the host's start-up line (`who`: "planner_node",
// "EnergyDWAPlannerROS"), and latches them on ~parameter_report (`nh`'s) for tools and tests that come
// later than the log. Returns the publisher, which the host keeps.
ros::Publisher publishStartup(ros::NodeHandle& nh, const char* who, const std::string& started, const ParamReport& report);

}  // namespace edwa::ros_conv
