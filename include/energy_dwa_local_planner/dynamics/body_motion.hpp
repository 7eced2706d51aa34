// The motion variables of a differential-drive SGV (REP-103: x forward, y left, SI units).
// Point P, the middle of the wheel axis, is base_link's origin (DESIGN.md §3).
#pragma once

namespace edwa {

// Linear velocity of P along the body x axis and yaw rate.
struct BodyVelocity {
  double v_mps = 0.0;
  double omega_rps = 0.0;
};

struct BodyAcceleration {
  double v_dot_mps2 = 0.0;
  double omega_dot_rps2 = 0.0;
};

// A right/left pair: wheel torques (N·m), wheel speeds (rad/s), powers (W), energies (J)...
struct WheelPair {
  double right = 0.0;
  double left = 0.0;
  double sum() const { return right + left; }
};

// Planar pose of P in the world and its body velocity: the state the RK4 integrator advances.
struct VehicleState {
  double x_m = 0.0;
  double y_m = 0.0;
  double theta_rad = 0.0;
  double v_mps = 0.0;
  double omega_rps = 0.0;
  BodyVelocity velocity() const { return {v_mps, omega_rps}; }
};

}  // namespace edwa
