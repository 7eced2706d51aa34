// EnergyMeter: integrates motor power into energy per wheel and in total (eq. 12, E = ∫P dt).
#pragma once

#include "energy_dwa_local_planner/dynamics/body_motion.hpp"

namespace edwa {

class EnergyMeter {
 public:
  // Adds power held over dt (the caller passes the step's mean power for second-order accuracy).
  void add(const WheelPair& power_w, double dt_s) {
    energy_j_.right += power_w.right * dt_s;
    energy_j_.left += power_w.left * dt_s;
  }
  const WheelPair& perMotorJ() const { return energy_j_; }
  double totalJ() const { return energy_j_.sum(); }
  void reset() { energy_j_ = {}; }

 private:
  WheelPair energy_j_;
};

}  // namespace edwa
