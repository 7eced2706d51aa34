#include "energy_dwa_local_planner/estimation/estimation_session.hpp"

#include <cmath>

#include "energy_dwa_local_planner/common/invalid_input.hpp"

namespace edwa {

void SessionParams::validate(const std::string& p) const {
  requirePositive(motion_threshold_mps, p + ".motion_threshold_mps");
  requireNonNegative(min_motion_s, p + ".min_motion_s");
  if (!(timeout_s > min_motion_s)) throw InvalidInput(p + ".timeout_s", formatNumber(timeout_s), "> min_motion_s");
}

EstimationSession::EstimationSession(const SessionParams& params, std::unique_ptr<LoadEstimator> estimator)
    : params_(params), estimator_(std::move(estimator)) {
  params_.validate();
  if (!estimator_) throw InvalidInput("estimator", "null", "an estimator");
}

void EstimationSession::start() {
  estimator_->reset();
  state_ = State::kWaitingForMotion;
  result_ = LoadEstimate{};
}

bool EstimationSession::add(const MotionSample& sample) {
  if (state_ == State::kIdle || state_ == State::kDone) return false;
  if (state_ == State::kWaitingForMotion) {
    if (std::abs(sample.velocity.v_mps) < params_.motion_threshold_mps) return false;
    state_ = State::kCollecting;
    motion_start_t_ = sample.t_s;
  }
  last_t_ = sample.t_s;
  estimator_->add(sample);
  const double moving = sample.t_s - motion_start_t_;
  if ((moving >= params_.min_motion_s && estimator_->converged()) || moving >= params_.timeout_s) {
    result_ = estimator_->estimate();
    state_ = State::kDone;
    return true;
  }
  return false;
}

const char* toString(EstimationSession::State s) {
  switch (s) {
    case EstimationSession::State::kIdle: return "idle";
    case EstimationSession::State::kWaitingForMotion: return "waiting for motion";
    case EstimationSession::State::kCollecting: return "collecting";
    case EstimationSession::State::kDone: return "done";
  }
  return "?";
}

}  // namespace edwa
