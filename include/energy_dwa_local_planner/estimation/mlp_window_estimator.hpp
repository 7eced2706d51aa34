// MlpWindowEstimator (`mlp_window`): model 1 on a fixed window of samples (issue 17, item 2).
// Where MlpLoadEstimator (`mlp`) evaluates the paper's per-sample model 1 on every sample and
// averages, this evaluates one windowed model (an `edwa_mlp` version 2 file of task com, default
// models/model1_window.json) once, on the first `window.samples` samples of motion: its inputs are
// per-bin means of v, omega, v_dot, omega_dot, tau_r and tau_l over the window (MotionWindow), its
// outputs r_x, r_y (m) and, if the model has it, the total mass m (kg).
//
// The model was trained (scripts/make_window_model.py) on ODE-simulator runs of the standard start
// manoeuvre (estimation/start_manoeuvre.hpp) with random loads, so it is only valid for that
// motion: it is meant for the start-of-mission estimate, where the SGV drives that manoeuvre.
// converged() once the window is full; before, estimate() has outcome kTooLittleData. Spread: the
// model's residual std on held-out episodes (the model file's window.residual_std). Quality kWeak
// (a learned model has no identifiability measure). I_G is the unloaded vehicle's scaled by the
// mass ratio. No allocation per sample; the model is evaluated once, on the sample that fills the
// window.
#pragma once

#include <string>
#include <vector>

#include "energy_dwa_local_planner/dynamics/vehicle_spec.hpp"
#include "energy_dwa_local_planner/estimation/load_estimator.hpp"
#include "energy_dwa_local_planner/estimation/motion_window.hpp"
#include "energy_dwa_local_planner/learning/mlp_evaluator.hpp"
#include "energy_dwa_local_planner/learning/mlp_model.hpp"

namespace edwa {

struct MlpWindowParams {
  std::string model_path;          // '' = defaultModelPath("model1_window.json")
  double sample_period_s = 0.02;   // must equal the model's window.period_s
  double turning_threshold_rps = 0.1;
  int min_turning_samples = 25;    // for com_x_identified (r_x needs turning)
  // The model knows the manoeuvre from standstill only: a window whose first sample is faster than
  // this (an estimate started after the motion had begun) gives no estimate rather than a wrong one.
  double max_start_speed_mps = 0.1;
  void validate(const std::string& prefix = "mlp_window") const;
};

class MlpWindowEstimator final : public LoadEstimator {
 public:
  // Throws InvalidInput for a bad parameter or an unusable model (not windowed, not task com, an
  // input other than the six window signals, no r_x or r_y output, a period other than
  // sample_period_s, a corrupt file).
  MlpWindowEstimator(const MlpWindowParams& params, const VehicleSpec& vehicle);
  MlpWindowEstimator(const MlpWindowParams& params, const VehicleSpec& vehicle, const MlpModel& model);
  void reset() override;
  void add(const MotionSample& sample) override;
  bool converged() const override { return evaluated_ || missed_start_; }
  LoadEstimate estimate() const override;
  int samples() const override { return window_.count(); }
  const char* method() const override { return "mlp_window"; }
  const std::string& modelOrigin() const { return origin_; }
  double windowSeconds() const { return window_.spec().samples * params_.sample_period_s; }

 private:
  void evaluate();

  MlpWindowParams params_;
  VehicleSpec vehicle_;
  std::string origin_;
  MotionWindow window_;
  MlpEvaluator evaluator_;
  std::vector<int> signal_, bin_;  // per model input
  int out_x_ = -1, out_y_ = -1, out_m_ = -1;
  Eigen::VectorXf residual_std_;
  bool evaluated_ = false, valid_ = false;
  bool missed_start_ = false;  // the first sample was faster than max_start_speed_mps
  double start_speed_ = 0.0;   // |v| of the first sample
  double rx_ = 0, ry_ = 0, m_ = 0;
  int seen_ = 0;
  double first_t_ = 0, last_t_ = 0;
};

}  // namespace edwa
