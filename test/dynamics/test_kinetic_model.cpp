#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "../support/test_config.hpp"
#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/dynamics/kinematics.hpp"
#include "energy_dwa_local_planner/dynamics/kinetic_model.hpp"
#include "energy_dwa_local_planner/dynamics/load_composition.hpp"
#include "energy_dwa_local_planner/dynamics/rk4_integrator.hpp"

namespace edwa {
namespace {

// The paper's §III open-loop setup: m 150 kg, I 6 kg·m², b 0.4 m, r 0.1 m, r_x 0.1 m.
KineticModel fig4Model(double com_y_m) {
  InertialParams p{150.0, 0.1, com_y_m, 6.0};
  return KineticModel(p, DriveGeometry{0.1, 0.4});
}

VehicleState runOpenLoop(const KineticModel& model, double torque_nm, double duration_s) {
  VehicleState s;
  const double dt = 1e-3;
  for (int k = 0; k < static_cast<int>(std::lround(duration_s / dt)); ++k)
    s = rk4Step(model, s, {torque_nm, torque_nm}, dt);
  return s;
}

TEST(KineticModel, EqualTorquesWithComOnAxisDrivesStraight) {
  const VehicleState s = runOpenLoop(fig4Model(0.0), 1.0, 10.0);
  // No yaw at all: straight along x, with v = 2τ/(r m) t exactly.
  EXPECT_EQ(s.y_m, 0.0);
  EXPECT_EQ(s.theta_rad, 0.0);
  EXPECT_NEAR(s.v_mps, 2.0 * 1.0 / (0.1 * 150.0) * 10.0, 1e-9);
  EXPECT_NEAR(s.x_m, 0.5 * 2.0 / (0.1 * 150.0) * 100.0, 1e-6);
}

TEST(KineticModel, EqualTorquesWithComLeftTurnsLeft) {
  const KineticModel model = fig4Model(0.1);
  // At rest, equal torques: ω̇ = m r_y v̇ / I_P > 0 (eq. 6 second row with ω = 0).
  const BodyAcceleration a0 = model.forward({0.0, 0.0}, {1.0, 1.0});
  EXPECT_GT(a0.omega_dot_rps2, 0.0);
  EXPECT_NEAR(a0.omega_dot_rps2, 150.0 * 0.1 * a0.v_dot_mps2 / model.inertial().inertiaAboutP(), 1e-12);
  // Yaw builds up at low speed, where eq. 6's damping term m r_x ω v is still weak: after 5 s
  // the vehicle has veered ~80° to the left (an open loop hook, not a slight drift).
  const VehicleState s = runOpenLoop(model, 1.0, 5.0);
  EXPECT_GT(s.y_m, 0.5);
  EXPECT_GT(s.theta_rad, 0.5);
  EXPECT_GT(s.x_m, 0.5);
}

TEST(KineticModel, EqualTorquesWithComRightIsMirrorImageOfLeft) {
  const VehicleState left = runOpenLoop(fig4Model(0.1), 1.0, 5.0);
  const VehicleState right = runOpenLoop(fig4Model(-0.1), 1.0, 5.0);
  EXPECT_LT(right.y_m, -0.5);
  EXPECT_NEAR(right.x_m, left.x_m, 1e-9);
  EXPECT_NEAR(right.y_m, -left.y_m, 1e-9);
  EXPECT_NEAR(right.theta_rad, -left.theta_rad, 1e-9);
  EXPECT_NEAR(right.v_mps, left.v_mps, 1e-9);
  EXPECT_NEAR(right.omega_rps, -left.omega_rps, 1e-9);
}

// Fig. 5: holding a straight line (ω = ω̇ = 0) while accelerating needs, from eq. 6's second row,
// b(τ_r − τ_l)/r = −m r_y v̇, so with r_y < 0 the right motor gives more torque.
TEST(KineticModel, StraightAccelerationWithComRightNeedsMoreRightTorque) {
  for (double ry : {-0.1, -0.05}) {
    const KineticModel model = fig4Model(ry);
    for (double v_dot : {0.2, 0.5, 1.0}) {
      const WheelPair tau = model.inverse({0.4, 0.0}, {v_dot, 0.0});
      EXPECT_GT(tau.right, tau.left);
      EXPECT_NEAR(tau.right - tau.left, -150.0 * ry * v_dot * 0.1 / 0.4, 1e-12);
      EXPECT_NEAR(tau.right + tau.left, 150.0 * v_dot * 0.1, 1e-12);  // first row: m v̇ r
    }
  }
  // Symmetric: CoM on the axis needs equal torques; CoM left needs more on the left.
  const WheelPair even = fig4Model(0.0).inverse({0.4, 0.0}, {0.5, 0.0});
  EXPECT_DOUBLE_EQ(even.right, even.left);
  const WheelPair left = fig4Model(0.1).inverse({0.4, 0.0}, {0.5, 0.0});
  EXPECT_LT(left.right, left.left);
}

// Closed loop: feed the inverse-dynamics torques of a sine speed profile back into the forward
// model; the vehicle stays on the line while the right motor works harder (Fig. 5's curves).
TEST(KineticModel, InverseDynamicsTorquesHoldTheStraightLine) {
  const KineticModel model = fig4Model(-0.1);
  VehicleState s;
  const double dt = 1e-3;
  double max_gap = 0.0;
  for (int k = 0; k < 6000; ++k) {
    const double t = k * dt;
    const double v_dot = 0.3 * std::cos(t);  // v = 0.3 sin t
    const WheelPair tau = model.inverse(s.velocity(), {v_dot, 0.0});
    max_gap = std::max(max_gap, std::abs(tau.right - tau.left));
    if (v_dot > 0.01) { EXPECT_GT(tau.right, tau.left); }
    if (v_dot < -0.01) { EXPECT_LT(tau.right, tau.left); }
    s = rk4Step(model, s, tau, dt);
  }
  EXPECT_NEAR(max_gap, 150.0 * 0.1 * 0.3 * 0.1 / 0.4, 1e-3);
  EXPECT_NEAR(s.y_m, 0.0, 1e-9);
  EXPECT_NEAR(s.theta_rad, 0.0, 1e-9);
  EXPECT_NEAR(s.v_mps, 0.3 * std::sin(6.0), 1e-4);
}

// Forward then inverse returns the input, for random loads and states, with and without losses.
TEST(KineticModel, ForwardThenInverseReturnsTheTorques) {
  const auto& cfg = test::shippedConfig();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int trial = 0; trial < 500; ++trial) {
    const VehicleSpec& sgv = cfg.vehicle();
    BoxLoad load = cfg.load("table5_container", 0.5 * unit(rng), 0.25 * unit(rng), 0.09);
    load.mass_kg = 50.0 + 40.0 * unit(rng);
    const LoadedVehicle lv = composeLoads(sgv, {load});
    const bool lossy = trial % 2 == 0;
    const KineticModel model(lv.inertial, sgv.drive,
                             lossy ? Resistance::fromStaticLoads(cfg.resistance, sgv, lv.inertial)
                                   : Resistance::none());
    const BodyVelocity u{1.2 * unit(rng), 1.0 * unit(rng)};
    const WheelPair tau{20.0 * unit(rng), 20.0 * unit(rng)};
    const BodyAcceleration a = model.forward(u, tau);
    const WheelPair back = model.inverse(u, a);
    EXPECT_NEAR(back.right, tau.right, 1e-9);
    EXPECT_NEAR(back.left, tau.left, 1e-9);
  }
}

TEST(Kinematics, WheelSpeedsFollowEq14AndInvert) {
  const DriveGeometry g{0.1, 0.38};
  const WheelPair phi = wheelSpeeds({0.6, 0.5}, g);
  EXPECT_DOUBLE_EQ(phi.right, (0.6 + 0.38 * 0.5) / 0.1);
  EXPECT_DOUBLE_EQ(phi.left, (0.6 - 0.38 * 0.5) / 0.1);
  const BodyVelocity u = bodyVelocity(phi, g);
  EXPECT_NEAR(u.v_mps, 0.6, 1e-15);
  EXPECT_NEAR(u.omega_rps, 0.5, 1e-15);
  const PoseRate rate = poseRate(M_PI / 2, {2.0, 0.3});
  EXPECT_NEAR(rate.x_dot_mps, 0.0, 1e-15);
  EXPECT_NEAR(rate.y_dot_mps, 2.0, 1e-15);
  EXPECT_DOUBLE_EQ(rate.theta_dot_rps, 0.3);
}

TEST(KineticModel, LossesOpposeMotionAndGrowWithLoadOnThatWheel) {
  const auto& cfg = test::shippedConfig();
  const VehicleSpec& sgv = cfg.vehicle("table2_sgv");
  const LoadedVehicle lv = composeLoads(sgv, {cfg.load("table5_container", 0.0, 0.2, 0.09)});
  const KineticModel model(lv.inertial, sgv.drive, Resistance::fromStaticLoads(cfg.resistance, sgv, lv.inertial));
  // Steady straight motion needs positive torque on both wheels, more on the loaded (left) one.
  const WheelPair cruise = model.inverse({0.6, 0.0}, {0.0, 0.0});
  EXPECT_GT(cruise.right, 0.0);
  EXPECT_GT(cruise.left, cruise.right);
  const WheelPair reverse = model.inverse({-0.6, 0.0}, {0.0, 0.0});
  EXPECT_NEAR(reverse.right, -cruise.right, 1e-12);
  EXPECT_NEAR(reverse.left, -cruise.left, 1e-12);
  // At rest the smooth sign gives exactly no loss.
  const WheelPair rest = model.wheelLossTorque({0.0, 0.0});
  EXPECT_EQ(rest.right, 0.0);
  EXPECT_EQ(rest.left, 0.0);
}

TEST(KineticModel, RejectsInvalidParameters) {
  EXPECT_THROW(KineticModel(InertialParams{0.0, 0.0, 0.0, 1.0}, DriveGeometry{}), InvalidInput);
  EXPECT_THROW(KineticModel(InertialParams{100.0, NAN, 0.0, 1.0}, DriveGeometry{}), InvalidInput);
  EXPECT_THROW(KineticModel(InertialParams{100.0, 0.0, 0.0, 1.0}, DriveGeometry{0.1, -0.4}), InvalidInput);
  try {
    KineticModel(InertialParams{-3.0, 0.0, 0.0, 1.0}, DriveGeometry{});
    FAIL() << "expected InvalidInput";
  } catch (const InvalidInput& err) {
    EXPECT_STREQ(err.what(), "inertial.mass_kg = -3: expected a finite value > 0");
  }
}

}  // namespace
}  // namespace edwa
