#include "energy_dwa_local_planner/sim/sim_params.hpp"

#include <cmath>
#include <cstdlib>

#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/common/yaml_reader.hpp"

#ifndef EDWA_SOURCE_DIR
#define EDWA_SOURCE_DIR "."
#endif

namespace edwa {

void PhysicsParams::validate(const std::string& p) const {
  requireInRange(step_s, 1e-5, 0.01, p + ".step_s");
  if (solver != "step" && solver != "quickstep") throw InvalidInput(p + ".solver", "'" + solver + "'", "step or quickstep");
  if (solver_iterations < 1 || solver_iterations > 1000)
    throw InvalidInput(p + ".solver_iterations", std::to_string(solver_iterations), "1..1000");
  requirePositive(contact_stiffness_n_per_m, p + ".contact_stiffness_n_per_m");
  requireNonNegative(contact_damping_n_s_per_m, p + ".contact_damping_n_s_per_m");
  requireNonNegative(wheel_friction_mu, p + ".wheel_friction_mu");
  requireNonNegative(obstacle_friction_mu, p + ".obstacle_friction_mu");
  requirePositive(wheel_mass_kg, p + ".wheel_mass_kg");
  requirePositive(wheel_width_m, p + ".wheel_width_m");
  requirePositive(caster_radius_m, p + ".caster_radius_m");
  requirePositive(wall_height_m, p + ".wall_height_m");
}

void ControlParams::validate(const std::string& p) const {
  if (type != "asmc" && type != "pi") throw InvalidInput(p + ".type", "'" + type + "'", "asmc or pi");
  requireInRange(rate_hz, 1.0, 1000.0, p + ".rate_hz");
  requirePositive(command_timeout_s, p + ".command_timeout_s");
  requirePositive(accel_limit_mps2, p + ".accel_limit_mps2");
  requirePositive(angular_accel_limit_rps2, p + ".angular_accel_limit_rps2");
  requireInRange(max_speed_mps, 0.01, 100.0, p + ".max_speed_mps");
  requireInRange(max_turn_rate_rps, 0.01, 100.0, p + ".max_turn_rate_rps");
  asmc.validate(p + ".asmc");
  pi.validate(p + ".pi");
}

void SensorParams::validate(const std::string& p) const {
  requirePositive(reference_wheel_speed_std_rps, p + ".reference_wheel_speed_std_rps");
  requirePositive(reference_torque_std_nm, p + ".reference_torque_std_nm");
  if (encoder_ticks_per_rev < 0) throw InvalidInput(p + ".encoder_ticks_per_rev", std::to_string(encoder_ticks_per_rev), ">= 0");
}

SimParams loadSimParams(const std::string& path) {
  const YamlReader root = YamlReader::fromFile(path);
  root.allowOnly({"physics", "controller", "sensors", "lidar", "seed"});
  SimParams s;
  const YamlReader ph = root.child("physics");
  ph.allowOnly({"step_s", "solver", "solver_iterations", "contact_stiffness_n_per_m", "contact_damping_n_s_per_m",
                "wheel_friction_mu", "obstacle_friction_mu", "wheel_mass_kg", "wheel_width_m", "caster_radius_m",
                "wall_height_m"});
  PhysicsParams& p = s.physics;
  p.step_s = ph.number("step_s", p.step_s);
  p.solver = ph.text("solver", p.solver);
  p.solver_iterations = ph.integer("solver_iterations", p.solver_iterations);
  p.contact_stiffness_n_per_m = ph.number("contact_stiffness_n_per_m", p.contact_stiffness_n_per_m);
  p.contact_damping_n_s_per_m = ph.number("contact_damping_n_s_per_m", p.contact_damping_n_s_per_m);
  p.wheel_friction_mu = ph.number("wheel_friction_mu", p.wheel_friction_mu);
  p.obstacle_friction_mu = ph.number("obstacle_friction_mu", p.obstacle_friction_mu);
  p.wheel_mass_kg = ph.number("wheel_mass_kg", p.wheel_mass_kg);
  p.wheel_width_m = ph.number("wheel_width_m", p.wheel_width_m);
  p.caster_radius_m = ph.number("caster_radius_m", p.caster_radius_m);
  p.wall_height_m = ph.number("wall_height_m", p.wall_height_m);
  p.validate(path + ": physics");

  const YamlReader c = root.child("controller");
  c.allowOnly({"type", "rate_hz", "command_timeout_s", "accel_limit_mps2", "angular_accel_limit_rps2", "max_speed_mps",
               "max_turn_rate_rps", "asmc", "pi"});
  ControlParams& cp = s.control;
  cp.type = c.text("type", cp.type);
  cp.rate_hz = c.number("rate_hz", cp.rate_hz);
  cp.command_timeout_s = c.number("command_timeout_s", cp.command_timeout_s);
  cp.accel_limit_mps2 = c.number("accel_limit_mps2", cp.accel_limit_mps2);
  cp.angular_accel_limit_rps2 = c.number("angular_accel_limit_rps2", cp.angular_accel_limit_rps2);
  cp.max_speed_mps = c.number("max_speed_mps", cp.max_speed_mps);
  cp.max_turn_rate_rps = c.number("max_turn_rate_rps", cp.max_turn_rate_rps);
  if (c.has("asmc")) {
    const YamlReader a = c.child("asmc");
    a.allowOnly({"lambda_v", "lambda_w", "k_v", "k_w", "eta_v", "eta_w", "boundary_v", "boundary_w", "gamma_mass",
                 "gamma_moment", "gamma_inertia", "gamma_friction", "traction_mu"});
    AsmcGains& g = cp.asmc;
    g.lambda_v = a.number("lambda_v", g.lambda_v);
    g.lambda_w = a.number("lambda_w", g.lambda_w);
    g.k_v = a.number("k_v", g.k_v);
    g.k_w = a.number("k_w", g.k_w);
    g.eta_v = a.number("eta_v", g.eta_v);
    g.eta_w = a.number("eta_w", g.eta_w);
    g.boundary_v = a.number("boundary_v", g.boundary_v);
    g.boundary_w = a.number("boundary_w", g.boundary_w);
    g.gamma_mass = a.number("gamma_mass", g.gamma_mass);
    g.gamma_moment = a.number("gamma_moment", g.gamma_moment);
    g.gamma_inertia = a.number("gamma_inertia", g.gamma_inertia);
    g.gamma_friction = a.number("gamma_friction", g.gamma_friction);
    g.traction_mu = a.number("traction_mu", g.traction_mu);
  }
  if (c.has("pi")) {
    const YamlReader q = c.child("pi");
    q.allowOnly({"kp_nm_s_per_rad", "ki_nm_per_rad"});
    cp.pi.kp_nm_s_per_rad = q.number("kp_nm_s_per_rad", cp.pi.kp_nm_s_per_rad);
    cp.pi.ki_nm_per_rad = q.number("ki_nm_per_rad", cp.pi.ki_nm_per_rad);
  }
  cp.validate(path + ": controller");

  const YamlReader se = root.child("sensors");
  se.allowOnly({"noise", "reference_wheel_speed_std_rps", "reference_torque_std_nm", "encoder_ticks_per_rev"});
  s.sensors.noise = parseNoiseType(se.text("noise", "none"), se.where("noise"));
  s.sensors.reference_wheel_speed_std_rps = se.number("reference_wheel_speed_std_rps", s.sensors.reference_wheel_speed_std_rps);
  s.sensors.reference_torque_std_nm = se.number("reference_torque_std_nm", s.sensors.reference_torque_std_nm);
  s.sensors.encoder_ticks_per_rev = se.integer("encoder_ticks_per_rev", 0);
  s.sensors.validate(path + ": sensors");

  const YamlReader l = root.child("lidar");
  l.allowOnly({"enabled", "x_m", "y_m", "z_m", "yaw_rad", "fov_deg", "rays", "range_min_m", "range_max_m", "rate_hz",
               "noise_std_m"});
  LidarParams& lp = s.lidar;
  lp.enabled = l.flag("enabled", lp.enabled);
  lp.x_m = l.number("x_m", lp.x_m);
  lp.y_m = l.number("y_m", lp.y_m);
  lp.z_m = l.number("z_m", lp.z_m);
  lp.yaw_rad = l.number("yaw_rad", lp.yaw_rad);
  lp.fov_rad = l.number("fov_deg", lp.fov_rad * 180.0 / M_PI) * M_PI / 180.0;
  lp.rays = l.integer("rays", lp.rays);
  lp.range_min_m = l.number("range_min_m", lp.range_min_m);
  lp.range_max_m = l.number("range_max_m", lp.range_max_m);
  lp.rate_hz = l.number("rate_hz", lp.rate_hz);
  lp.noise_std_m = l.number("noise_std_m", lp.noise_std_m);
  lp.validate(path + ": lidar");

  const double seed = root.number("seed", 1.0);
  if (seed < 0 || seed != std::floor(seed)) throw InvalidInput(root.where("seed"), formatNumber(seed), "a whole number >= 0");
  s.seed = static_cast<std::uint64_t>(seed);
  return s;
}

std::string defaultSimConfigPath() {
  const char* dir = std::getenv("EDWA_CONFIG_DIR");
  return std::string(dir && *dir ? dir : EDWA_SOURCE_DIR "/config") + "/sim.yaml";
}

}  // namespace edwa
