// SimParams: everything config/sim.yaml sets for the ODE simulator (physics, controller, sensors).
#pragma once

#include <cstdint>
#include <string>

#include "energy_dwa_local_planner/common/noise_type.hpp"
#include "energy_dwa_local_planner/sim/lidar.hpp"
#include "energy_dwa_local_planner/sim/velocity_controller.hpp"

namespace edwa {

struct PhysicsParams {
  double step_s = 0.001;                     // fixed ODE step (1 kHz)
  // ODE's solver: "step" (dWorldStep, the exact LCP solver; the default) or "quickstep"
  // (dWorldQuickStep, iterative, with solver_iterations). QuickStep's rolling-friction rows can
  // inject energy: a braked wheel spun up against its torque (a 3.9 rad/s jump in 20 ms) once in
  // a warehouse run; dWorldStep never did, and for these few bodies it is no slower.
  std::string solver = "step";
  int solver_iterations = 20;                // dWorldQuickStep iterations
  double contact_stiffness_n_per_m = 2.0e5;  // per contact, equal for every support (see support_loads.hpp)
  double contact_damping_n_s_per_m = 2.0e3;
  double wheel_friction_mu = 0.8;            // polyurethane on concrete
  double obstacle_friction_mu = 0.4;
  double wheel_mass_kg = 1.0;                // part of the vehicle's mass, not added to it
  double wheel_width_m = 0.05;
  double caster_radius_m = 0.04;
  double wall_height_m = 1.0;                // height of the map's occupied cells as boxes
  void validate(const std::string& prefix = "physics") const;
};

struct ControlParams {
  std::string type = "asmc";            // asmc | pi
  double rate_hz = 50.0;                // the paper's 20 ms controller period
  double command_timeout_s = 0.5;       // older commands bring the vehicle to a controlled stop
  double accel_limit_mps2 = 1.0;        // reference shaping of the commanded (v, ω)
  double angular_accel_limit_rps2 = 2.0;
  // The base's speed limits, as a motor driver's: a command beyond them is refused (ignored and
  // counted like a non-finite one; the previous command holds until command_timeout_s).
  double max_speed_mps = 2.0;
  double max_turn_rate_rps = 4.0;
  AsmcGains asmc;
  PiGains pi;
  void validate(const std::string& prefix = "controller") const;
};

struct SensorParams {
  NoiseType noise = NoiseType::kNone;   // noise types of DESIGN.md §6 on encoders and torques
  double reference_wheel_speed_std_rps = 3.0;  // the signal std the noise fractions scale
  double reference_torque_std_nm = 2.0;
  int encoder_ticks_per_rev = 0;        // 0: ideal angle; else quantised positions
  void validate(const std::string& prefix = "sensors") const;
};

struct SimParams {
  PhysicsParams physics;
  ControlParams control;
  SensorParams sensors;
  LidarParams lidar;
  std::uint64_t seed = 1;
};

// Reads config/sim.yaml (or another file of that form); InvalidInput names file, field and value.
SimParams loadSimParams(const std::string& path);
std::string defaultSimConfigPath();

}  // namespace edwa
