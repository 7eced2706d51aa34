#include "energy_dwa_local_planner/energy/power_model.hpp"

#include <cmath>

#include "energy_dwa_local_planner/common/invalid_input.hpp"

namespace edwa {

PowerModelKind parsePowerModelKind(const std::string& text, const std::string& field) {
  if (text == "paper") return PowerModelKind::kPaper;
  if (text == "dc_motor") return PowerModelKind::kDcMotor;
  throw InvalidInput(field, "'" + text + "'", "'paper' or 'dc_motor'");
}

const char* toString(PowerModelKind kind) {
  return kind == PowerModelKind::kPaper ? "paper" : "dc_motor";
}

void MotorParams::validate(const std::string& prefix) const {
  requirePositive(torque_limit_nm, prefix + ".torque_limit_nm");
  requirePositive(torque_constant_nm_per_a, prefix + ".torque_constant_nm_per_a");
  requireNonNegative(winding_resistance_ohm, prefix + ".winding_resistance_ohm");
  requireNonNegative(idle_power_w, prefix + ".idle_power_w");
  requireInRange(regen_efficiency, 0.0, 1.0, prefix + ".regen_efficiency");
  requirePositive(paper_voltage_v, prefix + ".paper_voltage_v");
}

PowerModel::PowerModel(PowerModelKind kind, const MotorParams& motor) : kind_(kind), motor_(motor) {
  motor_.validate();
}

MotorPowerParts PowerModel::motorPowerParts(double torque_nm, double wheel_speed_rps) const {
  MotorPowerParts p;
  if (kind_ == PowerModelKind::kPaper) return p;
  const double current = currentA(torque_nm);
  p.shaft_w = torque_nm * wheel_speed_rps;
  p.copper_w = motor_.winding_resistance_ohm * current * current;
  p.idle_w = motor_.idle_power_w;
  return p;
}

double PowerModel::motorPowerW(double torque_nm, double wheel_speed_rps) const {
  if (kind_ == PowerModelKind::kPaper) return motor_.paper_voltage_v * std::abs(currentA(torque_nm));  // eqs 10-11
  const double power = motorPowerParts(torque_nm, wheel_speed_rps).rawW();  // τ φ̇ + R i² + P_idle
  return power >= 0.0 ? power : motor_.regen_efficiency * power;
}

}  // namespace edwa
