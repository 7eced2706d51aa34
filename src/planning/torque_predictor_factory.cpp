#include "energy_dwa_local_planner/planning/torque_predictor_factory.hpp"

#include "energy_dwa_local_planner/learning/mlp_model.hpp"
#include "energy_dwa_local_planner/planning/mlp_torque_predictor.hpp"

namespace edwa {

std::string defaultEnergyModelPath() { return defaultModelPath("model2_extended.json"); }

std::unique_ptr<TorquePredictor> makeTorquePredictor(const PlannerParams& params, const VehicleSpec& vehicle,
                                                     const SgvConfig& sgv) {
  if (params.energy_predictor == EnergyPredictor::kPhysics)
    return std::make_unique<PhysicsTorquePredictor>(vehicle, sgv.resistance);
  const std::string path = params.energy_model_path.empty() ? defaultEnergyModelPath() : params.energy_model_path;
  return std::make_unique<MlpTorquePredictor>(path, vehicle, sgv.resistance);
}

}  // namespace edwa
