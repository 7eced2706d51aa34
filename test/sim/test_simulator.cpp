#include <cmath>
#include <cstring>
#include <iostream>

#include <gtest/gtest.h>

#include "../support/test_config.hpp"
#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/dynamics/kinetic_model.hpp"
#include "energy_dwa_local_planner/dynamics/rk4_integrator.hpp"
#include "energy_dwa_local_planner/dynamics/support_loads.hpp"
#include "energy_dwa_local_planner/map/occupancy_map.hpp"
#include "energy_dwa_local_planner/sim/pure_pursuit.hpp"
#include "energy_dwa_local_planner/map/scenario.hpp"
#include "energy_dwa_local_planner/sim/sgv_simulator.hpp"

namespace edwa {
namespace {

const SgvConfig& cfg() { return test::shippedConfig(); }

SimParams params(bool lidar = false) {
  SimParams p = loadSimParams(test::sourcePath("config/sim.yaml"));
  p.lidar.enabled = lidar;
  return p;
}

// Physics steps in `seconds` of simulated time at config/sim.yaml's step (the loops below count
// steps, so that they mean the same times whatever the step).
double stepS() {
  static const double h = params().physics.step_s;
  return h;
}
int steps(double seconds) { return static_cast<int>(std::lround(seconds / stepS())); }

std::vector<BoxLoad> containers(double x, double y, int n = 3) {
  std::vector<BoxLoad> out;
  for (int k = 0; k < n; ++k) out.push_back(cfg().load("table5_container", x, y, 0.09 + 0.18 * k));
  return out;
}

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST(Simulator, SameSeedAndInputsGiveBitIdenticalRuns) {
  const Scenario sc = loadScenario(scenarioPath("warehouse"), cfg());
  auto map = std::make_shared<const OccupancyMap>(OccupancyMap::load(sc.map_path));
  SimParams p = params(true);
  p.sensors.noise = NoiseType::kType1;
  const auto run = [&] {
    auto sim = std::make_unique<SgvSimulator>(cfg(), p, cfg().vehicle(sc.vehicle), map, sc.obstacles);
    sim->reset(sc.start);
    sim->setSection("a");
    sim->setLoads(sc.sections[0].loads);
    for (int k = 0; k < steps(3.0); ++k) {
      if (k % steps(0.05) == 0) sim->commandVelocity({0.5, 0.2 * std::sin(2.0 * k * stepS())});
      sim->step();
    }
    return sim;
  };
  const auto a = run();
  const auto b = run();
  const GroundTruth ga = a->groundTruth(), gb = b->groundTruth();
  EXPECT_TRUE(sameBits(ga.pose.x_m, gb.pose.x_m) && sameBits(ga.pose.y_m, gb.pose.y_m) &&
              sameBits(ga.pose.yaw_rad, gb.pose.yaw_rad));
  EXPECT_TRUE(sameBits(a->odometry().pose.x_m, b->odometry().pose.x_m));
  EXPECT_TRUE(sameBits(a->power().total_energy_j, b->power().total_energy_j));
  ASSERT_EQ(a->scan().ranges.size(), b->scan().ranges.size());
  EXPECT_EQ(0, std::memcmp(a->scan().ranges.data(), b->scan().ranges.data(), a->scan().ranges.size() * sizeof(float)));
  EXPECT_GT(ga.pose.x_m, sc.start.x_m + 1.0);  // it did move
}

TEST(Simulator, ResetToAPoseInAWallIsRefusedAndTheRunGoesOn) {
  const Scenario sc = loadScenario(scenarioPath("obstacle"), cfg());
  auto map = std::make_shared<const OccupancyMap>(OccupancyMap::load(sc.map_path));
  SgvSimulator sim(cfg(), params(), cfg().vehicle(sc.vehicle), map, {});
  sim.reset(sc.start);
  sim.commandVelocity({0.4, 0.0});
  sim.run(1.0);
  const double x = sim.groundTruth().pose.x_m, t = sim.time();
  try {
    sim.reset({map->originX() - 5.0, 0.0, 0.0});  // was accepted: ODE "LCP internal error" later
    ADD_FAILURE() << "accepted a start off the map";
  } catch (const InvalidInput& err) {
    EXPECT_NE(std::string(err.what()).find("start pose = (" + formatNumber(map->originX() - 5.0) + ", 0, 0)"),
              std::string::npos) << err.what();
  }
  EXPECT_EQ(sim.time(), t);  // nothing changed
  EXPECT_EQ(sim.groundTruth().pose.x_m, x);
  sim.commandVelocity({0.4, 0.0});
  sim.run(0.5);
  EXPECT_GT(sim.groundTruth().pose.x_m, x + 0.05);
}

TEST(Simulator, StaticWheelLoadsMatchTheSupportModel) {
  SgvSimulator sim(cfg(), params(), cfg().vehicle(), nullptr, {});
  sim.setLoads(containers(0.3, -0.15));
  sim.run(1.0);
  const LoadedVehicle& lv = sim.loadedVehicle();
  const SupportLoads n = staticSupportLoads(cfg().vehicle(), lv.inertial.mass_kg, lv.inertial.com_x_m,
                                            lv.inertial.com_y_m, cfg().resistance.gravity_mps2);
  EXPECT_NEAR(sim.wheelNormalForce().right, n.right_wheel_n, 0.02 * n.right_wheel_n);
  EXPECT_NEAR(sim.wheelNormalForce().left, n.left_wheel_n, 0.02 * n.left_wheel_n);
  EXPECT_GT(sim.wheelNormalForce().right, sim.wheelNormalForce().left);  // load on the right
}

// Same loads and torques for 2 s in ODE and in eq. 6 (+ the static-split rolling resistance and
// drivetrain friction). They differ by what eq. 6 leaves out: the wheels' spin inertia (2 × 1 kg
// wheels, ~1 kg of equivalent mass), contact compliance and the dynamic load transfer.
TEST(Simulator, AgreesWithTheKineticModelWithinAFewPercent) {
  struct Case { double x, y; WheelPair tau; };
  for (const Case c : {Case{0.3, 0.15, {4.0, 3.0}}, Case{-0.2, -0.2, {2.0, 5.0}}, Case{0.0, 0.0, {-3.0, -3.0}}}) {
    SgvSimulator sim(cfg(), params(), cfg().vehicle(), nullptr, {});
    sim.setLoads(containers(c.x, c.y));
    sim.run(0.5);  // settle on the contacts
    const LoadedVehicle& lv = sim.loadedVehicle();
    const VehicleSpec& v = cfg().vehicle();
    const KineticModel model(lv.inertial, v.drive, Resistance::fromStaticLoads(cfg().resistance, v, lv.inertial));
    VehicleState s;
    sim.commandTorques(c.tau);
    double max_dv = 0.0, max_dw = 0.0;
    for (int k = 0; k < steps(2.0); ++k) {
      sim.step();
      s = rk4Step(model, s, c.tau, stepS());
      const GroundTruth g = sim.groundTruth();
      max_dv = std::max(max_dv, std::abs(g.velocity.v_mps - s.v_mps));
      max_dw = std::max(max_dw, std::abs(g.velocity.omega_rps - s.omega_rps));
    }
    const double v_end = std::abs(s.v_mps), w_end = std::abs(s.omega_rps);
    std::cout << "  ODE vs eq. 6, loads at (" << c.x << ", " << c.y << "), tau (" << c.tau.right << ", " << c.tau.left
              << "): max |dv| " << max_dv << " m/s (" << 100 * max_dv / v_end << " % of " << v_end
              << "), max |dw| " << max_dw << " rad/s (" << 100 * max_dw / std::max(w_end, 1e-9) << " % of " << w_end << ")\n";
    EXPECT_LT(max_dv, 0.02 * v_end + 0.002);
    EXPECT_LT(max_dw, 0.04 * w_end + 0.003);
  }
}

// Fig. 4 in ODE: equal torques, the CoM on the axis, to the left, to the right.
TEST(Simulator, Fig4EqualTorquesVeerTowardTheSideOfTheCom) {
  double y_end[3], yaw_end[3];
  const double side[3] = {0.0, 0.2, -0.2};
  for (int c = 0; c < 3; ++c) {
    SgvSimulator sim(cfg(), params(), cfg().vehicle("table2_sgv"), nullptr, {});
    sim.setLoads(containers(0.3, side[c], 4));  // 156 kg, r_y = 0, ±0.095 m
    sim.run(0.5);
    sim.commandTorques({6.0, 6.0});
    sim.run(4.0);
    y_end[c] = sim.groundTruth().pose.y_m;
    yaw_end[c] = sim.groundTruth().pose.yaw_rad;
    std::cout << "  Fig. 4 in ODE, load y " << side[c] << " m: end pose (" << sim.groundTruth().pose.x_m << ", "
              << y_end[c] << ") m, " << yaw_end[c] * 180 / M_PI << " deg\n";
    EXPECT_GT(sim.groundTruth().pose.x_m, 2.0);
  }
  EXPECT_LT(std::abs(y_end[0]), 0.01);
  EXPECT_LT(std::abs(yaw_end[0]), 0.01);
  EXPECT_GT(y_end[1], 0.1);
  EXPECT_GT(yaw_end[1], 0.1);
  EXPECT_LT(y_end[2], -0.1);
  EXPECT_NEAR(y_end[2], -y_end[1], 0.05 * std::abs(y_end[1]));  // a mirror image
  EXPECT_NEAR(yaw_end[2], -yaw_end[1], 0.05 * std::abs(yaw_end[1]));
}

// Fig. 5 in ODE: the adaptive sliding-mode controller holding a straight line while accelerating
// with the CoM right of the axis gives more torque on the right motor, by the amount the model
// gives: eq. 6's −m r_y v̇ r / b plus the rolling-resistance split of the heavier right side,
// evaluated at the motion the controller actually produced (v̇ and ω̇ over each 20 ms period).
TEST(Simulator, Fig5ClosedLoopStraightLineNeedsMoreRightTorque) {
  const VehicleSpec& v = cfg().vehicle("table2_sgv");
  SgvSimulator sim(cfg(), params(), v, nullptr, {});
  sim.setLoads(containers(0.2, -0.2, 4));
  sim.run(0.5);
  const LoadedVehicle& lv = sim.loadedVehicle();
  const KineticModel model(lv.inertial, v.drive, Resistance::fromStaticLoads(cfg().resistance, v, lv.inertial));
  double gap = 0.0, predicted = 0.0, v_dot_mean = 0.0, eq6_only = 0.0;
  int periods = 0;
  BodyVelocity before = sim.groundTruth().velocity;
  for (int period = 0; period < 45; ++period) {  // the reference ramps at 1 m/s² to 1 m/s
    sim.commandVelocity({1.0, 0.0});
    sim.run(0.02);  // one controller period: the torque is held
    const BodyVelocity after = sim.groundTruth().velocity;
    if (period >= 15) {
      const BodyAcceleration a{(after.v_mps - before.v_mps) / 0.02, (after.omega_rps - before.omega_rps) / 0.02};
      const BodyVelocity mid{0.5 * (after.v_mps + before.v_mps), 0.5 * (after.omega_rps + before.omega_rps)};
      const WheelPair tau = model.inverse(mid, a);
      gap += sim.appliedTorque().right - sim.appliedTorque().left;
      predicted += tau.right - tau.left;
      v_dot_mean += a.v_dot_mps2;
      eq6_only += -lv.inertial.mass_kg * lv.inertial.com_y_m * a.v_dot_mps2 * v.drive.wheel_radius_m / v.drive.half_track_m;
      ++periods;
    }
    before = after;
  }
  gap /= periods, predicted /= periods, v_dot_mean /= periods, eq6_only /= periods;
  std::cout << "  Fig. 5 in ODE: mean tau_r - tau_l " << gap << " N·m while accelerating at " << v_dot_mean
            << " m/s^2; model at the same motion " << predicted << " N·m (eq. 6's -m r_y v_dot r/b alone "
            << eq6_only << "); m " << lv.inertial.mass_kg << " kg, r_y " << lv.inertial.com_y_m << " m\n";
  EXPECT_GT(gap, 1.0);
  EXPECT_GT(v_dot_mean, 0.8);
  EXPECT_NEAR(gap, predicted, 0.1 * predicted);
  EXPECT_LT(std::abs(sim.groundTruth().pose.yaw_rad), 0.05);
}

// The velocity loop at the limits with the heaviest load of the worlds it does not know about
// (table2_sgv with four containers, 74 kg, the controller starting from the unloaded vehicle):
// ramping to max_vel_x and turning in place at max_vel_theta, the SGV runs past the command by no
// more than ControllerOvershoot, and settles on it. (With the friction adapting at 0.5, the viscous
// terms took up the load's mass on the ramp: 0.885 m/s for 0.8.)
TEST(Simulator, ControllerOvershootAtTheLimitsIsWithinTheTolerance) {
  for (const BodyVelocity& command : {BodyVelocity{0.8, 0.0}, BodyVelocity{0.0, 1.0}, BodyVelocity{0.8, 0.5}}) {
    SgvSimulator sim(cfg(), params(), cfg().vehicle("table2_sgv"), nullptr, {});
    sim.setLoads(containers(0.2, -0.1, 4));
    sim.run(0.5);
    sim.resetSpeedPeaks();
    for (int period = 0; period < 200; ++period) {  // 4 s: the 1 m/s² ramp takes 0.8 s
      sim.commandVelocity(command);
      sim.run(0.02);
    }
    const SpeedPeaks peaks = sim.speedPeaks();
    const BodyVelocity u = sim.groundTruth().velocity;
    std::cout << "  command (" << command.v_mps << ", " << command.omega_rps << "): peak v " << peaks.v_mps << " m/s, omega "
              << peaks.omega_rps << " rad/s; after 4 s (" << u.v_mps << ", " << u.omega_rps << ")\n";
    EXPECT_EQ(peaks.command_v_mps, command.v_mps);
    EXPECT_EQ(peaks.command_omega_rps, command.omega_rps);
    EXPECT_LE(peaks.v_mps, command.v_mps + ControllerOvershoot::v_mps);
    EXPECT_LE(peaks.omega_rps, command.omega_rps + ControllerOvershoot::omega_rps);
    EXPECT_NEAR(u.v_mps, command.v_mps, 0.005);
    EXPECT_NEAR(u.omega_rps, command.omega_rps, 0.005);
  }
}

TEST(Simulator, StaleCommandBringsAControlledStop) {
  SgvSimulator sim(cfg(), params(), cfg().vehicle(), nullptr, {});
  sim.commandVelocity({0.8, 0.0});
  sim.run(1.5);
  EXPECT_NEAR(sim.groundTruth().velocity.v_mps, 0.0, 0.05);  // stopped after the 0.5 s timeout
  for (int k = 0; k < steps(1.5); ++k) {
    if (k % steps(0.1) == 0) sim.commandVelocity({0.8, 0.0});
    sim.step();
  }
  EXPECT_NEAR(sim.groundTruth().velocity.v_mps, 0.8, 0.03);
  // No more commands: the reference ramps down at the acceleration limit, not a jolt.
  sim.run(0.6);
  const double v_at = sim.groundTruth().velocity.v_mps;
  EXPECT_GT(v_at, 0.5);
  sim.run(1.0);
  EXPECT_NEAR(sim.groundTruth().velocity.v_mps, 0.0, 0.03);
}

TEST(Simulator, NonFiniteCommandsAreIgnoredAndCounted) {
  SgvSimulator sim(cfg(), params(), cfg().vehicle(), nullptr, {});
  EXPECT_TRUE(sim.commandVelocity({0.5, 0.0}));
  EXPECT_FALSE(sim.commandVelocity({NAN, 0.0}));
  EXPECT_FALSE(sim.commandVelocity({0.2, INFINITY}));
  EXPECT_EQ(sim.ignoredCommands(), 2u);
  sim.run(0.4);
  EXPECT_GT(sim.groundTruth().velocity.v_mps, 0.3);  // still following the last good command
}

TEST(Simulator, InvalidLoadsAreRejectedAndChangeNothing) {
  SgvSimulator sim(cfg(), params(), cfg().vehicle(), nullptr, {});
  sim.setLoads(containers(0.3, 0.15));
  const double mass = sim.loadedVehicle().inertial.mass_kg;
  std::vector<BoxLoad> bad = containers(0.3, 0.15);
  bad[1].x_m = 0.75;  // off the deck
  try {
    sim.setLoads(bad);
    FAIL() << "expected InvalidInput";
  } catch (const InvalidInput& err) {
    EXPECT_NE(std::string(err.what()).find("loads[1].x_m = 0.75"), std::string::npos) << err.what();
  }
  EXPECT_DOUBLE_EQ(sim.loadedVehicle().inertial.mass_kg, mass);
  EXPECT_EQ(sim.loads().size(), 3u);
  std::vector<BoxLoad> overlap = containers(0.3, 0.15, 1);
  overlap.push_back(overlap[0]);
  EXPECT_THROW(sim.setLoads(overlap), InvalidInput);
  sim.setLoads({});
  EXPECT_DOUBLE_EQ(sim.loadedVehicle().inertial.mass_kg, 82.0);
}

TEST(Simulator, DrivingIntoAWallCountsOneCollision) {
  const Scenario sc = loadScenario(scenarioPath("obstacle"), cfg());
  auto map = std::make_shared<const OccupancyMap>(OccupancyMap::load(sc.map_path));
  std::vector<Obstacle> obstacles = sc.obstacles;
  obstacles[0].sections = {"a"};  // present on section a only
  SgvSimulator sim(cfg(), params(), cfg().vehicle(), map, obstacles);
  sim.reset(sc.start);
  sim.setSection("a");
  for (int k = 0; k < steps(15.0) && sim.collisions().events == 0; ++k) {
    if (k % steps(0.05) == 0) sim.commandVelocity({0.5, 0.0});  // straight into the unexpected box
    sim.step();
  }
  EXPECT_EQ(sim.collisions().events, 1);
  const Obstacle& box = sc.obstacles[0];
  EXPECT_NEAR(sim.groundTruth().pose.x_m, box.x_m - 0.5 * box.length_m - 0.5 * 1.65, 0.1);
  // Off that section the box is gone; a fresh run drives past it.
  sim.reset(sc.start);
  sim.setSection("b");
  for (int k = 0; k < steps(20.0); ++k) {
    if (k % steps(0.05) == 0) sim.commandVelocity({0.5, 0.0});
    sim.step();
  }
  EXPECT_EQ(sim.collisions().events, 0);
  EXPECT_GT(sim.groundTruth().pose.x_m, box.x_m);
}

// The grid broad phase against ODE's dSpaceCollide2 (issue 15): runs that scrape along walls,
// push into obstacles and into the warehouse's corner (the body against two wall boxes at once)
// give the same bits either way.
TEST(Simulator, IndexedBroadPhaseGivesOdesContactsBitForBit) {
  struct World { const char* name; BodyVelocity command; double seconds; bool corner; };
  for (const World w : {World{"obstacle", {0.8, 0.0}, 12.0, false}, World{"obstacle", {0.6, 0.5}, 15.0, false},
                        World{"warehouse", {0.9, -0.35}, 20.0, false}, World{"corridor", {0.7, 0.25}, 20.0, false},
                        World{"warehouse", {0.5, 0.05}, 8.0, true}}) {
    const Scenario sc = loadScenario(scenarioPath(w.name), cfg());
    auto map = std::make_shared<const OccupancyMap>(OccupancyMap::load(sc.map_path));
    const auto run = [&](bool indexed) {
      auto sim = std::make_unique<SgvSimulator>(cfg(), params(), cfg().vehicle(sc.vehicle), map, sc.obstacles);
      sim->setIndexedBroadPhase(indexed);
      // (the corner: the hall's walls are 0.25 m thick, the body faces (0.25, 0.25) m)
      sim->reset(w.corner ? Pose2D{1.6, 1.6, -0.75 * M_PI} : sc.start);
      sim->setSection(sc.sections[0].name);
      sim->setLoads(sc.sections[0].loads);
      std::vector<double> trace;
      for (int k = 0; k < steps(w.seconds); ++k) {
        if (k % steps(0.05) == 0) sim->commandVelocity(w.command);
        sim->step();
        if (k % steps(0.1) == 0) {
          const GroundTruth g = sim->groundTruth();
          for (const double x : {g.pose.x_m, g.pose.y_m, g.pose.yaw_rad, g.velocity.v_mps, g.velocity.omega_rps,
                                 sim->wheelNormalForce().right, sim->wheelNormalForce().left, sim->power().total_energy_j})
            trace.push_back(x);
        }
      }
      return std::make_pair(trace, sim->collisions().events);
    };
    const auto [indexed, indexed_events] = run(true);
    const auto [ode, ode_events] = run(false);
    std::cout << "  " << w.name << ", (" << w.command.v_mps << ", " << w.command.omega_rps << "): " << ode_events
              << " collision(s)\n";
    EXPECT_GE(ode_events, 1) << w.name;  // it did meet something
    EXPECT_EQ(indexed_events, ode_events) << w.name;
    ASSERT_EQ(indexed.size(), ode.size());
    EXPECT_EQ(0, std::memcmp(indexed.data(), ode.data(), indexed.size() * sizeof(double))) << w.name;
  }
}

TEST(Simulator, TheBodyNotTheWheelsMeetsObstacles) {
  // Passing the box 5 cm off the body's side: the wheel's contact sphere (radius r at b = W/2)
  // would reach 5 cm into the box; only the body box, the planners' footprint, may touch it.
  const Scenario sc = loadScenario(scenarioPath("obstacle"), cfg());
  auto map = std::make_shared<const OccupancyMap>(OccupancyMap::load(sc.map_path));
  std::vector<Obstacle> obstacles = sc.obstacles;
  obstacles[0].sections = {"a"};
  const Obstacle& box = obstacles[0];
  const VehicleSpec& v = cfg().vehicle();
  ASSERT_GT(v.drive.half_track_m + v.drive.wheel_radius_m, 0.5 * v.body_width_m + 0.05);
  SgvSimulator sim(cfg(), params(), v, map, obstacles);
  const double y = box.y_m - 0.5 * box.width_m - 0.5 * v.body_width_m - 0.05;
  sim.reset({box.x_m - 2.0, y, 0.0});
  sim.setSection("a");
  for (int k = 0; k < steps(12.0); ++k) {
    if (k % steps(0.05) == 0) sim.commandVelocity({0.5, 0.0});
    sim.step();
  }
  EXPECT_EQ(sim.collisions().events, 0);
  EXPECT_GT(sim.groundTruth().pose.x_m, box.x_m + 1.5);
  EXPECT_NEAR(sim.groundTruth().pose.y_m, y, 0.02);
}

TEST(Simulator, LidarMeasuresTheDistanceToWallsAndObstacles) {
  const Scenario sc = loadScenario(scenarioPath("obstacle"), cfg());
  auto map = std::make_shared<const OccupancyMap>(OccupancyMap::load(sc.map_path));
  SimParams p = params(true);
  p.lidar.noise_std_m = 0.0;
  SgvSimulator sim(cfg(), p, cfg().vehicle(), map, sc.obstacles);
  sim.reset(sc.start);
  sim.setSection("a");
  sim.run(0.2);
  ASSERT_GE(sim.scanSequence(), 1u);
  const LaserScanData& scan = sim.scan();
  ASSERT_EQ(static_cast<int>(scan.ranges.size()), p.lidar.rays);
  const GroundTruth g = sim.groundTruth();
  const Obstacle& box = sc.obstacles[0];
  // Straight ahead: the near face of the box, from the lidar at x + 0.8 m.
  const float ahead = scan.ranges[scan.ranges.size() / 2];
  EXPECT_NEAR(ahead, box.x_m - 0.5 * box.length_m - (g.pose.x_m + p.lidar.x_m), 0.06);
  // To the left (+90°): the hall's wall, a free 2.5 m or so away.
  const int left = static_cast<int>(std::lround((M_PI / 2 - scan.angle_min_rad) / scan.angle_increment_rad));
  const double wall_y = [&] {
    double y = g.pose.y_m;
    while (!map->occupiedAt(g.pose.x_m + p.lidar.x_m, y)) y += 0.01;
    return y;
  }();
  EXPECT_NEAR(scan.ranges[left], wall_y - g.pose.y_m, 0.06);
}

TEST(Simulator, RunawayStateStopsTheRunNamingTheBody) {
  SgvConfig strong = cfg();
  strong.motor.torque_limit_nm = 1e4;  // the most physical_ranges.hpp allows
  SgvSimulator sim(strong, params(), strong.vehicle(), nullptr, {});
  sim.commandTorques({1e4, -1e4});
  try {
    sim.run(1.0);
    FAIL() << "expected SimulationDiverged";
  } catch (const SimulationDiverged& err) {
    EXPECT_NE(std::string(err.what()).find("body '"), std::string::npos) << err.what();
    EXPECT_LT(sim.time(), 0.05);  // caught within a few steps, not at the end
  }
}

// Energy sanity (DESIGN.md §4.3): section a of the warehouse at a steady 0.6 m/s with its Table 2
// load costs the same order per metre as the paper's Table 2 (1521 J / 15.5 m = 98 J/m).
TEST(Simulator, SectionAAtSteadySpeedCostsAboutAHundredJoulesPerMetre) {
  const Scenario sc = loadScenario(scenarioPath("warehouse"), cfg());
  auto map = std::make_shared<const OccupancyMap>(OccupancyMap::load(sc.map_path));
  SgvSimulator sim(cfg(), params(), cfg().vehicle(sc.vehicle), map, {});
  sim.reset(sc.start);
  sim.setLoads(sc.sections[0].loads);
  PurePursuit follower(sc.start, sc.sections[0].waypoints, 0.6);
  double distance = 0.0;
  Pose2D last = sim.groundTruth().pose;
  for (int k = 0; k < steps(60.0) && !follower.done(sim.groundTruth().pose, 0.05); ++k) {
    if (k % steps(0.05) == 0) sim.commandVelocity(follower.command(sim.groundTruth().pose));
    sim.step();
    const Pose2D now = sim.groundTruth().pose;
    distance += std::hypot(now.x_m - last.x_m, now.y_m - last.y_m);
    last = now;
  }
  const double j_per_m = sim.power().total_energy_j / distance;
  std::cout << "  section a at 0.6 m/s: " << sim.power().total_energy_j << " J over " << distance << " m in "
            << sim.time() << " s = " << j_per_m << " J/m (paper Table 2, general DWA: 98 J/m)\n";
  EXPECT_NEAR(distance, follower.lengthM(), 0.5);
  EXPECT_GT(j_per_m, 60.0);
  EXPECT_LT(j_per_m, 150.0);
  EXPECT_EQ(sim.collisions().events, 0);
}

}  // namespace
}  // namespace edwa
