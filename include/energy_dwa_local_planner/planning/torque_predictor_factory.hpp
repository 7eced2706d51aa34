// makeTorquePredictor: the energy critic's predictor as the parameters choose it — `physics` (the
// kinetic model's inverse dynamics) or `mlp` (the paper's model 2 from energy_model_path, default
// models/model2_extended.json). Throws InvalidInput for an unusable model file.
#pragma once

#include <memory>

#include "energy_dwa_local_planner/planning/planner_params.hpp"
#include "energy_dwa_local_planner/planning/torque_predictor.hpp"
#include "energy_dwa_local_planner/sgv_config.hpp"

namespace edwa {

std::unique_ptr<TorquePredictor> makeTorquePredictor(const PlannerParams& params, const VehicleSpec& vehicle,
                                                     const SgvConfig& sgv);

}  // namespace edwa
