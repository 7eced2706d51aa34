// The simulator's energy breakdown (energy/energy_breakdown.hpp): the buckets add up to the
// electrical total with a small measured residual, and each bucket is what physics says it is —
// checked against the core's own resistance, kinetic and power models, never a copy of them.
#include <cmath>
#include <iostream>

#include <gtest/gtest.h>

#include "../support/test_config.hpp"
#include "energy_dwa_local_planner/dynamics/kinematics.hpp"
#include "energy_dwa_local_planner/dynamics/kinetic_model.hpp"
#include "energy_dwa_local_planner/dynamics/support_loads.hpp"
#include "energy_dwa_local_planner/sim/pure_pursuit.hpp"
#include "energy_dwa_local_planner/sim/sgv_simulator.hpp"

namespace edwa {
namespace {

const SgvConfig& cfg() { return test::shippedConfig(); }

SimParams params() {
  SimParams p = loadSimParams(test::sourcePath("config/sim.yaml"));
  p.lidar.enabled = false;
  return p;
}

std::vector<BoxLoad> containers(double x, double y, int n = 3) {
  std::vector<BoxLoad> out;
  for (int k = 0; k < n; ++k) out.push_back(cfg().load("table5_container", x, y, 0.09 + 0.18 * k));
  return out;
}

void print(const char* what, const EnergyBreakdown& b) {
  std::cout << "  " << what << ": total " << b.total_j << " J = idle " << b.idle_j.sum() << " + copper "
            << b.copper_j.sum() << " + drivetrain " << b.drivetrain_j.sum() << " + wheel rolling "
            << b.wheel_rolling_j.sum() << " + caster rolling " << b.caster_rolling_j << " + braking "
            << b.braking_j.sum() << " + kinetic " << b.kinetic_j << " + residual " << b.residual_j << " ("
            << 100.0 * b.residual_j / b.total_j << " %); turning " << b.turning_j << " J ("
            << 100.0 * b.turningShare() << " %)\n";
}

// The partition itself: the named buckets add up to the meter's total within 0.5 %, the total is
// the meter's, and each motor's electrical side closes exactly.
void expectPartsAddUp(const SgvSimulator& sim, const EnergyBreakdown& b) {
  ASSERT_TRUE(b.itemised);
  EXPECT_GT(b.total_j, 0.0);
  EXPECT_LT(std::abs(b.total_j - b.namedSumJ()), 0.005 * b.total_j) << "the named buckets miss the total by "
                                                                     << b.total_j - b.namedSumJ() << " J";
  EXPECT_NEAR(b.residual_j, b.total_j - b.namedSumJ(), 1e-9 * b.total_j);
  const EnergyBreakdown all = sim.energyBreakdown();
  EXPECT_EQ(all.total_j, sim.power().total_energy_j);
  EXPECT_EQ(all.electrical_j.right, sim.power().energy_j.right);
  for (const auto& [e, idle, copper, shaft, braking] :
       {std::make_tuple(all.electrical_j.right, all.idle_j.right, all.copper_j.right, all.shaft_work_j.right, all.braking_j.right),
        std::make_tuple(all.electrical_j.left, all.idle_j.left, all.copper_j.left, all.shaft_work_j.left, all.braking_j.left)}) {
    EXPECT_NEAR(e, idle + copper + shaft + braking, 1e-9 * all.total_j);
    EXPECT_GE(copper, 0.0);
    EXPECT_GE(braking, 0.0);
  }
  for (double loss : {b.idle_j.sum(), b.copper_j.sum(), b.drivetrain_j.sum(), b.wheel_rolling_j.sum(), b.caster_rolling_j,
                      b.braking_j.sum()})
    EXPECT_GE(loss, 0.0);
}

// Drives a velocity command for `seconds`, commanding every controller period; returns the
// ground-truth distance driven and adds each wheel's rotation (rad) to `wheel_angle` when given.
double drive(SgvSimulator& sim, const BodyVelocity& command, double seconds, WheelPair* wheel_angle = nullptr) {
  const int steps = static_cast<int>(std::lround(seconds / sim.params().physics.step_s));
  double distance = 0.0;
  Pose2D last = sim.groundTruth().pose;
  for (int k = 0; k < steps; ++k) {
    if (k % 20 == 0) sim.commandVelocity(command);
    sim.step();
    const GroundTruth g = sim.groundTruth();
    distance += std::hypot(g.pose.x_m - last.x_m, g.pose.y_m - last.y_m);
    last = g.pose;
    if (wheel_angle) {
      wheel_angle->right += g.wheel_speed_rps.right * sim.params().physics.step_s;
      wheel_angle->left += g.wheel_speed_rps.left * sim.params().physics.step_s;
    }
  }
  return distance;
}

TEST(EnergyBreakdown, PartsAddUpOnAStraightAccelerateCruiseStopRun) {
  SgvSimulator sim(cfg(), params(), cfg().vehicle("table2_sgv"), nullptr, {});
  sim.setLoads(containers(0.2, 0.0));
  sim.run(1.0);  // settle on the contacts
  const EnergyBreakdown b0 = sim.energyBreakdown();
  drive(sim, {0.6, 0.0}, 10.0);
  drive(sim, {0.0, 0.0}, 3.0);
  const EnergyBreakdown b = sim.energyBreakdown() - b0;
  print("accelerate, cruise, stop", b);
  expectPartsAddUp(sim, b);
  EXPECT_NEAR(b.idle_j.sum(), 2 * cfg().motor.idle_power_w * 13.0, 1e-6);
  EXPECT_NEAR(b.kinetic_j, 0.0, 0.05);  // at rest at both ends
  EXPECT_GT(b.braking_j.sum(), 0.0);
  EXPECT_LT(std::abs(b.turningShare()), 1e-3);  // straight
}

TEST(EnergyBreakdown, AtConstantSpeedNothingIsBrakedAndRollingMatchesTheResistanceModel) {
  const VehicleSpec& v = cfg().vehicle("table2_sgv");
  SgvSimulator sim(cfg(), params(), v, nullptr, {});
  sim.setLoads(containers(0.2, 0.0));
  // Up to speed and settled: with the friction adapting slowly (gamma_friction 0.02) the last
  // millimetre per second takes ~10 s to go (1.2 mm/s over at 4 s, 0.3 at 15 s).
  drive(sim, {0.6, 0.0}, 15.0);
  const EnergyBreakdown b0 = sim.energyBreakdown();
  WheelPair angle;
  const double distance = drive(sim, {0.6, 0.0}, 5.0, &angle);
  const EnergyBreakdown b = sim.energyBreakdown() - b0;
  print("cruise at 0.6 m/s", b);
  expectPartsAddUp(sim, b);
  EXPECT_LT(b.braking_j.sum(), 1e-9);
  EXPECT_NEAR(b.kinetic_j, 0.0, 0.02);
  EXPECT_NEAR(b.idle_j.sum(), 2 * cfg().motor.idle_power_w * 5.0, 1e-6);
  EXPECT_LT(std::abs(b.residual_j), 1e-3 * b.total_j);
  // The resistance model at the static load split: C_rr N r per wheel times its rotation, and
  // C_rr,c N_c per caster times the distance.
  const Resistance res = Resistance::fromStaticLoads(cfg().resistance, v, sim.loadedVehicle().inertial);
  const double rolling_r = res.rolling_torque_nm.right * angle.right, rolling_l = res.rolling_torque_nm.left * angle.left;
  double caster = 0.0;
  for (const Resistance::CasterDrag& c : res.casters) caster += c.force_n * distance;
  std::cout << "  model: wheel rolling " << rolling_r << " + " << rolling_l << " J, casters " << caster << " J over "
            << distance << " m\n";
  EXPECT_NEAR(b.wheel_rolling_j.right, rolling_r, 0.03 * rolling_r);
  EXPECT_NEAR(b.wheel_rolling_j.left, rolling_l, 0.03 * rolling_l);
  EXPECT_NEAR(b.caster_rolling_j, caster, 0.03 * caster);
  // Drivetrain friction at the mean wheel speed: (c_c + c_v φ̇) φ̇ t.
  const double phi = angle.right / 5.0;
  const double drivetrain = 2 * (cfg().resistance.coulomb_nm + cfg().resistance.viscous_nm_s_per_rad * phi) * phi * 5.0;
  EXPECT_NEAR(b.drivetrain_j.sum(), drivetrain, 0.01 * drivetrain);
  EXPECT_LT(std::abs(b.turningShare()), 1e-3);
}

// What a stop loses: the kinetic energy (½ m v² plus the wheels' spin) less what the losses used
// while decelerating. With no idle draw and no copper loss the motors brake all of it away that
// the rolling resistance and drivetrain friction do not take (integrated along the ground-truth
// motion with the core's kinetic model and its static-split resistance).
TEST(EnergyBreakdown, AStopBrakesAwayTheKineticEnergyLessTheLossesWhileDecelerating) {
  SgvConfig lossless = cfg();
  lossless.motor.idle_power_w = 0.0;
  lossless.motor.winding_resistance_ohm = 0.0;
  const VehicleSpec& v = cfg().vehicle("table2_sgv");
  SgvSimulator sim(lossless, params(), v, nullptr, {});
  sim.setLoads(containers(0.2, 0.0));
  drive(sim, {0.6, 0.0}, 4.0);
  const EnergyBreakdown b0 = sim.energyBreakdown();
  const GroundTruth g0 = sim.groundTruth();
  const LoadedVehicle& lv = sim.loadedVehicle();
  const KineticModel model(lv.inertial, v.drive, Resistance::fromStaticLoads(cfg().resistance, v, lv.inertial));
  const double wheel_spin_inertia = 0.5 * sim.params().physics.wheel_mass_kg * std::pow(v.drive.wheel_radius_m, 2);
  const double kinetic = 0.5 * lv.inertial.mass_kg * g0.velocity.v_mps * g0.velocity.v_mps +
                         0.5 * wheel_spin_inertia * (std::pow(g0.wheel_speed_rps.right, 2) + std::pow(g0.wheel_speed_rps.left, 2));
  double model_losses = 0.0;
  const double h = sim.params().physics.step_s;
  for (int k = 0; k < 2000; ++k) {
    if (k % 20 == 0) sim.commandVelocity({0.0, 0.0});
    const BodyVelocity u = sim.groundTruth().velocity;
    const WheelPair loss = model.wheelLossTorque(u), phi = wheelSpeeds(u, v.drive);
    const Eigen::Vector2d caster = model.casterForce(u);
    model_losses += (loss.right * phi.right + loss.left * phi.left - caster.x() * u.v_mps - caster.y() * u.omega_rps) * h;
    sim.step();
  }
  const EnergyBreakdown b = sim.energyBreakdown() - b0;
  print("stop from 0.6 m/s, no idle or copper loss", b);
  std::cout << "  kinetic energy at 0.6 m/s " << kinetic << " J (½ m v² " << 0.5 * lv.inertial.mass_kg * 0.36
            << " J), losses while stopping (model) " << model_losses << " J\n";
  // Hardly anything is drawn while stopping (the controller's last pushes), so the residual is
  // judged against the energy that flows: the kinetic energy.
  EXPECT_LT(b.total_j, 0.05 * kinetic);
  EXPECT_LT(std::abs(b.residual_j), 0.005 * kinetic);
  EXPECT_NEAR(-b.kinetic_j, kinetic, 0.01 * kinetic);
  EXPECT_NEAR(b.drivetrain_j.sum() + b.wheel_rolling_j.sum() + b.caster_rolling_j, model_losses, 0.03 * model_losses);
  // Braked away: the kinetic energy less the model's losses (plus the little that was drawn).
  EXPECT_NEAR(b.braking_j.sum(), kinetic - model_losses + b.total_j, 0.02 * (kinetic - model_losses));
  EXPECT_GT(b.braking_j.sum(), 0.6 * kinetic);
}

// With the shipped motors the idle draw and the copper loss take a share of the kinetic energy
// too; each stop brakes away about the same energy, so stop-and-go pays it per stop.
TEST(EnergyBreakdown, StopAndGoPaysTheBrakingLossOncePerStop) {
  const auto run = [](int stops) {
    SgvSimulator sim(cfg(), params(), cfg().vehicle("table2_sgv"), nullptr, {});
    sim.setLoads(containers(0.2, 0.0));
    sim.run(1.0);
    const EnergyBreakdown b0 = sim.energyBreakdown();
    for (int k = 0; k < stops; ++k) {
      drive(sim, {0.6, 0.0}, 3.0);
      drive(sim, {0.0, 0.0}, 2.0);
    }
    drive(sim, {0.6, 0.0}, 12.0 - 3.0 * stops);  // the same distance, about: the rest at cruise speed
    const EnergyBreakdown b = sim.energyBreakdown() - b0;
    expectPartsAddUp(sim, b);
    return b;
  };
  const EnergyBreakdown one = run(1), three = run(3);
  print("one stop", one);
  print("three stops", three);
  const double kinetic = 0.5 * (82.0 + 3 * 18.5) * 0.36;
  EXPECT_GT(one.braking_j.sum(), 0.02 * kinetic);
  EXPECT_LT(one.braking_j.sum(), 0.5 * kinetic);  // the idle draw and copper loss took more than half
  EXPECT_NEAR(three.braking_j.sum(), 3.0 * one.braking_j.sum(), 0.05 * 3.0 * one.braking_j.sum());
}

// The turning share: ~0 straight (also with the load off-centre), the differential mode of the
// kinetic model's torques in a steady circle, most of the energy when spinning in place.
TEST(EnergyBreakdown, TurningShareIsZeroStraightAndTheDifferentialModeInATurn) {
  const VehicleSpec& v = cfg().vehicle("table2_sgv");
  {
    SgvSimulator sim(cfg(), params(), v, nullptr, {});
    sim.setLoads(containers(-0.1, -0.2, 4));
    drive(sim, {0.6, 0.0}, 3.0);
    const EnergyBreakdown b0 = sim.energyBreakdown();
    drive(sim, {0.6, 0.0}, 5.0);
    const EnergyBreakdown b = sim.energyBreakdown() - b0;
    print("straight, load 0.2 m right", b);
    EXPECT_LT(std::abs(b.turningShare()), 0.005);
  }
  {
    SgvSimulator sim(cfg(), params(), v, nullptr, {});
    sim.setLoads(containers(0.2, 0.0));
    const BodyVelocity circle{0.5, 0.4};
    drive(sim, circle, 5.0);
    const EnergyBreakdown b0 = sim.energyBreakdown();
    drive(sim, circle, 5.0);
    const EnergyBreakdown b = sim.energyBreakdown() - b0;
    print("circle of 1.25 m radius at 0.5 m/s", b);
    expectPartsAddUp(sim, b);
    const LoadedVehicle& lv = sim.loadedVehicle();
    const KineticModel model(lv.inertial, v.drive, Resistance::fromStaticLoads(cfg().resistance, v, lv.inertial));
    const PowerModel power(cfg().power_model, cfg().motor);
    const WheelPair tau = model.inverse(circle, {0.0, 0.0}), phi = wheelSpeeds(circle, v.drive);
    const double predicted_w = power.motorPowerW(tau.right, phi.right) + power.motorPowerW(tau.left, phi.left) -
                               2.0 * power.motorPowerW(0.5 * (tau.right + tau.left), 0.5 * (phi.right + phi.left));
    std::cout << "  model: turning " << predicted_w * 5.0 << " J (torques " << tau.right << ", " << tau.left << " N·m)\n";
    EXPECT_GT(b.turningShare(), 0.05);
    EXPECT_NEAR(b.turning_j, predicted_w * 5.0, 0.05 * predicted_w * 5.0);
  }
  {
    SgvSimulator sim(cfg(), params(), v, nullptr, {});
    sim.setLoads(containers(0.2, 0.0));
    drive(sim, {0.0, 0.8}, 3.0);
    const EnergyBreakdown b0 = sim.energyBreakdown();
    drive(sim, {0.0, 0.8}, 4.0);
    const EnergyBreakdown b = sim.energyBreakdown() - b0;
    print("spin in place at 0.8 rad/s", b);
    expectPartsAddUp(sim, b);
    EXPECT_GT(b.turning_j, 0.5 * (b.total_j - b.idle_j.sum()));  // all but idle is turning
  }
}

// (b) A route with turns: section a of the warehouse with its Table 2 load (150 kg, CoM_g
// (20, 10) cm) at 0.6 m/s, pure pursuit through its waypoints.
TEST(EnergyBreakdown, PartsAddUpOnARouteWithTurns) {
  const Scenario sc = loadScenario(scenarioPath("warehouse"), cfg());
  auto map = std::make_shared<const OccupancyMap>(OccupancyMap::load(sc.map_path));
  SgvSimulator sim(cfg(), params(), cfg().vehicle(sc.vehicle), map, {});
  sim.reset(sc.start);
  sim.setLoads(sc.sections[0].loads);
  PurePursuit follower(sc.start, sc.sections[0].waypoints, 0.6);
  for (int k = 0; k < 60000 && !follower.done(sim.groundTruth().pose, 0.05); ++k) {
    if (k % 50 == 0) sim.commandVelocity(follower.command(sim.groundTruth().pose));
    sim.step();
  }
  drive(sim, {0.0, 0.0}, 2.0);
  ASSERT_EQ(sim.collisions().events, 0);
  const EnergyBreakdown b = sim.energyBreakdown();
  print("warehouse section a, pure pursuit at 0.6 m/s", b);
  expectPartsAddUp(sim, b);
  EXPECT_GT(b.turningShare(), 0.01);
  EXPECT_GT(b.braking_j.sum(), 0.0);
}

// (c) A loaded run with the load off-centre (4 containers 0.2 m right and 0.1 m back, 156 kg):
// accelerate, turn left and right, stop. The wheel rolling splits as the static normal loads do.
TEST(EnergyBreakdown, PartsAddUpWithTheLoadOffCentre) {
  const VehicleSpec& v = cfg().vehicle("table2_sgv");
  SgvSimulator sim(cfg(), params(), v, nullptr, {});
  sim.setLoads(containers(-0.1, -0.2, 4));
  sim.run(1.0);
  const EnergyBreakdown b0 = sim.energyBreakdown();
  drive(sim, {0.6, 0.0}, 3.0);
  const EnergyBreakdown s0 = sim.energyBreakdown();
  drive(sim, {0.6, 0.0}, 4.0);
  const EnergyBreakdown straight = sim.energyBreakdown() - s0;
  drive(sim, {0.5, 0.5}, 4.0);
  drive(sim, {0.5, -0.5}, 4.0);
  drive(sim, {0.0, 0.0}, 3.0);
  const EnergyBreakdown b = sim.energyBreakdown() - b0;
  print("off-centre load, straight, turns, stop", b);
  expectPartsAddUp(sim, b);
  const LoadedVehicle& lv = sim.loadedVehicle();
  const SupportLoads n = staticSupportLoads(v, lv.inertial.mass_kg, lv.inertial.com_x_m, lv.inertial.com_y_m,
                                            cfg().resistance.gravity_mps2);
  const double ratio = straight.wheel_rolling_j.right / straight.wheel_rolling_j.left;
  std::cout << "  straight: wheel rolling right/left " << ratio << ", static normal loads " << n.right_wheel_n / n.left_wheel_n
            << "\n";
  EXPECT_NEAR(ratio, n.right_wheel_n / n.left_wheel_n, 0.03 * ratio);
  EXPECT_GT(b.turningShare(), 0.02);
  EXPECT_NEAR(b.kinetic_j, 0.0, 0.05);
}

TEST(EnergyBreakdown, ResetClearsItAndThePaperModelIsNotItemised) {
  SgvSimulator sim(cfg(), params(), cfg().vehicle(), nullptr, {});
  drive(sim, {0.5, 0.3}, 2.0);
  EXPECT_GT(sim.energyBreakdown().total_j, 0.0);
  sim.reset(Pose2D{});
  const EnergyBreakdown zero = sim.energyBreakdown();
  EXPECT_EQ(zero.total_j, 0.0);
  EXPECT_EQ(zero.idle_j.sum() + zero.copper_j.sum() + zero.kinetic_j + zero.turning_j + zero.caster_rolling_j, 0.0);

  SgvConfig paper = cfg();
  paper.power_model = PowerModelKind::kPaper;
  SgvSimulator p(paper, params(), cfg().vehicle(), nullptr, {});
  drive(p, {0.0, 0.8}, 4.0);  // spinning in place: the torques have opposite signs
  const EnergyBreakdown b = p.energyBreakdown();
  EXPECT_FALSE(b.itemised);
  EXPECT_EQ(b.namedSumJ(), 0.0);
  EXPECT_EQ(b.residual_j, b.total_j);
  EXPECT_GT(b.turning_j, 0.0);  // V/K (|τ_r| + |τ_l| − |τ_r + τ_l|) > 0 with opposite torques
  EXPECT_LT(b.turning_j, b.total_j);
}

}  // namespace
}  // namespace edwa
