// MlpTorquePredictor: the paper's model 2 as the energy critic's torque predictor (DESIGN.md §6,
// §8). Loads an `edwa_mlp` model file of task `torque` whose inputs are drawn from
//   v (m/s), omega (rad/s), v_dot (m/s²), omega_dot (rad/s²), r_x (m), r_y (m), m (kg)
// (the extended set, models/model2_extended.json, or the paper's v, omega, r_x, r_y) and whose
// outputs include tau_r and tau_l (N·m). r_x, r_y and m are those of the vehicle plus its loads,
// as the datasets record them; setLoad() writes them into every column once.
//
// predict() evaluates the whole batch in one MlpEvaluator pass (in chunks of max_batch points
// for larger batches), allocates nothing and never throws. A point the evaluator flags invalid
// (a non-finite input or output) gets the physics predictor's torques instead; predict() returns
// how many did, and fallbacksTotal() counts them since construction.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "energy_dwa_local_planner/learning/mlp_evaluator.hpp"
#include "energy_dwa_local_planner/learning/mlp_model.hpp"
#include "energy_dwa_local_planner/planning/torque_predictor.hpp"

namespace edwa {

class MlpTorquePredictor final : public TorquePredictor {
 public:
  static constexpr int kDefaultMaxBatch = 4096;  // points per evaluator pass (800 candidates × 4)

  // Throws InvalidInput naming the file and field when the model is not a usable model 2 (task,
  // an input it cannot provide, missing tau_r / tau_l), or when the file is corrupt.
  MlpTorquePredictor(const MlpModel& model, const VehicleSpec& vehicle, const ResistanceParams& resistance,
                     int max_batch = kDefaultMaxBatch);
  MlpTorquePredictor(const std::string& model_path, const VehicleSpec& vehicle, const ResistanceParams& resistance,
                     int max_batch = kDefaultMaxBatch);

  const char* name() const override { return "mlp"; }
  void setLoad(const InertialParams& loaded) override;
  int predict(int n, const MotionPoints& in, float* tau_right, float* tau_left) override;

  const std::string& modelOrigin() const { return origin_; }
  std::uint64_t fallbacksTotal() const { return fallbacks_total_; }

  // The features the predictor can fill, in this order.
  static const std::array<const char*, 7>& providedInputs();

 private:
  enum Source { kV, kW, kVDot, kWDot, kRx, kRy, kMass };
  std::string origin_;
  MlpEvaluator evaluator_;
  PhysicsTorquePredictor fallback_;
  std::array<int, 7> row_;  // model input row of each Source, or -1 when the model does not use it
  int out_right_ = -1, out_left_ = -1;
  std::uint64_t fallbacks_total_ = 0;
};

}  // namespace edwa
