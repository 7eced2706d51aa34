// The signals the datasets record and the learned models use (DESIGN.md §6), each with its one
// name and unit. Model files, dataset sidecars and callers all spell features this way.
//
//   model 1 (task com):    paper inputs v, omega, tau_r, tau_l            → r_x, r_y
//   model 2 (task torque): paper inputs v, omega, r_x, r_y                → tau_r, tau_l
//   the extended feature set adds v_dot, omega_dot and m to either input list.
#pragma once

#include <string>
#include <vector>

namespace edwa {

struct FeatureInfo {
  const char* name;
  const char* unit;
  const char* description;
};

// Every known feature, in the order datasets store them.
const std::vector<FeatureInfo>& featureCatalog();
// nullptr when `name` is not a known feature.
const FeatureInfo* findFeature(const std::string& name);
// "v, omega, v_dot, ..." for error messages.
std::string knownFeatureNames();

enum class MlpTask { kCom, kTorque };  // model 1: CoM (r_x, r_y); model 2: wheel torques

// "com" or "torque"; InvalidInput naming `field` otherwise.
MlpTask parseMlpTask(const std::string& text, const std::string& field);
const char* toString(MlpTask task);

// The feature lists of the paper (Table 1) and of our extended set (adds v_dot, omega_dot, m).
std::vector<std::string> paperInputs(MlpTask task);
std::vector<std::string> extendedInputs(MlpTask task);
std::vector<std::string> taskOutputs(MlpTask task);

}  // namespace edwa
