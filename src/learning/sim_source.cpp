#include "energy_dwa_local_planner/learning/sim_source.hpp"

#include <algorithm>
#include <cmath>

#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/dynamics/kinematics.hpp"
#include "energy_dwa_local_planner/sim/sgv_simulator.hpp"

namespace edwa {

SimSource::SimSource(const SgvConfig& sgv, SimParams sim, const VehicleSpec& vehicle, double settle_s,
                     double slip_threshold_mps)
    : rate_hz_(sim.control.rate_hz), settle_s_(settle_s), slip_threshold_mps_(slip_threshold_mps),
      controller_(sim.control.type) {
  requireNonNegative(settle_s, "settle_s");
  requirePositive(slip_threshold_mps, "slip_threshold_mps");
  sim.lidar.enabled = false;
  sim.sensors.noise = NoiseType::kNone;
  sim.sensors.encoder_ticks_per_rev = 0;
  steps_per_tick_ = std::max(1, static_cast<int>(std::lround(1.0 / (sim.control.rate_hz * sim.physics.step_s))));
  sim_ = std::make_unique<SgvSimulator>(sgv, sim, vehicle, nullptr, std::vector<Obstacle>{});
}

SimSource::~SimSource() = default;

EpisodeTrace SimSource::run(const SampledLoad& load, const std::vector<BodyVelocity>& commands) {
  SgvSimulator& sim = *sim_;
  sim.setLoads({});
  sim.reset(Pose2D{});  // at rest; the controller's nominal model is now the unloaded vehicle
  sim.setLoads(load.boxes);
  const int settle_ticks = static_cast<int>(std::lround(settle_s_ * rate_hz_));
  for (int k = 0; k < settle_ticks * steps_per_tick_; ++k) {
    if (k % steps_per_tick_ == 0) sim.commandVelocity({0.0, 0.0});
    sim.step();
  }
  EpisodeTrace trace;
  trace.load = load;
  for (auto* column : {&trace.t_s, &trace.v_mps, &trace.omega_rps, &trace.tau_r_nm, &trace.tau_l_nm})
    column->reserve(commands.size());
  const double dt = 1.0 / rate_hz_;
  const DriveGeometry& drive = sim.vehicle().drive;
  for (std::size_t k = 0; k < commands.size(); ++k) {
    sim.commandVelocity(commands[k]);
    sim.step();  // the controller tick happens in this step: it reads the encoders, sets the torques
    const BodyVelocity measured = bodyVelocity(sim.wheels().velocity_rps, drive);  // eqs 12-13
    const BodyVelocity truth = sim.groundTruth().velocity;
    const double slip = std::max(std::abs(measured.v_mps - truth.v_mps),
                                 drive.half_track_m * std::abs(measured.omega_rps - truth.omega_rps));
    if (slip > slip_threshold_mps_) {
      trace.slip_time_s = k * dt;
      break;
    }
    const WheelPair tau = sim.appliedTorque();
    trace.t_s.push_back(k * dt);
    trace.v_mps.push_back(measured.v_mps);
    trace.omega_rps.push_back(measured.omega_rps);
    trace.tau_r_nm.push_back(tau.right);
    trace.tau_l_nm.push_back(tau.left);
    for (int s = 1; s < steps_per_tick_; ++s) sim.step();
  }
  return trace;
}

std::string SimSource::description() const {
  return "ODE simulator (SgvSimulator, config/sim.yaml) on flat ground, lidar off, noise-free sensors; " +
         controller_ + " velocity controller at " + std::to_string(static_cast<int>(std::lround(rate_hz_))) +
         " Hz started from the unloaded vehicle; each episode starts at rest after " +
         std::to_string(settle_s_).substr(0, 4) +
         " s of settling with the load; v, omega are the encoder readouts (wheel speeds, eqs 12-13) at each "
         "controller tick, tau the applied motor torques held until the next tick; an episode ends at the first "
         "tick where a wheel slips (encoder velocity departs from the chassis ground truth by more than " +
         std::to_string(slip_threshold_mps_).substr(0, 5) + " m/s)";
}

}  // namespace edwa
