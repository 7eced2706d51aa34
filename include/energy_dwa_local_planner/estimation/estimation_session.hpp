// EstimationSession: when to estimate (paper §V-B). After a load change (or at start-up) it waits
// for motion, feeds the estimator from the first moving sample, and finishes when the estimator
// has converged (and at least `min_motion_s` of motion was seen) or after `timeout_s` of motion.
// The estimate is then held until the next load change.
#pragma once

#include <memory>

#include "energy_dwa_local_planner/estimation/load_estimator.hpp"

namespace edwa {

struct SessionParams {
  double motion_threshold_mps = 0.05;  // |v| above which the SGV counts as moving
  double min_motion_s = 1.0;           // never finish earlier than this
  double timeout_s = 6.0;              // finish with what there is after this much motion
  void validate(const std::string& prefix = "session") const;
};

class EstimationSession {
 public:
  enum class State { kIdle, kWaitingForMotion, kCollecting, kDone };

  EstimationSession(const SessionParams& params, std::unique_ptr<LoadEstimator> estimator);
  // A load change (or start-up): forget everything and wait for motion.
  void start();
  // Returns true exactly when this sample finished the estimate (see result()).
  bool add(const MotionSample& sample);
  State state() const { return state_; }
  const LoadEstimate& result() const { return result_; }
  double motionTime() const { return state_ == State::kCollecting || state_ == State::kDone ? last_t_ - motion_start_t_ : 0.0; }
  const LoadEstimator& estimator() const { return *estimator_; }

 private:
  SessionParams params_;
  std::unique_ptr<LoadEstimator> estimator_;
  State state_ = State::kIdle;
  double motion_start_t_ = 0.0, last_t_ = 0.0;
  LoadEstimate result_;
};

const char* toString(EstimationSession::State s);

}  // namespace edwa
