#include "energy_dwa_local_planner/learning/feature_catalog.hpp"

#include "energy_dwa_local_planner/common/invalid_input.hpp"

namespace edwa {

const std::vector<FeatureInfo>& featureCatalog() {
  static const std::vector<FeatureInfo> catalog = {
      {"v", "m/s", "linear velocity of P along body x"},
      {"omega", "rad/s", "yaw rate"},
      {"v_dot", "m/s^2", "linear acceleration, derived from the (noisy) velocity"},
      {"omega_dot", "rad/s^2", "yaw acceleration, derived from the (noisy) yaw rate"},
      {"tau_r", "N*m", "right motor torque at the wheel"},
      {"tau_l", "N*m", "left motor torque at the wheel"},
      {"r_x", "m", "CoM of vehicle plus loads ahead of P (body x)"},
      {"r_y", "m", "CoM of vehicle plus loads left of P (body y)"},
      {"m", "kg", "mass of vehicle plus loads"},
      {"i_z", "kg*m^2", "yaw inertia of vehicle plus loads about their CoM"},
  };
  return catalog;
}

const FeatureInfo* findFeature(const std::string& name) {
  for (const FeatureInfo& f : featureCatalog())
    if (name == f.name) return &f;
  return nullptr;
}

std::string knownFeatureNames() {
  std::string out;
  for (const FeatureInfo& f : featureCatalog()) out += (out.empty() ? "" : ", ") + std::string(f.name);
  return out;
}

MlpTask parseMlpTask(const std::string& text, const std::string& field) {
  if (text == "com") return MlpTask::kCom;
  if (text == "torque") return MlpTask::kTorque;
  throw InvalidInput(field, "'" + text + "'", "com (model 1) or torque (model 2)");
}

const char* toString(MlpTask task) { return task == MlpTask::kCom ? "com" : "torque"; }

std::vector<std::string> paperInputs(MlpTask task) {
  if (task == MlpTask::kCom) return {"v", "omega", "tau_r", "tau_l"};
  return {"v", "omega", "r_x", "r_y"};
}

std::vector<std::string> extendedInputs(MlpTask task) {
  if (task == MlpTask::kCom) return {"v", "omega", "v_dot", "omega_dot", "tau_r", "tau_l", "m"};
  return {"v", "omega", "v_dot", "omega_dot", "r_x", "r_y", "m"};
}

std::vector<std::string> taskOutputs(MlpTask task) {
  if (task == MlpTask::kCom) return {"r_x", "r_y"};
  return {"tau_r", "tau_l"};
}

}  // namespace edwa
