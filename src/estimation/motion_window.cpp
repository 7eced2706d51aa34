#include "energy_dwa_local_planner/estimation/motion_window.hpp"

#include <cmath>
#include <cstring>

#include "energy_dwa_local_planner/common/invalid_input.hpp"

namespace edwa {

namespace {
constexpr const char* kNames[MotionWindow::kSignals] = {"v", "omega", "v_dot", "omega_dot", "tau_r", "tau_l"};

const MlpWindowSpec& checkedSpec(const MlpWindowSpec& spec) {
  if (spec.samples <= 0 || spec.bins <= 0 || spec.usable() < spec.bins || spec.usable() % spec.bins != 0)
    throw InvalidInput("window", std::to_string(spec.samples) + " samples in " + std::to_string(spec.bins) + " bins",
                       "a windowed model's window (samples > 2 (derivative_half_window + 1), bins dividing the rest)");
  return spec;
}
}  // namespace

const char* MotionWindow::signalName(int signal) { return signal >= 0 && signal < kSignals ? kNames[signal] : ""; }

int MotionWindow::signalIndex(const std::string& name) {
  for (int s = 0; s < kSignals; ++s)
    if (name == kNames[s]) return s;
  return -1;
}

MotionWindow::MotionWindow(const MlpWindowSpec& spec)
    : spec_(checkedSpec(spec)), filter_(spec.derivative_half_window, spec.derivative_order, spec.period_s) {
  raw_.resize(4, spec_.samples);
  binned_.resize(kSignals, spec_.bins);
  reset();
}

void MotionWindow::reset() {
  count_ = 0;
  raw_.setZero();
  binned_.setZero();
}

bool MotionWindow::add(const MotionSample& s) {
  if (full()) return true;
  raw_.col(count_) << s.velocity.v_mps, s.velocity.omega_rps, s.torque_nm.right, s.torque_nm.left;
  if (++count_ == spec_.samples) computeBins();
  return full();
}

int MotionWindow::turning(double threshold_rps) const {
  int n = 0;
  for (int i = 0; i < count_; ++i) n += std::abs(raw_(1, i)) > threshold_rps;
  return n;
}

void MotionWindow::computeBins() {
  // Sample i (first..first+usable-1) has the filter window i-k-1 .. i+k+1, its centre at i.
  const int first = spec_.firstUsable(), size = spec_.binSize(), half = filter_.windowSize() / 2;
  binned_.setZero();
  for (int b = 0; b < spec_.bins; ++b) {
    for (int j = 0; j < size; ++j) {
      const int i = first + b * size + j;
      // raw_ is column-major 4 × n: one signal's samples are 4 apart, not contiguous; copy them.
      double window[2][2 * 50 + 3];
      for (int c = 0; c < 2; ++c)
        for (int w = 0; w < filter_.windowSize(); ++w) window[c][w] = raw_(c, i - half + w);
      binned_(kV, b) += raw_(0, i);
      binned_(kOmega, b) += raw_(1, i);
      binned_(kVDot, b) += filter_.derivative(window[0]);
      binned_(kOmegaDot, b) += filter_.derivative(window[1]);
      binned_(kTauR, b) += raw_(2, i);
      binned_(kTauL, b) += raw_(3, i);
    }
  }
  binned_ /= size;
}

}  // namespace edwa
