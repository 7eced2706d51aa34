// Low-level velocity controllers: (v, ω) reference → wheel torques, run at the controller rate
// (50 Hz, the paper's 20 ms). Two implementations behind one interface:
//  - AdaptiveSlidingModeController: the paper uses the adaptive sliding-mode controller of Mevo
//    et al. (its ref. [19]). We do not have that paper's equations here; this is the standard
//    regressor-based adaptive sliding-mode law (Slotine-Li) on eq. 6, which is what such a
//    controller is: sliding variable s = e + Λ∫e with e = u_ref − u, reference acceleration
//    a_r = u̇_ref + Λe, generalised force f = Y(u, a_r) θ̂ + Y_f θ̂_f + K s + H sat(s/φ), and
//    adaptation θ̂̇ = Γ Yᵀ s with θ̂ kept within physical bounds. θ = [m, m r_x, m r_y, I_P] are
//    the load parameters (DESIGN.md §4.2), θ_f the per-wheel friction (viscous, Coulomb).
//  - WheelPiController: a PI loop on each wheel's speed, the simple alternative.
// Neither allocates after construction.
#pragma once

#include <Eigen/Core>

#include "energy_dwa_local_planner/dynamics/body_motion.hpp"
#include "energy_dwa_local_planner/dynamics/drive_geometry.hpp"
#include "energy_dwa_local_planner/dynamics/inertial_params.hpp"

namespace edwa {

class VelocityController {
 public:
  virtual ~VelocityController() = default;
  // Torques for the next control period. `reference_rate` is u̇_ref (feed-forward).
  virtual WheelPair torque(const BodyVelocity& measured, const BodyVelocity& reference,
                           const BodyAcceleration& reference_rate, double dt_s) = 0;
  virtual void reset() = 0;
  virtual const char* name() const = 0;
  // The loaded vehicle's static wheel loads, for controllers with traction control.
  virtual void setWheelLoad(const InertialParams& /*loaded*/) {}
};

struct AsmcGains {
  double lambda_v = 2.0;        // 1/s, integral weight in s for v
  double lambda_w = 2.0;        // 1/s, for ω
  double k_v = 1000.0;          // N per m/s
  double k_w = 150.0;           // N·m per rad/s
  double eta_v = 20.0;          // N, switching gain
  double eta_w = 5.0;           // N·m
  double boundary_v = 0.05;     // m/s, boundary layer of sat()
  double boundary_w = 0.05;     // rad/s
  double gamma_mass = 200.0;    // adaptation rates for θ = [m, m r_x, m r_y, I_P]
  double gamma_moment = 20.0;
  double gamma_inertia = 20.0;
  // for θ_f. The adaptation goes with the square of the regressor, and θ_f's (the wheel speed
  // over r: 80 N per N·m·s/rad at 0.8 m/s) is ~80 times the mass's (the acceleration, ~1 m/s²
  // on a ramp). At 0.5 the viscous terms took up the unknown load's mass during the first ramp
  // (0.05 → 1.0 N·m·s/rad with 74 kg on board) and pushed the SGV 11 % past the reference when
  // the ramp ended; at 0.02 the mass takes it, and the overshoot left is the integral's
  // (ControllerOvershoot in sim/speed_peaks.hpp).
  double gamma_friction = 0.02;
  double torque_limit_nm = 20.0;
  // Traction control: each wheel's torque stays within traction_mu × its static normal load × r
  // (the drive's load sensing: see setWheelLoad). Without it, hard braking broke a lightly loaded
  // wheel loose, and the encoder-fed loop then drove it into a ±20 N·m limit cycle. 0 = off.
  double traction_mu = 0.6;
  void validate(const std::string& prefix = "controller.asmc") const;
};

class AdaptiveSlidingModeController final : public VelocityController {
 public:
  // `nominal` seeds θ̂ (usually the unloaded vehicle); θ̂ is kept within [0.5 m, 4 m] of the
  // nominal mass and |r| ≤ 0.5 m.
  // `wheel_loads` maps (m, m r_x, m r_y) to the two wheels' static normal loads in N (rows right,
  // left: supportLoadMap's first rows times g), for traction control.
  AdaptiveSlidingModeController(const AsmcGains& gains, const InertialParams& nominal, const DriveGeometry& drive,
                                double wheel_speed_smoothing_rps, const Eigen::Matrix<double, 2, 3>& wheel_loads);
  // The loaded vehicle as the drive's wheel-load sensing reports it (static loads; the simulator
  // passes the true load set). Only traction control uses it: the control law still adapts θ̂.
  // Until it is called, the traction limit uses the nominal vehicle.
  void setWheelLoad(const InertialParams& loaded) override;
  WheelPair torque(const BodyVelocity& measured, const BodyVelocity& reference,
                   const BodyAcceleration& reference_rate, double dt_s) override;
  void reset() override;
  const char* name() const override { return "asmc"; }
  const Eigen::Matrix<double, 8, 1>& parameterEstimate() const { return theta_; }

 private:
  AsmcGains gains_;
  InertialParams nominal_;
  DriveGeometry drive_;
  double eps_;
  Eigen::Matrix<double, 2, 3> wheel_loads_;
  Eigen::Vector2d wheel_normal_n_;
  Eigen::Matrix<double, 8, 1> theta_;
  Eigen::Vector2d integral_;
};

struct PiGains {
  double kp_nm_s_per_rad = 5.0;
  double ki_nm_per_rad = 10.0;
  double torque_limit_nm = 20.0;
  void validate(const std::string& prefix = "controller.pi") const;
};

class WheelPiController final : public VelocityController {
 public:
  WheelPiController(const PiGains& gains, const DriveGeometry& drive);
  WheelPair torque(const BodyVelocity& measured, const BodyVelocity& reference,
                   const BodyAcceleration& reference_rate, double dt_s) override;
  void reset() override { integral_ = {}; }
  const char* name() const override { return "pi"; }

 private:
  PiGains gains_;
  DriveGeometry drive_;
  WheelPair integral_;
};

}  // namespace edwa
