// The least-squares polynomial fit over equally spaced samples that both Savitzky–Golay filters
// are made of (the estimator's SavitzkyGolay, the dataset's IntervalDerivative): one home for it.
#pragma once

#include <algorithm>

#include <Eigen/Dense>

namespace edwa {

// The operator that maps `length` samples, sample j at x_j = j − position (in samples), to the
// coefficients c_0 … c_d of the least-squares fit c_0 + c_1 x + … + c_d x^d, d = min(degree,
// length − 1): row q holds the weights of c_q, i.e. of the fit's q-th derivative at `position`
// divided by q! (per sample^q).
inline Eigen::MatrixXd polynomialFitOperator(int length, double position, int degree) {
  const int d = std::min(degree, length - 1);
  Eigen::MatrixXd a(length, d + 1);
  for (int j = 0; j < length; ++j) {
    const double x = j - position;
    double power = 1.0;
    for (int q = 0; q <= d; ++q, power *= x) a(j, q) = power;
  }
  return (a.transpose() * a).ldlt().solve(a.transpose());
}

}  // namespace edwa
