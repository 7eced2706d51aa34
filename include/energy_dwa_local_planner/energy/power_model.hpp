// Electrical power of the wheel motors (DESIGN.md §4.3).
//
//  paper     (eqs 10-12): i = τ/K, P = V_M |i|: the drive draws current in proportion to torque
//            from a bus at V_M, whichever way the wheel turns.
//  dc_motor  (default): i = τ/K_t (K_t at the wheel, gearbox included),
//            P = τ φ̇ + R i² + P_idle: mechanical power, copper loss and the drive's idle draw.
//            When P < 0 (braking) the battery gets back η_regen |P|; η_regen = 0 clips it to 0.
#pragma once

#include <string>

#include "energy_dwa_local_planner/dynamics/body_motion.hpp"

namespace edwa {

enum class PowerModelKind { kPaper, kDcMotor };

// "paper" or "dc_motor"; throws InvalidInput naming `field` for anything else.
PowerModelKind parsePowerModelKind(const std::string& text, const std::string& field);
const char* toString(PowerModelKind kind);

struct MotorParams {
  double torque_limit_nm = 20.0;            // per wheel (the paper's ±20 N·m)
  double torque_constant_nm_per_a = 1.0;    // K_t at the wheel
  double winding_resistance_ohm = 0.4;      // R
  double idle_power_w = 10.0;               // per motor drive, while powered
  double regen_efficiency = 0.0;            // η_regen in [0, 1]
  double paper_voltage_v = 24.0;            // V_M of eq. 11

  void validate(const std::string& prefix = "motor") const;
};

// The dc_motor model's terms before clipping (all 0 under `paper`, which has no such terms).
struct MotorPowerParts {
  double shaft_w = 0.0;   // τ φ̇, mechanical power into the wheel (negative while braking)
  double copper_w = 0.0;  // R i²
  double idle_w = 0.0;    // P_idle
  double rawW() const { return shaft_w + copper_w + idle_w; }
};

class PowerModel {
 public:
  PowerModel(PowerModelKind kind, const MotorParams& motor);

  PowerModelKind kind() const { return kind_; }
  const MotorParams& motor() const { return motor_; }

  double currentA(double torque_nm) const { return torque_nm / motor_.torque_constant_nm_per_a; }
  // Power drawn from the battery by one motor (negative = returned to it).
  double motorPowerW(double torque_nm, double wheel_speed_rps) const;
  // dc_motor: its three terms, whose sum motorPowerW clips (energy_breakdown.hpp splits by them).
  MotorPowerParts motorPowerParts(double torque_nm, double wheel_speed_rps) const;
  WheelPair motorPowerW(const WheelPair& torque_nm, const WheelPair& wheel_speed_rps) const {
    return {motorPowerW(torque_nm.right, wheel_speed_rps.right),
            motorPowerW(torque_nm.left, wheel_speed_rps.left)};
  }

 private:
  PowerModelKind kind_;
  MotorParams motor_;
};

}  // namespace edwa
