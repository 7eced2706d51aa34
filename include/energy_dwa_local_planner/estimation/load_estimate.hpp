// LoadEstimate: what an estimator says about the loaded SGV (the core twin of msg/LoadEstimate).
#pragma once

#include <string>

#include <Eigen/Core>

#include "energy_dwa_local_planner/dynamics/inertial_params.hpp"

namespace edwa {

enum class EstimateQuality { kGood = 0, kWeak = 1, kBad = 2 };
const char* toString(EstimateQuality q);
// Whether the estimator had anything to say: kTooLittleData carries no estimate (its inertial
// values are the nominal SGV's and its quality kBad); hosts drop it instead of publishing it.
enum class EstimateOutcome { kEstimated, kTooLittleData };

struct LoadEstimate {
  InertialParams inertial;            // m, CoM (x, y), I_G
  Eigen::Matrix4d covariance = Eigen::Matrix4d::Zero();  // of (m, r_x, r_y, I_G)
  std::string method;                 // least_squares | mlp
  int samples = 0;
  double window_s = 0.0;              // motion time used
  double condition_number = 0.0;      // excitation of the inertial regressor (column-scaled)
  bool com_x_identified = false;      // r_x needs turning while moving
  EstimateQuality quality = EstimateQuality::kBad;
  EstimateOutcome outcome = EstimateOutcome::kEstimated;
  std::string status;

  double massStd() const { return std::sqrt(covariance(0, 0)); }
  double comXStd() const { return std::sqrt(covariance(1, 1)); }
  double comYStd() const { return std::sqrt(covariance(2, 2)); }
};

}  // namespace edwa
