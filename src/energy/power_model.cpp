#include "energy_dwa_local_planner/energy/power_model.hpp"

#include <cmath>

#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/dynamics/physical_ranges.hpp"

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
  using namespace physical_range;
  const auto positive = [&](double v, double hi, const char* field, const char* unit) {
    if (!(v > 0.0 && v <= hi))
      throw InvalidInput(prefix + field, formatNumber(v), "a finite value in (0, " + formatNumber(hi) + "] " + unit);
  };
  positive(torque_limit_nm, kMaxTorqueNm, ".torque_limit_nm", "N m");
  positive(torque_constant_nm_per_a, kMaxTorqueConstantNmPerA, ".torque_constant_nm_per_a", "N m/A");
  requireInRange(winding_resistance_ohm, 0.0, kMaxWindingResistanceOhm, prefix + ".winding_resistance_ohm");
  requireInRange(idle_power_w, 0.0, kMaxPowerW, prefix + ".idle_power_w");
  requireInRange(regen_efficiency, 0.0, 1.0, prefix + ".regen_efficiency");
  positive(paper_voltage_v, kMaxVoltageV, ".paper_voltage_v", "V");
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
