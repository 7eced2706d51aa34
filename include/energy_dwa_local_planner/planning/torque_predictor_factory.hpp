// makeTorquePredictor: the energy critic's predictor as the parameters choose it — `physics` (the
// kinetic model's inverse dynamics) or `mlp` (the paper's model 2 from energy_model_path; '' is
// defaultEnergyModelPath(), the package's models/model2_extended.json, or $EDWA_MODEL_DIR's).
// Throws InvalidInput for an unusable model file (naming the file, field, value and expectation).
#pragma once

#include <memory>
#include <string>

#include "energy_dwa_local_planner/planning/planner_params.hpp"
#include "energy_dwa_local_planner/planning/torque_predictor.hpp"
#include "energy_dwa_local_planner/sgv_config.hpp"

namespace edwa {

std::string defaultEnergyModelPath();
std::unique_ptr<TorquePredictor> makeTorquePredictor(const PlannerParams& params, const VehicleSpec& vehicle,
                                                     const SgvConfig& sgv);

}  // namespace edwa
