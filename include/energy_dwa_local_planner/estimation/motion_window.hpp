// MotionWindow: the fixed window of samples a windowed model 1 (`mlp_window`) sees, and its
// inputs (models/README.md, format version 2). It keeps the first `samples` samples it is given
// (the estimation session starts it at the first moving sample), derives v_dot and omega_dot with
// the estimator's Savitzky–Golay filter (savitzky_golay.hpp, as MlpLoadEstimator does), and once
// full averages each signal over `bins` equal bins of the samples where the filter has its whole
// window. The dataset tool (make_window_dataset) and the estimator both use this class, so the
// training inputs are made exactly as the estimator's. Allocates only in the constructor.
#pragma once

#include <string>

#include <Eigen/Core>

#include "energy_dwa_local_planner/estimation/load_estimator.hpp"
#include "energy_dwa_local_planner/estimation/savitzky_golay.hpp"
#include "energy_dwa_local_planner/learning/mlp_model.hpp"

namespace edwa {

class MotionWindow {
 public:
  enum Signal { kV, kOmega, kVDot, kOmegaDot, kTauR, kTauL, kSignals };
  // Catalogue name of a signal ("v", "omega", "v_dot", "omega_dot", "tau_r", "tau_l").
  static const char* signalName(int signal);
  // Signal of a catalogue name, or -1.
  static int signalIndex(const std::string& name);

  // `spec` from a windowed model (MlpModel::window()); InvalidInput if it is not one.
  explicit MotionWindow(const MlpWindowSpec& spec);
  void reset();
  // Appends a sample until the window is full (later samples are ignored); true once full.
  bool add(const MotionSample& sample);
  bool full() const { return count_ == spec_.samples; }
  int count() const { return count_; }
  // Samples that turned faster than `threshold_rps` (|omega|), among those kept.
  int turning(double threshold_rps) const;
  // Signals × bins, the per-bin means (valid once full()).
  const Eigen::MatrixXd& binned() const { return binned_; }
  const MlpWindowSpec& spec() const { return spec_; }

 private:
  void computeBins();

  MlpWindowSpec spec_;
  SavitzkyGolay filter_;
  Eigen::Matrix<double, 4, Eigen::Dynamic> raw_;  // v, omega, tau_r, tau_l per sample
  Eigen::MatrixXd binned_;
  int count_ = 0;
};

}  // namespace edwa
