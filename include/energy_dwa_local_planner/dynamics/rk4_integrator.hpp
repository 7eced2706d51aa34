// Fourth-order Runge-Kutta step of the state (x, y, θ, v, ω) under eq. 6 and Appendix A eq. 1,
// with the motor torques held over the step (zero-order hold, as a digital controller applies).
#pragma once

#include "energy_dwa_local_planner/dynamics/body_motion.hpp"
#include "energy_dwa_local_planner/dynamics/kinetic_model.hpp"

namespace edwa {

VehicleState rk4Step(const KineticModel& model, const VehicleState& state,
                     const WheelPair& motor_torque_nm, double dt_s);

}  // namespace edwa
