// MlpLoadEstimator: the paper's estimator (§V-B, DESIGN.md §7): model 1, an MLP that maps one
// sample of motion and wheel torques to the CoM (r_x, r_y) of the loaded SGV, evaluated on every
// moving sample of the window and averaged.
//
// The model (an `edwa_mlp` file of task `com`, default models/model1_paper.json) may use the
// inputs v (m/s), omega (rad/s), tau_r, tau_l (N·m) — the paper's set — and v_dot (m/s²),
// omega_dot (rad/s²), from a Savitzky–Golay filter of v and ω, and m (kg), the known total mass
// (vehicle plus loads) — the extended set. Model 1 does not estimate the mass: the estimate's mass
// is `known_mass_kg` when given, else the unloaded vehicle's (and the status and quality say so);
// I_G is the unloaded vehicle's scaled by the mass ratio (not estimated either).
// Spread: the covariance holds the per-sample spread of the predictions (not a confidence of the
// mean: the model's own bias, model1_*.metrics.json, is larger). Quality is never better than
// kWeak (no identifiability measure, mass not estimated); kBad until min_samples valid samples.
// r_x counts as identified once min_turning_samples samples turned faster than
// turning_threshold_rps (without turning, r_x barely affects the torques).
// No allocation per sample; a sample the model flags invalid (non-finite) is skipped and counted.
#pragma once

#include <array>
#include <string>

#include <Eigen/Core>

#include "energy_dwa_local_planner/dynamics/vehicle_spec.hpp"
#include "energy_dwa_local_planner/estimation/load_estimator.hpp"
#include "energy_dwa_local_planner/estimation/savitzky_golay.hpp"
#include "energy_dwa_local_planner/learning/mlp_evaluator.hpp"
#include "energy_dwa_local_planner/learning/mlp_model.hpp"

namespace edwa {

struct MlpEstimatorParams {
  std::string model_path;             // '' = defaultModelPath("model1_paper.json")
  double sample_period_s = 0.02;      // 50 Hz, the controller rate
  double known_mass_kg = 0.0;         // total mass if known (required by models with input m); 0 = unknown
  int derivative_half_window = 4;     // Savitzky–Golay for v_dot, omega_dot (extended models)
  int derivative_order = 2;
  double min_speed_mps = 0.05;        // slower samples are skipped (at rest torques say little)
  int min_samples = 50;               // valid samples before converged() (1 s at 50 Hz)
  double turning_threshold_rps = 0.1;
  int min_turning_samples = 25;
  void validate(const std::string& prefix = "mlp") const;
};

class MlpLoadEstimator final : public LoadEstimator {
 public:
  // `vehicle` is the unloaded SGV. Throws InvalidInput for a bad parameter or an unusable model
  // (not task com, an input it cannot provide, outputs without r_x and r_y, input m without
  // known_mass_kg, a corrupt file).
  MlpLoadEstimator(const MlpEstimatorParams& params, const VehicleSpec& vehicle);
  MlpLoadEstimator(const MlpEstimatorParams& params, const VehicleSpec& vehicle, const MlpModel& model);
  void reset() override;
  void add(const MotionSample& sample) override;
  bool converged() const override;
  LoadEstimate estimate() const override;
  int samples() const override { return used_; }
  const char* method() const override { return "mlp"; }
  int invalidSamples() const { return invalid_; }
  const std::string& modelOrigin() const { return origin_; }

 private:
  enum Source { kV, kW, kVDot, kWDot, kTauR, kTauL, kMass, kSources };
  void evaluate(double v, double w, double v_dot, double w_dot, double tau_r, double tau_l);

  MlpEstimatorParams params_;
  VehicleSpec vehicle_;
  std::string origin_;
  MlpEvaluator evaluator_;
  SavitzkyGolay filter_;
  std::array<int, kSources> row_{};
  int out_x_ = -1, out_y_ = -1;
  bool needs_derivatives_ = false;
  // Ring of the last windowSize() samples (for the derivatives, evaluated at the window's centre).
  Eigen::Matrix<double, 4, Eigen::Dynamic> ring_;  // v, ω, τ_r, τ_l
  Eigen::VectorXd window_;
  int filled_ = 0, head_ = 0;
  int used_ = 0, invalid_ = 0, turning_ = 0, seen_ = 0;
  double sum_x_ = 0, sum_y_ = 0, sum_xx_ = 0, sum_yy_ = 0;
  double first_t_ = 0, last_t_ = 0;
};

}  // namespace edwa
