#include "energy_dwa_local_planner/learning/derivative_filter.hpp"

#include <algorithm>
#include <cstdio>

#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/common/polynomial_fit.hpp"

namespace edwa {

IntervalDerivative::IntervalDerivative(int half_window, int degree, double dt_s)
    : half_window_(half_window), degree_(degree), dt_s_(dt_s) {
  if (half_window < 1 || half_window > 50)
    throw InvalidInput("derivative.half_window", std::to_string(half_window), "an integer in [1, 50]");
  if (degree < 1 || 2 * half_window < degree + 1)
    throw InvalidInput("derivative.degree", std::to_string(degree),
                       "an integer in [1, " + std::to_string(2 * half_window - 1) + "] (2h samples fit at most degree 2h−1)");
  requirePositive(dt_s, "derivative.dt_s");
  for (int p = 0; p + 1 < 2 * half_window; ++p) weights_.push_back(weights(2 * half_window, p + 0.5, degree, dt_s));
}

std::vector<double> IntervalDerivative::weights(int length, double position, int degree, double dt_s) {
  // The slope of the least-squares polynomial at `position`: the fit's c_1.
  const Eigen::MatrixXd pinv = polynomialFitOperator(length, position, degree);
  std::vector<double> w(static_cast<std::size_t>(length));
  for (int j = 0; j < length; ++j) w[static_cast<std::size_t>(j)] = pinv(1, j) / dt_s;
  return w;
}

void IntervalDerivative::apply(const double* v, std::size_t n, double* out) const {
  if (n < 2) return;
  const std::size_t length = static_cast<std::size_t>(2 * half_window_);
  if (n < length) {  // a very short episode: one window over all of it
    for (std::size_t k = 0; k + 1 < n; ++k) {
      const std::vector<double> w = weights(static_cast<int>(n), k + 0.5, degree_, dt_s_);
      double acc = 0.0;
      for (std::size_t j = 0; j < n; ++j) acc += w[j] * v[j];
      out[k] = acc;
    }
    return;
  }
  const std::size_t h = static_cast<std::size_t>(half_window_);
  for (std::size_t k = 0; k + 1 < n; ++k) {
    // Window start k − h + 1, shifted to lie inside [0, n − length].
    const std::size_t start = k + 1 < h ? 0 : std::min(k + 1 - h, n - length);
    const std::vector<double>& w = weights_[k - start];
    double acc = 0.0;
    for (std::size_t j = 0; j < length; ++j) acc += w[j] * v[start + j];
    out[k] = acc;
  }
}

std::vector<double> IntervalDerivative::apply(const std::vector<double>& v) const {
  std::vector<double> out(v.size() > 1 ? v.size() - 1 : 0);
  apply(v.data(), v.size(), out.data());
  return out;
}

std::string IntervalDerivative::description() const {
  char buf[600];
  std::snprintf(buf, sizeof(buf),
                "Savitzky-Golay derivative at the control interval's midpoint: a degree-%d polynomial fitted by "
                "least squares to the %d velocities v[k-%d] ... v[k+%d] (sampled every %.4g s), differentiated at "
                "t_k + dt/2, the middle of the interval over which torque k is held; at episode ends the window "
                "keeps its length and shifts inward. Applied to the noisy velocities for v_dot/omega_dot and to "
                "the clean ones for v_dot_true/omega_dot_true.",
                degree_, 2 * half_window_, half_window_ - 1, half_window_, dt_s_);
  return buf;
}

}  // namespace edwa
