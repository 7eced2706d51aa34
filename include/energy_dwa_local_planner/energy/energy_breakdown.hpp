// EnergyBreakdown: where each motor's electrical energy went (issue 12 item 1). Accumulated by
// SgvSimulator every physics step from its ground truth; all values in J since the simulator's
// last reset(), so a section's breakdown is the difference of two readings (operator-).
//
// Notation, per motor k (right, left) and physics step of length h: τ_k the applied (saturated)
// motor torque, φ̇_k the hinge rate at the start of the step (what the energy meter uses),
// i_k = τ_k/K_t, and the dc_motor power model (energy/power_model.hpp):
//     p_k = τ_k φ̇_k + R i_k² + P_idle            (raw electrical power)
//     P_k = p_k if p_k >= 0, else η_regen p_k    (drawn from the battery; η_regen = 0 clips to 0)
//     E_k = Σ P_k h                              (= PowerReadout::energy_j, unchanged)
//
// Electrical side, per motor; exact by construction (E_k = idle + copper + shaft work + braking):
//   idle_j[k]        Σ P_idle h                   the drive's draw while enabled (10 W per motor here)
//   copper_j[k]      Σ R i_k² h                   winding loss
//   shaft_work_j[k]  Σ τ_k φ̇_k h                  mechanical work the motor puts into the wheel
//                                                 (signed: negative while it brakes)
//   braking_j[k]     Σ (P_k − p_k) h = Σ_{p_k<0} (1 − η_regen)|p_k| h
//                    the energy the motor took back from the vehicle while braking and could not
//                    return to the battery. Over braking steps (p_k < 0) nothing is drawn: the
//                    vehicle's kinetic energy pays that step's idle, copper and every mechanical
//                    loss, and what is left over is dumped — kinetic energy the motors had been
//                    paid to put in. 0 at constant speed. Per stop from speed v: ½ m v² (plus
//                    the wheels' spin) less what every loss took while the motors braked — with
//                    no idle or copper loss that is the rolling and drivetrain losses of the
//                    deceleration (tested); with the shipped motors (20 W idle, R = 0.3 Ω) the
//                    idle and copper draw of the braking take most of it too, and the motors
//                    stop dumping (p_k > 0 again) well before the vehicle stands.
//
// Mechanical side, the shaft work of both motors split by the vehicle's energy balance:
//   Σ_k shaft_work_j[k] = Σ_k drivetrain_j[k] + Σ_k wheel_rolling_j[k] + caster_rolling_j
//                         + kinetic_j + residual_j
//   drivetrain_j[k]    Σ f_k φ̇_k h, f_k = c_c sgn_ε(φ̇_k) + c_v φ̇_k: the drivetrain friction
//                      (Coulomb + viscous) the simulator applies at the hinge, times its rate
//   wheel_rolling_j[k] −Σ t_roll · ω̄_k h: ODE's rolling-friction torque at wheel k's ground
//                      contact (dContactRolling, from the contact joint's feedback: the torque
//                      about the contact point, t1 − (p − c) × f1) times the wheel's mean angular
//                      velocity over the step
//   caster_rolling_j   −Σ_c F_c · v_c h: the casters' rolling drag as the simulator applies it
//   kinetic_j          Σ (K_after − K_before) per step, K = Σ ½ m|v|² + ½ ωᵀ I ω over the chassis
//                      (with its loads) and both wheels: body translation, yaw (and pitch/roll)
//                      rotation and wheel spin. ~0 between two stops; a jump of K when the vehicle
//                      is rebuilt (new loads, placeAt) is not a step and is not counted
//   residual_j         total_j − every bucket above: what the mechanical balance does not close —
//                      contact compliance (the supports' spring-dampers), wheel slip, collisions,
//                      gravity's work on the bouncing chassis, the step's integration error.
//                      Measured, not assumed: the tests keep it under 0.5 % of the total.
// So the buckets, all in J and per vehicle,
//   idle + copper + drivetrain + wheel_rolling + caster_rolling + braking + kinetic + residual
// add up to total_j = Σ_k E_k = PowerReadout::total_energy_j.
//
// The share spent turning (cross-cutting: a part of the total, not one more bucket). With the
// common-mode torque and speed τ̄ = (τ_r + τ_l)/2, φ̄̇ = (φ̇_r + φ̇_l)/2 = v/r:
//   turning_j = Σ [P_r + P_l − 2 P(τ̄, φ̄̇)] h
// what the motors drew beyond what the same translational torque and wheel speed on both wheels
// would have drawn, with the same power model and clipping. Where neither motor brakes this is
// exactly the differential mode, 2 τ_d φ̇_d + 2 R τ_d²/K_t² (τ_d = (τ_r − τ_l)/2, φ̇_d = bω/r):
// the yaw moment's power M_z ω (yaw acceleration, caster scrub, the outer wheel's extra rolling)
// plus the copper loss of the differential torque, the two cross terms τ̄ τ_d cancelling between
// the motors. It can be negative in a step (yaw kinetic energy returned while straightening) and
// nets out over a turn except for the losses and what braking dumped. It also counts the small
// differential torque that holds a straight line with an off-centre load (copper only: φ̇_d ≈ 0).
// turningShare() = turning_j / total_j.
//
// The paper power model (P = V_M |i|, eqs 10-12) has no idle, copper or shaft-work terms: its
// energy is not itemised (itemised = false, every bucket 0, residual_j = total_j); turning_j keeps
// its definition, V_M/K (|τ_r| + |τ_l| − |τ_r + τ_l|) there: nonzero only while the two torques
// have opposite signs (that model draws nothing for a differential torque on top of a common one).
#pragma once

#include "energy_dwa_local_planner/dynamics/body_motion.hpp"
#include "energy_dwa_local_planner/energy/power_model.hpp"

namespace edwa {

struct EnergyBreakdown {
  bool itemised = true;         // false under the paper power model (see above)
  // Per motor (right, left).
  WheelPair electrical_j;       // E_k, drawn by each motor
  WheelPair idle_j;
  WheelPair copper_j;
  WheelPair braking_j;
  WheelPair shaft_work_j;       // not a bucket: split by the mechanical side
  WheelPair drivetrain_j;
  WheelPair wheel_rolling_j;
  // The vehicle.
  double caster_rolling_j = 0.0;
  double kinetic_j = 0.0;
  double residual_j = 0.0;
  double turning_j = 0.0;       // cross-cutting, part of total_j
  double total_j = 0.0;         // electrical_j.sum() = PowerReadout::total_energy_j

  // Every bucket except the residual: idle + copper + drivetrain + wheel_rolling + caster_rolling
  // + braking + kinetic.
  double namedSumJ() const;
  double turningShare() const { return total_j > 0.0 ? turning_j / total_j : 0.0; }
  // Field by field: the breakdown of what happened between two readings.
  EnergyBreakdown operator-(const EnergyBreakdown& earlier) const;
};

// Adds the electrical side of one physics step of dt_s to `b`: idle, copper, shaft work and
// braking per motor, and turning_j, from the power model's own terms. `drawn_w` is the power the
// energy meter integrates for this step (model.motorPowerW(torque, speed)). Allocates nothing.
void addMotorStep(const PowerModel& model, const WheelPair& torque_nm, const WheelPair& speed_rps,
                  const WheelPair& drawn_w, double dt_s, EnergyBreakdown& b);

}  // namespace edwa
