#include "energy_dwa_local_planner/ros/planner_host.hpp"

#include <ros/console.h>
#include <std_msgs/String.h>

#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/planning/torque_predictor_factory.hpp"

namespace edwa::ros_conv {

HostConfig loadHostConfig(const ros::NodeHandle& nh) {
  const std::string config_dir = nh.param<std::string>("config_dir", "");
  HostConfig out;
  out.sgv = loadSgvConfig(config_dir.empty() ? defaultSgvConfigPath() : config_dir + "/sgv.yaml");
  out.file = loadPlannerParams(config_dir.empty() ? defaultPlannerConfigPath() : config_dir + "/planner.yaml");
  return out;
}

const VehicleSpec& hostVehicle(const SgvConfig& sgv, const std::string& vehicle, const Scenario* scenario,
                               std::string* source) {
  if (!vehicle.empty()) {
    if (source) *source = "from ~vehicle";
    return sgv.vehicle(vehicle);
  }
  if (scenario) {
    if (source) *source = "the preset of world " + scenario->name;
    return sgv.vehicle(scenario->vehicle);
  }
  if (source) *source = "sgv.yaml's default_vehicle (neither ~vehicle nor ~world is set)";
  return sgv.vehicle();
}

bool applyReconfigure(energy_dwa_local_planner::EnergyDWAPlannerConfig& config, ReconfigureTarget target,
                      const std::function<void(PlannerParams&)>& fix, std::string* error) {
  try {
    if (config.restore_defaults) config = toConfig(target.start);
    PlannerParams next = plannerParams(config, target.params);
    if (fix) fix(next);
    if (next.energy_predictor != target.params.energy_predictor)
      target.planner.reconfigure(next, makeTorquePredictor(next, target.vehicle, target.sgv));
    else
      target.planner.reconfigure(next);
    target.params = next;
    target.monitor.reconfigure(target.params);
    return true;
  } catch (const std::exception& err) {  // InvalidInput names the parameter and the value
    if (error) *error = err.what();
    config = toConfig(target.params);
    return false;
  }
}

ros::Publisher publishStartup(ros::NodeHandle& nh, const char* who, const std::string& started, const ParamReport& report) {
  std_msgs::String startup;
  startup.data = started;
  for (const std::string& line : {report.renamedLine(), report.ignoredLine()})
    if (!line.empty()) {
      ROS_WARN("%s: %s", who, line.c_str());
      startup.data += "\n" + line;
    }
  ROS_INFO("%s: %s", who, started.c_str());
  ros::Publisher pub = nh.advertise<std_msgs::String>("parameter_report", 1, true);
  pub.publish(startup);
  return pub;
}

}  // namespace edwa::ros_conv
