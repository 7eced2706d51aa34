// ModelSource: the `model` dataset source. The loaded SGV is eq. 6 plus rolling resistance and
// drivetrain friction (KineticModel with Resistance::fromStaticLoads), integrated by RK4 at the
// physics step (1 kHz); the adaptive sliding-mode controller of the simulator runs at the
// controller rate (50 Hz) on the measured (v, ω), starting from the unloaded vehicle's parameters
// as it does in the simulator after a load change; the commands are shaped at the acceleration
// limits; torques saturate at the motor limit.
#pragma once

#include "energy_dwa_local_planner/learning/episode_source.hpp"
#include "energy_dwa_local_planner/sgv_config.hpp"
#include "energy_dwa_local_planner/sim/sim_params.hpp"

namespace edwa {

class ModelSource final : public EpisodeSource {
 public:
  ModelSource(const SgvConfig& sgv, const SimParams& sim, const VehicleSpec& vehicle);
  EpisodeTrace run(const SampledLoad& load, const std::vector<BodyVelocity>& commands) override;
  const char* name() const override { return "model"; }
  std::string description() const override;
  double rateHz() const override { return control_.rate_hz; }

 private:
  SgvConfig sgv_;
  ControlParams control_;
  double physics_step_s_;
  VehicleSpec vehicle_;
};

}  // namespace edwa
