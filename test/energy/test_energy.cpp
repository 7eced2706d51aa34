#include <cmath>

#include <gtest/gtest.h>

#include "../support/test_config.hpp"
#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/dynamics/kinematics.hpp"
#include "energy_dwa_local_planner/dynamics/kinetic_model.hpp"
#include "energy_dwa_local_planner/dynamics/load_composition.hpp"
#include "energy_dwa_local_planner/dynamics/rk4_integrator.hpp"
#include "energy_dwa_local_planner/energy/battery.hpp"
#include "energy_dwa_local_planner/energy/energy_meter.hpp"
#include "energy_dwa_local_planner/energy/power_model.hpp"

namespace edwa {
namespace {

// Torques that accelerate, turn and brake (open loop), for 8 s.
WheelPair torqueProfile(double t) {
  if (t < 2.0) return {3.0, 3.0};
  if (t < 4.0) return {2.5, 0.5};
  if (t < 6.0) return {-0.5, 1.5};
  return {-2.0, -2.0};
}

struct EnergyRun {
  double electrical_j;
  double kinetic_start_j;
  double kinetic_end_j;
};

// Integrates the motor power over the motion with the trapezoid rule on the (held) torques.
EnergyRun drive(const KineticModel& model, const PowerModel& power) {
  const double dt = 1e-3;
  VehicleState s{0.0, 0.0, 0.0, 0.2, 0.1};
  EnergyMeter meter;
  const double ke0 = model.kineticEnergy(s.velocity());
  for (int k = 0; k < 8000; ++k) {
    const WheelPair tau = torqueProfile(k * dt);
    const WheelPair p0 = power.motorPowerW(tau, wheelSpeeds(s.velocity(), model.drive()));
    s = rk4Step(model, s, tau, dt);
    const WheelPair p1 = power.motorPowerW(tau, wheelSpeeds(s.velocity(), model.drive()));
    meter.add({0.5 * (p0.right + p1.right), 0.5 * (p0.left + p1.left)}, dt);
  }
  return {meter.totalJ(), ke0, model.kineticEnergy(s.velocity())};
}

TEST(Energy, WithoutLossesAndFullRegenElectricalEnergyEqualsKineticEnergyChange) {
  const KineticModel model(InertialParams{150.0, 0.1, -0.08, 6.0}, DriveGeometry{0.1, 0.38});
  MotorParams ideal;
  ideal.winding_resistance_ohm = 0.0;
  ideal.idle_power_w = 0.0;
  ideal.regen_efficiency = 1.0;
  const EnergyRun run = drive(model, PowerModel(PowerModelKind::kDcMotor, ideal));
  const double delta_ke = run.kinetic_end_j - run.kinetic_start_j;
  ASSERT_GT(std::abs(delta_ke), 1.0);
  EXPECT_NEAR(run.electrical_j, delta_ke, 1e-6 * std::abs(delta_ke) + 1e-6);
}

TEST(Energy, WithDefaultLossesElectricalEnergyIsStrictlyLarger) {
  const auto& cfg = test::shippedConfig();
  const VehicleSpec& sgv = cfg.vehicle();
  const LoadedVehicle lv = composeLoads(sgv, {cfg.load("table5_container", 0.3, -0.15, 0.09)});
  const KineticModel model(lv.inertial, sgv.drive, Resistance::fromStaticLoads(cfg.resistance, sgv, lv.inertial));
  const EnergyRun run = drive(model, PowerModel(cfg.power_model, cfg.motor));
  const double delta_ke = run.kinetic_end_j - run.kinetic_start_j;
  EXPECT_GT(run.electrical_j, delta_ke + 10.0);
  EXPECT_GT(run.electrical_j, 8.0 * 2.0 * cfg.motor.idle_power_w);  // at least the idle draw
}

TEST(PowerModel, DcMotorIsMechanicalPlusCopperPlusIdleAndClipsBraking) {
  MotorParams m;
  m.torque_constant_nm_per_a = 1.25;
  m.winding_resistance_ohm = 0.3;
  m.idle_power_w = 10.0;
  m.regen_efficiency = 0.0;
  const PowerModel clip(PowerModelKind::kDcMotor, m);
  EXPECT_DOUBLE_EQ(clip.currentA(5.0), 4.0);
  EXPECT_DOUBLE_EQ(clip.motorPowerW(5.0, 6.0), 30.0 + 0.3 * 16.0 + 10.0);
  EXPECT_DOUBLE_EQ(clip.motorPowerW(-10.0, 6.0), 0.0);  // braking: -60 + 19.2 + 10 < 0, no regen
  m.regen_efficiency = 0.5;
  const PowerModel regen(PowerModelKind::kDcMotor, m);
  EXPECT_DOUBLE_EQ(regen.motorPowerW(-10.0, 6.0), 0.5 * (-60.0 + 0.3 * 64.0 + 10.0));
}

TEST(PowerModel, PaperModelIsVoltageTimesCurrent) {
  MotorParams m;
  m.torque_constant_nm_per_a = 2.0;
  m.paper_voltage_v = 24.0;
  const PowerModel paper(PowerModelKind::kPaper, m);
  EXPECT_DOUBLE_EQ(paper.motorPowerW(3.0, 6.0), 24.0 * 1.5);   // eqs 10-11
  EXPECT_DOUBLE_EQ(paper.motorPowerW(-3.0, 6.0), 24.0 * 1.5);  // the drive draws |i|
  EXPECT_EQ(parsePowerModelKind("paper", "power_model"), PowerModelKind::kPaper);
  EXPECT_THROW(parsePowerModelKind("ideal", "power_model"), InvalidInput);
}

// DESIGN.md §4.3 and the paper's §II: in a turn the outer wheel runs faster, so turning toward
// the loaded side (loaded wheel inside) costs less than turning away from it.
TEST(Energy, TurningTowardTheLoadedSideIsCheaper) {
  const auto& cfg = test::shippedConfig();
  const VehicleSpec& sgv = cfg.vehicle();
  const PowerModel power(cfg.power_model, cfg.motor);
  const auto turn_power = [&](double load_y_m) {
    std::vector<BoxLoad> loads;
    for (int k = 0; k < 3; ++k) loads.push_back(cfg.load("table5_container", 0.30, load_y_m, 0.09 + 0.18 * k));
    const LoadedVehicle lv = composeLoads(sgv, loads);  // the paper's 55.5 kg at (0.30, ±0.15)
    const KineticModel model(lv.inertial, sgv.drive, Resistance::fromStaticLoads(cfg.resistance, sgv, lv.inertial));
    const BodyVelocity left_turn{0.5, 0.6};
    return power.motorPowerW(model.inverse(left_turn, {}), wheelSpeeds(left_turn, sgv.drive)).sum();
  };
  const double load_left = turn_power(0.15);
  const double load_right = turn_power(-0.15);
  EXPECT_LT(load_left, load_right);
  EXPECT_GT((load_right - load_left) / load_right, 0.01);  // a visible difference, not round-off
}

TEST(Battery, StateOfChargeAndDepthOfDischarge) {
  BatteryParams p{24.0, 24.0, 1.0};
  Battery battery(p);
  battery.draw(0.146 * p.capacityJ());  // Table 3's mean DoD of the general DWA
  EXPECT_NEAR(battery.stateOfCharge(), 0.854, 1e-12);
  EXPECT_NEAR(battery.depthOfDischarge(), 0.146, 1e-12);
  battery.draw(-0.5 * p.capacityJ());   // cannot charge past full
  EXPECT_DOUBLE_EQ(battery.stateOfCharge(), 1.0);
  EXPECT_DOUBLE_EQ(battery.currentA(240.0), 10.0);
  EXPECT_THROW(Battery(BatteryParams{24.0, 0.0, 1.0}), InvalidInput);
  EXPECT_THROW(Battery(BatteryParams{24.0, 10.0, 1.5}), InvalidInput);
}

}  // namespace
}  // namespace edwa
