// SimSource: the `sim` dataset source, the ODE simulator (SgvSimulator) on flat open ground (no
// map), lidar off, its sensors noise-free (the dataset's noise is added afterwards). Per episode
// the vehicle is reset at rest with no load — so its velocity controller starts from the unloaded
// vehicle's parameters — then given the load set and left to settle for `settle_s` before the
// recording starts. A command is sent at every controller tick.
//
// Recorded v, ω are the encoder readouts (wheel speeds through eqs 12-13), what the robot's
// controller and the estimator see; they differ from the chassis ground truth by wheel slip and
// contact compliance. Torques are the applied (saturated) motor torques of each interval.
//
// Wheel slip: the drive wheels carry about a third of the weight (four casters share the rest),
// so μ·N·r is close to the 20 N·m torque limit; under hard acceleration while turning a wheel can
// break loose, and the 50 Hz controller, fed by the spinning wheel's encoder, then locks into a
// ±20 N·m oscillation at 25 Hz. Such samples say nothing about the vehicle's dynamics. A tick at
// which the encoder velocity departs from the chassis ground truth by more than
// `slip_threshold_mps` (max of |Δv| and b·|Δω|; it stays below 0.002 m/s while the wheels grip)
// ends the episode there; the samples before it are kept.
#pragma once

#include <memory>

#include "energy_dwa_local_planner/learning/episode_source.hpp"
#include "energy_dwa_local_planner/sgv_config.hpp"
#include "energy_dwa_local_planner/sim/sim_params.hpp"

namespace edwa {

class SgvSimulator;

class SimSource final : public EpisodeSource {
 public:
  SimSource(const SgvConfig& sgv, SimParams sim, const VehicleSpec& vehicle, double settle_s = 0.5,
            double slip_threshold_mps = 0.02);
  ~SimSource() override;
  EpisodeTrace run(const SampledLoad& load, const std::vector<BodyVelocity>& commands) override;
  const char* name() const override { return "sim"; }
  std::string description() const override;
  double rateHz() const override { return rate_hz_; }

 private:
  std::unique_ptr<SgvSimulator> sim_;
  double rate_hz_;
  int steps_per_tick_;
  double settle_s_;
  double slip_threshold_mps_;
  std::string controller_;
};

}  // namespace edwa
