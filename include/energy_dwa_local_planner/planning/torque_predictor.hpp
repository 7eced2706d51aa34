// TorquePredictor: wheel torques for a batch of motion points (v, ω, v̇, ω̇) of the SGV with its
// current load: the energy critic's model. Two implementations:
//  - PhysicsTorquePredictor: the kinetic model's inverse dynamics (eq. 6 + losses), exact for
//    the model, with the load's m, CoM and I_G;
//  - MlpTorquePredictor: the paper's model 2 (an MLP from the learning part) — see
//    mlp_torque_predictor.hpp — falling back to physics for any point it flags invalid.
// predict() never throws and never allocates; setLoad() may (the load changes at stations).
#pragma once

#include <memory>

#include "energy_dwa_local_planner/dynamics/inertial_params.hpp"
#include "energy_dwa_local_planner/dynamics/kinetic_model.hpp"
#include "energy_dwa_local_planner/dynamics/resistance.hpp"
#include "energy_dwa_local_planner/dynamics/vehicle_spec.hpp"

namespace edwa {

struct MotionPoints {  // n points, structure of arrays
  const float* v;
  const float* w;
  const float* v_dot;
  const float* w_dot;
};

class TorquePredictor {
 public:
  virtual ~TorquePredictor() = default;
  virtual const char* name() const = 0;
  virtual void setLoad(const InertialParams& loaded) = 0;
  // Torques for n points; returns how many points fell back to the physics model.
  virtual int predict(int n, const MotionPoints& in, float* tau_right, float* tau_left) = 0;
};

class PhysicsTorquePredictor final : public TorquePredictor {
 public:
  PhysicsTorquePredictor(const VehicleSpec& vehicle, const ResistanceParams& resistance);
  const char* name() const override { return "physics"; }
  void setLoad(const InertialParams& loaded) override;
  int predict(int n, const MotionPoints& in, float* tau_right, float* tau_left) override;
  const KineticModel& model() const { return *model_; }

 private:
  VehicleSpec vehicle_;
  ResistanceParams resistance_;
  std::unique_ptr<KineticModel> model_;
};

}  // namespace edwa
