// SpeedPeaks: the fastest the SGV went, and was told to go, over an interval (issue 13 item 5,
// "limits are limits"): max |v| and |ω| of P, what max_vel_x and max_vel_theta are checked against.
#pragma once

namespace edwa {

struct SpeedPeaks {
  double v_mps = 0.0, omega_rps = 0.0;                  // ground truth, at every physics step (1 kHz)
  double odom_v_mps = 0.0, odom_omega_rps = 0.0;        // odometry (the encoders, with their noise), every controller tick
  double command_v_mps = 0.0, command_omega_rps = 0.0;  // the velocity commands the simulator accepted
};

// How far the simulated SGV's ground truth may run past a command at the limits: the velocity
// controller's tracking overshoot. The planner's commands stay within max_vel_x and max_vel_theta
// exactly; the SGV follows them through its adaptive sliding-mode loop (velocity_controller.hpp),
// which starts each section from the unloaded vehicle's parameters. Ramping at 1 m/s² to
// 0.8 m/s with 74 kg it does not know about, it lags at first, and the integral of that lag
// carries it 0.032 m/s past the command before it settles (test_simulator's
// ControllerOvershootAtTheLimitsIsWithinTheTolerance). On the warehouse mission (mission_bench,
// five variants), turning at the limit while the speed settles, the ground truth peaks at
// 0.839 m/s and 1.047 rad/s: the bounds leave about 0.01 above that.
struct ControllerOvershoot {
  static constexpr double v_mps = 0.05;
  static constexpr double omega_rps = 0.06;
};

}  // namespace edwa
