// TrajectoryReplay: what a planner candidate really costs (issue 17, item 3). A candidate of one
// planning cycle (Rollouts, index b) is driven in the simulator — its v/ω profile (each ramping
// from the cycle's start velocity to its sample, then held) as the velocity controller's
// reference, over the candidate's horizon up to its end_step — and the battery energy the
// simulator meters over that window is the measurement. Beside it, CandidateEnergy gives the
// energy the planner's EnergyCritic predicts for the same candidates, through the critic itself
// (its quadrature, torque predictor and power model; nothing re-written here).
//
// The simulator cannot be copied (it owns ODE's world), so each replay builds a fresh one with the
// same vehicle, load set, parameters and sensor noise, on flat open ground (the candidates replayed
// are admissible ones, clear of walls: walls change no energy), and brings it to the cycle's start
// velocity with a settle phase: from rest the start velocity is commanded (the reference ramps at
// the controller's limits) and held for `settle_hold_s`, so the controller has converged when the
// candidate starts. What differs from the mission: the controller's adaptive state (it adapted
// over the settle instead of over the mission), the start's transient (the mission's start velocity
// is what the planner commanded, the settle's is that velocity tracked for a while), and the
// ground under the wheels (flat everywhere here as there).
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "energy_dwa_local_planner/dynamics/body_motion.hpp"
#include "energy_dwa_local_planner/dynamics/box_load.hpp"
#include "energy_dwa_local_planner/planning/energy_critic.hpp"
#include "energy_dwa_local_planner/planning/planner_params.hpp"
#include "energy_dwa_local_planner/planning/rollouts.hpp"
#include "energy_dwa_local_planner/sgv_config.hpp"
#include "energy_dwa_local_planner/sim/sim_params.hpp"

namespace edwa {

// One candidate's velocity profile, as Rollouts holds it: u(t) = u0 + a·min(t, T) for v and ω.
struct VelocityProfile {
  double v0 = 0.0, w0 = 0.0;            // m/s, rad/s at t = 0
  double v_accel = 0.0, w_accel = 0.0;  // m/s², rad/s² during each ramp
  double ramp_v_s = 0.0, ramp_w_s = 0.0;
  double duration_s = 0.0;              // up to the candidate's end (end_step × dt)
  static VelocityProfile fromRollout(const Rollouts& r, int b);
  BodyVelocity at(double t_s) const;
};

struct ReplayOptions {
  double settle_hold_s = 1.0;  // s the start velocity is held after its ramp, before the candidate
  std::uint64_t seed = 1;      // the simulator's (sensor noise)
};

struct ReplayResult {
  double energy_j = 0.0;         // battery energy over the candidate's window (both motors, idle included)
  double duration_s = 0.0;       // the window, whole 1 ms steps
  BodyVelocity start_velocity;   // ground truth when the candidate starts (after the settle)
  BodyVelocity end_velocity;     // ground truth at its end
  double v_rms_error_mps = 0.0;  // ground truth against the profile over the window
  double w_rms_error_rps = 0.0;
};

class TrajectoryReplay {
 public:
  // `sim` as the mission's (noise, controller, physics); the lidar is switched off (nothing to see).
  TrajectoryReplay(const SgvConfig& sgv, const SimParams& sim, const VehicleSpec& vehicle);
  // Throws InvalidInput for a load set the vehicle cannot take, SimulationDiverged if ODE does.
  ReplayResult replay(const std::vector<BoxLoad>& loads, const VelocityProfile& profile, const ReplayOptions& options) const;

 private:
  SgvConfig sgv_;
  SimParams sim_;
  VehicleSpec vehicle_;
};

// The EnergyCritic's E for every candidate of a cycle (J, before normalisation: eq. 9's energy of
// the rollout up to its end), with the predictor given and the load set.
class CandidateEnergy {
 public:
  CandidateEnergy(const PlannerParams& params, const SgvConfig& sgv, const VehicleSpec& vehicle,
                  std::unique_ptr<TorquePredictor> predictor);
  void setLoad(const InertialParams& loaded) { critic_.setLoad(loaded); }
  const char* predictorName() const { return critic_.predictor().name(); }
  // Scores `r` with the critic; the result holds until the next call.
  const Eigen::ArrayXf& energiesJ(const Rollouts& r);

 private:
  static PlannerParams scoringParams(PlannerParams p);
  EnergyCritic critic_;
  Eigen::ArrayXf cost_;
};

}  // namespace edwa
