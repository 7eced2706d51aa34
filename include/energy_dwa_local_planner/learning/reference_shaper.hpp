// ReferenceShaper: the reference (v, ω) follows the commanded velocity at most at the acceleration
// limits, and u̇_ref is its rate (the controller's feed-forward). This is the rule the simulator
// applies to its commands (SgvSimulator, config/sim.yaml controller.accel_limit_*), so the
// `model` dataset source drives its controller exactly like the `sim` source.
#pragma once

#include <algorithm>

#include "energy_dwa_local_planner/dynamics/body_motion.hpp"

namespace edwa {

struct ReferenceShaper {
  double accel_limit_mps2 = 1.0;
  double angular_accel_limit_rps2 = 2.0;
  BodyVelocity reference;
  BodyAcceleration rate;

  void step(const BodyVelocity& command, double dt_s) {
    const auto approach = [dt_s](double from, double to, double limit) {
      return from + std::clamp(to - from, -limit * dt_s, limit * dt_s);
    };
    const BodyVelocity next{approach(reference.v_mps, command.v_mps, accel_limit_mps2),
                            approach(reference.omega_rps, command.omega_rps, angular_accel_limit_rps2)};
    rate = {(next.v_mps - reference.v_mps) / dt_s, (next.omega_rps - reference.omega_rps) / dt_s};
    reference = next;
  }
};

}  // namespace edwa
