// IntervalDerivative: accelerations from sampled velocities, as a robot has to get them
// (DESIGN.md §6: accelerations are never noised directly, they come from the noisy velocities).
//
// Sample k's motor torque is held over the control interval [t_k, t_k+1) (zero-order hold, 50 Hz),
// so the acceleration that torque produces is the one around the interval's midpoint
// t_k + dt/2. The filter is a Savitzky-Golay derivative: a degree-d polynomial fitted by least
// squares to the 2h velocities v_{k−h+1} … v_{k+h}, differentiated at t_k + dt/2. h = 1 is the
// plain difference (v_{k+1} − v_k)/dt; larger h trades lag-free noise suppression (σ shrinks as
// h^−1.5) for smoothing of fast changes. Near the ends of an episode the window keeps its length
// and shifts inward (the same polynomial fit, evaluated off-centre). Clean accelerations come from
// the same filter on the clean velocities, so both columns mean the same thing.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace edwa {

class IntervalDerivative {
 public:
  // half_window h ≥ 1, degree d ≥ 1 with 2h ≥ d + 1, dt_s > 0; InvalidInput otherwise.
  IntervalDerivative(int half_window, int degree, double dt_s);

  // out[k] = derivative at t_k + dt/2, k = 0 … n−2, from v[0 … n−1] (n ≥ 2 samples).
  void apply(const double* v, std::size_t n, double* out) const;
  std::vector<double> apply(const std::vector<double>& v) const;

  int halfWindow() const { return half_window_; }
  int degree() const { return degree_; }
  double dt() const { return dt_s_; }
  // The definition in words, for dataset metadata.
  std::string description() const;
  // Weights w_j (already divided by dt) of the window sample j for an evaluation at `position`
  // (in samples from the window's first sample) of a window of `length` samples.
  static std::vector<double> weights(int length, double position, int degree, double dt_s);

 private:
  int half_window_;
  int degree_;
  double dt_s_;
  // weights_[p]: full-length window evaluated at position p + 0.5, p = 0 … 2h−2.
  std::vector<std::vector<double>> weights_;
};

}  // namespace edwa
