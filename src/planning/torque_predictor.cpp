#include "energy_dwa_local_planner/planning/torque_predictor.hpp"

namespace edwa {

PhysicsTorquePredictor::PhysicsTorquePredictor(const VehicleSpec& vehicle, const ResistanceParams& resistance)
    : vehicle_(vehicle), resistance_(resistance) {
  setLoad(vehicle_.own);
}

void PhysicsTorquePredictor::setLoad(const InertialParams& loaded) {
  model_ = std::make_unique<KineticModel>(loaded, vehicle_.drive, Resistance::fromStaticLoads(resistance_, vehicle_, loaded));
}

int PhysicsTorquePredictor::predict(int n, const MotionPoints& in, float* tau_right, float* tau_left) {
  for (int i = 0; i < n; ++i) {
    const WheelPair tau = model_->inverse({in.v[i], in.w[i]}, {in.v_dot[i], in.w_dot[i]});
    tau_right[i] = static_cast<float>(tau.right);
    tau_left[i] = static_cast<float>(tau.left);
  }
  return 0;
}

}  // namespace edwa
