// LeastSquaresEstimator: the physics-based identifier of DESIGN.md §4.2 that the paper dismissed.
//
// Eq. 6 plus the losses is linear in θ = [m, m r_x, m r_y, I_P] and the per-wheel drivetrain
// friction θ_f = [c_v,r, c_c,r, c_v,l, c_c,l]:
//     (1/r)[1 1; b −b] τ = (Y(u, u̇) + [Y_rr(u), 0]) θ + Y_f(u) θ_f        (regressor.hpp)
// with the rolling-resistance columns Y_rr from the configured rolling coefficients and the
// support-load split. We use it in impulse form, integrated over a sliding window [t − T, t]:
//     ∫ B τ dt = (Y(Δu) + ∫Y_v(u) dt + [∫Y_rr dt, 0]) θ + ∫Y_f dt · θ_f
// where u̇ enters only as Δu = u(t) − u(t − T) and everything else is a trapezoid integral of
// measured samples. Nothing is differentiated: velocity noise enters as σ√2 on Δu instead of
// being amplified by a derivative filter (a Savitzky–Golay v̇ biased the mass by 3-5 % at noise
// type 1 through errors-in-variables; this form, by < 0.5 %), and every term, linear or not, is
// treated by the same integral, so filtering cannot bias it either.
// Recursive least squares with a weak prior on the unloaded vehicle (the solution exists from
// the first window, and an unexcited r_x stays at its prior with a prior-sized variance, which is
// how we know it was not identified). Physical bounds (m > 0, CoM on the deck, I_G > 0) are
// applied to the result, and say so.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "energy_dwa_local_planner/dynamics/resistance.hpp"
#include "energy_dwa_local_planner/dynamics/vehicle_spec.hpp"
#include "energy_dwa_local_planner/estimation/load_estimator.hpp"

namespace edwa {

struct LeastSquaresParams {
  double sample_period_s = 0.02;    // 50 Hz, the controller rate
  double window_s = 0.8;            // T of the impulse form; longer: less noise, fewer windows
  double force_noise_std_n = 3.0;   // σ of each generalised-force row (N): torque noise / r
  bool rolling_model = true;        // use the configured rolling coefficients (else Coulomb absorbs them)
  // Windows where a wheel turns slower than this are skipped: there the sign of the friction is
  // undefined (stiction) and noise flips it.
  double min_wheel_speed_rps = 0.3;
  // Prior (1σ) around the unloaded vehicle: loose enough to let the data speak.
  double prior_mass_std_kg = 150.0;
  double prior_com_std_m = 0.3;
  double prior_inertia_std_kgm2 = 30.0;
  // Drivetrain friction is characterised (config/sgv.yaml) and drifts slowly: a prior of ± its
  // own size keeps it from trading off against the load through the rolling terms.
  double prior_viscous_std_nm_s_per_rad = 0.05;
  double prior_coulomb_std_nm = 0.3;
  // Converged when all of these hold (1σ).
  double target_mass_rel_std = 0.01;
  double target_com_std_m = 0.005;
  // What the rigid-body model leaves out (the wheels' spin inertia, dynamic load transfer in turns)
  // biases the estimate by about this much on the ODE simulator (estimator_bench); it is added in
  // quadrature to the reported spread so that the reported σ is honest, not just the noise's.
  double model_com_std_m = 0.008;
  double model_mass_rel_std = 0.006;
  // r_x counts as identified once its posterior σ is below this share of its prior σ.
  double identified_std_ratio = 0.1;
  void validate(const std::string& prefix = "least_squares") const;
};

class LeastSquaresEstimator final : public LoadEstimator {
 public:
  // `vehicle` is the unloaded SGV (prior, geometry, deck bounds); `resistance` the coefficients.
  LeastSquaresEstimator(const LeastSquaresParams& params, const VehicleSpec& vehicle, const ResistanceParams& resistance);
  void reset() override;
  void add(const MotionSample& sample) override;
  bool converged() const override;
  LoadEstimate estimate() const override;
  int samples() const override { return used_; }
  const char* method() const override { return "least_squares"; }

  // θ (8) and its covariance, for tests and diagnostics.
  const Eigen::Matrix<double, 8, 1>& theta() const { return theta_; }
  const Eigen::Matrix<double, 8, 8>& thetaCovariance() const { return p_; }

 private:
  void update(const Eigen::Matrix<double, 8, 1>& phi, double y);
  // Of (m, r_x, r_y, I_G); `scaled`: by the residuals (the reported spread) or for R as assumed.
  Eigen::Matrix4d physicalCovariance(bool scaled = true) const;

  LeastSquaresParams params_;
  VehicleSpec vehicle_;
  ResistanceParams resistance_;
  int window_samples_;  // samples per window (T / period + 1)
  Eigen::MatrixXd support_map_;
  Eigen::Matrix<double, 8, 1> theta0_, theta_;
  Eigen::Matrix<double, 8, 8> p0_, p_;
  Eigen::Matrix4d info_;  // Σ φφᵀ of the inertial columns (column-scaled), for the condition number
  std::vector<MotionSample> ring_;  // the last window_samples_ samples
  int count_ = 0;                   // samples received
  int used_ = 0;                    // windows that entered the RLS
  double first_t_ = 0.0, last_t_ = 0.0;
  double nis_sum_ = 0.0;  // Σ e²/s over the RLS rows
  int rows_ = 0;
};

}  // namespace edwa
