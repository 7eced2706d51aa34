#include "energy_dwa_local_planner/estimation/savitzky_golay.hpp"

#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/common/polynomial_fit.hpp"

namespace edwa {

SavitzkyGolay::SavitzkyGolay(int half_window, int order, double dt_s) : k_(half_window) {
  if (half_window < 1) throw InvalidInput("savitzky_golay.half_window", std::to_string(half_window), ">= 1");
  if (order < 1 || order > 2 * half_window)
    throw InvalidInput("savitzky_golay.order", std::to_string(order), "1.." + std::to_string(2 * half_window));
  requirePositive(dt_s, "savitzky_golay.dt_s");
  // Fit p(t) = Σ c_j t^j to 2k+1 samples (t in samples, 0 at the centre): c = (VᵀV)⁻¹Vᵀ y; the
  // value at the centre, c_0, gives the smoothing kernel s. Padded by one zero at each end; the
  // derivative kernel is s applied to central differences: d_j = (s_{j−1} − s_{j+1}) / (2 dt).
  const int n = 2 * k_ + 1;
  const Eigen::MatrixXd pinv = polynomialFitOperator(n, k_, order);
  smooth_ = Eigen::VectorXd::Zero(n + 2);
  smooth_.segment(1, n) = pinv.row(0).transpose();
  derivative_ = Eigen::VectorXd::Zero(n + 2);
  for (int j = 0; j < n + 2; ++j)
    derivative_[j] = ((j >= 1 ? smooth_[j - 1] : 0.0) - (j + 1 < n + 2 ? smooth_[j + 1] : 0.0)) / (2.0 * dt_s);
}

}  // namespace edwa
