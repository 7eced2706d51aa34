// SavitzkyGolay: the identifier's filter. smooth() is the Savitzky–Golay least-squares polynomial
// smoother over 2k+1 equally spaced samples; derivative() is that same smoother applied to
// central differences, i.e. smooth(ẋ) to O(dt² x⃛). Using the one kernel for both keeps the
// filtered regression consistent: filtered τ = m·filtered v̇ + …, where differentiating the fitted
// polynomial instead (the textbook SG derivative) is off by O((k·dt)² x⃛) and biased the mass by
// ~0.7 % on a smooth start. Windows hold 2k+3 samples (one more each side for the differences),
// evaluated at the centre: the output lags the newest sample by k+1 samples. No allocation.
#pragma once

#include <Eigen/Core>

namespace edwa {

class SavitzkyGolay {
 public:
  // half_window k >= 1, polynomial order in [1, 2k], sample period dt > 0. Throws InvalidInput.
  SavitzkyGolay(int half_window, int order, double dt_s);
  int halfWindow() const { return k_; }
  // Variance gain of smooth() on white noise, Σ s². Filtered samples are correlated over the
  // window; 1/Σ s² is by how much that inflates the variance of a least-squares fit on them.
  double noiseGain() const { return smooth_.squaredNorm(); }
  int windowSize() const { return 2 * k_ + 3; }
  // `window` holds windowSize() consecutive samples, oldest first.
  double smooth(const double* window) const { return smooth_.dot(Eigen::Map<const Eigen::VectorXd>(window, windowSize())); }
  double derivative(const double* window) const {
    return derivative_.dot(Eigen::Map<const Eigen::VectorXd>(window, windowSize()));
  }

 private:
  int k_;
  Eigen::VectorXd smooth_, derivative_;
};

}  // namespace edwa
