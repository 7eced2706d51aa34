#include "energy_dwa_local_planner/planning/torque_predictor_factory.hpp"

#include "energy_dwa_local_planner/common/invalid_input.hpp"

namespace edwa {

std::unique_ptr<TorquePredictor> makeTorquePredictor(const PlannerParams& params, const VehicleSpec& vehicle,
                                                     const SgvConfig& sgv) {
  if (params.energy_predictor == EnergyPredictor::kPhysics)
    return std::make_unique<PhysicsTorquePredictor>(vehicle, sgv.resistance);
  throw InvalidInput("energy_predictor", "'mlp'", "physics (the MLP predictor is not built in yet)");
}

}  // namespace edwa
