#include "energy_dwa_local_planner/learning/model_source.hpp"

#include <algorithm>
#include <cmath>

#include "energy_dwa_local_planner/dynamics/kinetic_model.hpp"
#include "energy_dwa_local_planner/dynamics/rk4_integrator.hpp"
#include "energy_dwa_local_planner/dynamics/support_loads.hpp"
#include "energy_dwa_local_planner/learning/reference_shaper.hpp"
#include "energy_dwa_local_planner/sim/velocity_controller.hpp"

namespace edwa {

ModelSource::ModelSource(const SgvConfig& sgv, const SimParams& sim, const VehicleSpec& vehicle)
    : sgv_(sgv), control_(sim.control), physics_step_s_(sim.physics.step_s), vehicle_(vehicle) {
  control_.validate();
  sim.physics.validate();
  vehicle_.validate();
}

EpisodeTrace ModelSource::run(const SampledLoad& load, const std::vector<BodyVelocity>& commands) {
  const InertialParams& inertial = load.loaded.inertial;
  const KineticModel model(inertial, vehicle_.drive, Resistance::fromStaticLoads(sgv_.resistance, vehicle_, inertial));
  AsmcGains gains = control_.asmc;
  gains.torque_limit_nm = sgv_.motor.torque_limit_nm;
  AdaptiveSlidingModeController controller(gains, vehicle_.own, vehicle_.drive,
                                           sgv_.resistance.wheel_speed_smoothing_rps,
                                           sgv_.resistance.gravity_mps2 * supportLoadMap(vehicle_).topRows<2>());
  controller.setWheelLoad(inertial);  // the same traction control as the simulator's drive
  ReferenceShaper shaper{control_.accel_limit_mps2, control_.angular_accel_limit_rps2, {}, {}};
  const double dt = 1.0 / control_.rate_hz;
  const int substeps = std::max(1, static_cast<int>(std::lround(dt / physics_step_s_)));
  const double h = dt / substeps;
  const double limit = sgv_.motor.torque_limit_nm;

  EpisodeTrace trace;
  trace.load = load;
  for (auto* column : {&trace.t_s, &trace.v_mps, &trace.omega_rps, &trace.tau_r_nm, &trace.tau_l_nm})
    column->reserve(commands.size());
  VehicleState state;
  for (std::size_t k = 0; k < commands.size(); ++k) {
    // Controller tick: read (v, ω), shape the reference, choose the torques for this interval.
    const BodyVelocity measured = state.velocity();
    shaper.step(commands[k], dt);
    WheelPair tau = controller.torque(measured, shaper.reference, shaper.rate, dt);
    tau = {std::clamp(tau.right, -limit, limit), std::clamp(tau.left, -limit, limit)};
    trace.t_s.push_back(k * dt);
    trace.v_mps.push_back(measured.v_mps);
    trace.omega_rps.push_back(measured.omega_rps);
    trace.tau_r_nm.push_back(tau.right);
    trace.tau_l_nm.push_back(tau.left);
    for (int s = 0; s < substeps; ++s) state = rk4Step(model, state, tau, h);  // eq. 6, zero-order hold
  }
  return trace;
}

std::string ModelSource::description() const {
  return "eq. 6 with rolling resistance (static load split) and drivetrain friction (KineticModel, "
         "config/sgv.yaml), RK4 at " + std::to_string(static_cast<int>(std::lround(1.0 / physics_step_s_))) +
         " Hz; adaptive sliding-mode controller at " + std::to_string(static_cast<int>(std::lround(control_.rate_hz))) +
         " Hz (config/sim.yaml gains) seeded with the unloaded vehicle, reference shaped at " +
         std::to_string(control_.accel_limit_mps2).substr(0, 4) + " m/s^2 and " +
         std::to_string(control_.angular_accel_limit_rps2).substr(0, 4) + " rad/s^2, torques saturated at +-" +
         std::to_string(sgv_.motor.torque_limit_nm).substr(0, 4) + " N*m; v, omega are the model state at each tick";
}

}  // namespace edwa
