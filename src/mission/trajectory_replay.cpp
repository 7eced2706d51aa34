#include "energy_dwa_local_planner/mission/trajectory_replay.hpp"

#include <algorithm>
#include <cmath>

#include "energy_dwa_local_planner/sim/sgv_simulator.hpp"

namespace edwa {

VelocityProfile VelocityProfile::fromRollout(const Rollouts& r, int b) {
  VelocityProfile p;
  p.v0 = r.v0, p.w0 = r.w0;
  p.v_accel = r.v_accel[b], p.w_accel = r.w_accel[b];
  p.ramp_v_s = r.ramp_v_s[b], p.ramp_w_s = r.ramp_w_s[b];
  p.duration_s = r.end_step[b] * static_cast<double>(r.dt);
  return p;
}

BodyVelocity VelocityProfile::at(double t_s) const {
  const double t = std::max(0.0, t_s);
  return {v0 + v_accel * std::min(t, ramp_v_s), w0 + w_accel * std::min(t, ramp_w_s)};
}

TrajectoryReplay::TrajectoryReplay(const SgvConfig& sgv, const SimParams& sim, const VehicleSpec& vehicle)
    : sgv_(sgv), sim_(sim), vehicle_(vehicle) {
  sim_.lidar.enabled = false;
}

ReplayResult TrajectoryReplay::replay(const std::vector<BoxLoad>& loads, const VelocityProfile& profile,
                                      const ReplayOptions& options) const {
  SimParams sp = sim_;
  sp.seed = options.seed;
  SgvSimulator sim(sgv_, sp, vehicle_, nullptr, {});
  sim.reset(Pose2D{});
  sim.setLoads(loads);
  const double h = sp.physics.step_s, tick = 1.0 / sp.control.rate_hz;
  // Settle: the start velocity commanded from rest; its ramp at the controller's limits, then the
  // hold. Whole controller periods, so the candidate starts on a controller tick as a planning
  // cycle's command does.
  const double ramp = std::max(std::abs(profile.v0) / sp.control.accel_limit_mps2,
                               std::abs(profile.w0) / sp.control.angular_accel_limit_rps2);
  const long settle_steps = std::lround(std::ceil((ramp + options.settle_hold_s) / tick) * tick / h);
  const BodyVelocity start{profile.v0, profile.w0};
  for (long k = 0; k < settle_steps; ++k) {
    sim.commandVelocity(start);
    sim.step();
  }
  ReplayResult out;
  out.start_velocity = sim.groundTruth().velocity;
  const double e0 = sim.power().total_energy_j, t0 = sim.time();
  const long steps = std::lround(profile.duration_s / h);
  double sv = 0.0, sw = 0.0;
  for (long k = 0; k < steps; ++k) {
    // The reference a controller tick at the end of this step takes: the profile there (the
    // reference follows at the controller's limits, which the planner's ramps respect).
    sim.commandVelocity(profile.at(sim.time() + h - t0));
    sim.step();
    const BodyVelocity g = sim.groundTruth().velocity, want = profile.at(sim.time() - t0);
    sv += (g.v_mps - want.v_mps) * (g.v_mps - want.v_mps);
    sw += (g.omega_rps - want.omega_rps) * (g.omega_rps - want.omega_rps);
  }
  out.energy_j = sim.power().total_energy_j - e0;
  out.duration_s = sim.time() - t0;
  out.end_velocity = sim.groundTruth().velocity;
  if (steps > 0) out.v_rms_error_mps = std::sqrt(sv / steps), out.w_rms_error_rps = std::sqrt(sw / steps);
  return out;
}

PlannerParams CandidateEnergy::scoringParams(PlannerParams p) {
  // The critic's E does not depend on δ or on the normalisation; δ > 0 makes it score, and
  // per_horizon needs no goal grid.
  p.energy_scale = 1.0;
  p.energy_normalization = EnergyNormalization::kPerHorizon;
  return p;
}

CandidateEnergy::CandidateEnergy(const PlannerParams& params, const SgvConfig& sgv, const VehicleSpec& vehicle,
                                 std::unique_ptr<TorquePredictor> predictor)
    : critic_(scoringParams(params), PowerModel(sgv.power_model, sgv.motor), vehicle.drive, std::move(predictor),
              vehicle.own, scoringParams(params).energy_scale) {}

const Eigen::ArrayXf& CandidateEnergy::energiesJ(const Rollouts& r) {
  cost_.setZero(r.batch);
  critic_.prepare(PlanningContext{});
  critic_.score(r, cost_);
  return critic_.lastTerm();
}

}  // namespace edwa
