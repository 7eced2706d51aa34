// LoadEstimator: the interface both estimation methods implement (paper §V-B; DESIGN.md §7).
// Samples arrive at the controller rate from the first motion after a load change; the estimator
// says when it has seen enough, and estimates. No allocation per sample.
#pragma once

#include "energy_dwa_local_planner/dynamics/body_motion.hpp"
#include "energy_dwa_local_planner/estimation/load_estimate.hpp"

namespace edwa {

// One synchronised measurement: body velocity (odometry) at t and wheel torques (joint efforts)
// held over the sample period ending at t.
struct MotionSample {
  double t_s = 0.0;
  BodyVelocity velocity;
  WheelPair torque_nm;
};

class LoadEstimator {
 public:
  virtual ~LoadEstimator() = default;
  virtual void reset() = 0;
  // Samples must be equally spaced at the configured period (the caller resamples or rejects).
  virtual void add(const MotionSample& sample) = 0;
  // Enough excitation to stop collecting.
  virtual bool converged() const = 0;
  virtual LoadEstimate estimate() const = 0;
  virtual int samples() const = 0;
  virtual const char* method() const = 0;
};

}  // namespace edwa
