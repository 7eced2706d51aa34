// EpisodeSource: drives one load set through one reference profile and records it at the
// controller rate (DESIGN.md §6, paper Fig. 6). Two sources share this interface:
//   model_source.hpp  eq. 6 with resistance (KineticModel), RK4 at 1 kHz, the adaptive
//                     sliding-mode controller at 50 Hz: what the paper trained on;
//   sim_source.hpp    the ODE simulator (SgvSimulator): contacts, wheel inertia, compliance.
// Both record clean signals; measurement noise is added to the whole dataset afterwards
// (dataset_builder.hpp), so one run can be written under every noise type.
#pragma once

#include <string>
#include <vector>

#include "energy_dwa_local_planner/dynamics/body_motion.hpp"
#include "energy_dwa_local_planner/learning/load_sampler.hpp"

namespace edwa {

// One episode at the controller rate: ticks k = 0 … n. At tick k the controller read (v_k, ω_k)
// and chose torque k, held over [t_k, t_k+1). The last tick only closes the last interval.
struct EpisodeTrace {
  int id = 0;
  SampledLoad load;
  std::vector<double> t_s;
  std::vector<double> v_mps;
  std::vector<double> omega_rps;
  std::vector<double> tau_r_nm;  // applied (saturated) motor torque of interval k
  std::vector<double> tau_l_nm;
  // Time of the tick at which a wheel was found slipping (the trace ends before it), or −1.
  double slip_time_s = -1.0;
  std::size_t ticks() const { return t_s.size(); }
};

class EpisodeSource {
 public:
  virtual ~EpisodeSource() = default;
  // `commands` holds one (v, ω) command per controller tick; the trace has commands.size() ticks.
  virtual EpisodeTrace run(const SampledLoad& load, const std::vector<BodyVelocity>& commands) = 0;
  virtual const char* name() const = 0;
  virtual std::string description() const = 0;
  virtual double rateHz() const = 0;
};

}  // namespace edwa
