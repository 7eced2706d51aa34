// The energy floor (issue 12, item 2): the speed profile against a hand computation on a straight,
// the floor against trajectories built by hand, round an obstacle, with heavier loads, and below
// what the simulator measures when the planner drives the section.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "../support/floor_fixtures.hpp"
#include "../support/test_config.hpp"
#include "energy_dwa_local_planner/dynamics/kinematics.hpp"
#include "energy_dwa_local_planner/dynamics/support_loads.hpp"
#include "energy_dwa_local_planner/floor/energy_floor.hpp"
#include "energy_dwa_local_planner/mission/mission_runner.hpp"
#include "energy_dwa_local_planner/sim/sim_params.hpp"

namespace edwa {
namespace {

using test::box;
using test::oneSection;
using test::room;
using test::shippedPlanner;

// --- the speed profile on a straight, by hand --------------------------------------------------

// With copper loss and drivetrain friction off, a straight's least energy has a closed form: the
// power is P = F_m v + 2 P_idle (F_m the motors' force), so accelerating at acc_lim_x costs least
// (the kinetic energy is the same, the idle time shortest), and stopping costs nothing while the
// motors can brake with zero power: F_m = −2 P_idle / v, a deceleration (F_res + 2 P_idle / v)/m
// that covers the most ground for free; from the speed v* where that reaches acc_lim_x, braking
// at the limit costs P_idle v* / acc_lim_x. Cruising costs F_res + 2 P_idle / max_vel_x per metre.
TEST(SpeedProfile, StraightMatchesTheHandComputationWithoutCopperLossAndFriction) {
  SgvConfig sgv = test::shippedConfig();
  sgv.motor.winding_resistance_ohm = 0.0;
  sgv.resistance.viscous_nm_s_per_rad = 0.0;
  sgv.resistance.coulomb_nm = 0.0;
  const PlannerParams& planner = shippedPlanner();
  const double L = 12.0;
  // Table 2's SGV with its CoM at P and the load on the centre line: no torque difference.
  const Scenario sc = oneSection({2.0, 3.0, 0.0}, {2.0 + L, 3.0, 0.0}, {box(60.0, 0.2, 0.0)}, {}, "table2_sgv");
  const EnergyFloor floor(sgv, planner, sc, FloorOptions{}, room(20.0, 6.0));
  const FloorProfile p = floor.profile(0, {PathPiece::drive(L, 0.0, 0.0)}, ProfileObjective::kEnergy);
  ASSERT_TRUE(p.ok) << p.reason;

  const VehicleSpec& vehicle = sgv.vehicle("table2_sgv");
  const LoadedVehicle lv = composeLoads(vehicle, sc.sections[0].loads);
  const double m = lv.inertial.mass_kg, g = sgv.resistance.gravity_mps2;
  const SupportLoads n = staticSupportLoads(vehicle, m, lv.inertial.com_x_m, lv.inertial.com_y_m, g);
  double caster_n = 0.0;
  for (double c : n.caster_n) caster_n += c;
  const double F = sgv.resistance.wheel_rolling_coeff * (n.right_wheel_n + n.left_wheel_n) +
                   sgv.resistance.caster_rolling_coeff * caster_n;  // rolling resistance, N
  const double P = sgv.motor.idle_power_w, v = planner.max_vel_x, a = planner.acc_lim_x;
  const double cruise = F + 2.0 * P / v;                              // J/m
  const double d_acc = v * v / (2.0 * a);
  const double e_acc = 0.5 * m * v * v + F * d_acc + 2.0 * P * v / a;  // kinetic energy + resistance + idle
  const double v_star = 2.0 * P / (m * a - F);
  ASSERT_GT(v_star, 0.0);
  ASSERT_LT(v_star, v);
  double d_free = 0.0;  // ∫ m v² / (F v + 2P) dv from v* to max_vel_x (Simpson)
  const int k = 2000;
  for (int i = 0; i <= k; ++i) {
    const double u = v_star + (v - v_star) * i / k;
    d_free += (i == 0 || i == k ? 1 : (i % 2 ? 4 : 2)) * m * u * u / (F * u + 2.0 * P);
  }
  d_free *= (v - v_star) / (3.0 * k);
  const double d_brake = v_star * v_star / (2.0 * a);
  const double e_brake = P * v_star / a;
  const double hand = e_acc + cruise * (L - d_acc - d_free - d_brake) + e_brake;
  std::printf("straight %.0f m, %.1f kg: DP %.2f J, hand %.2f J (cruise %.2f J/m, free stop over %.2f m)\n", L, m,
              p.energy_j, hand, cruise, d_free);
  // The DP's speed grid (0.01 m/s) cannot hold the exact profiles (DP above), and the smoothed
  // friction signs of the model take a little resistance away near rest (DP below): 0.5 %.
  EXPECT_NEAR(p.energy_j, hand, 0.005 * hand);
}

// With the shipped losses: every extra metre of straight costs the cruise energy per metre at
// max_vel_x; the profile beats the textbook one (full acceleration, cruise, full braking) and
// ends coasting, not braking.
TEST(SpeedProfile, StraightCostsTheCruiseEnergyPerMetreAndCoastsIntoTheStop) {
  const SgvConfig& sgv = test::shippedConfig();
  const PlannerParams& planner = shippedPlanner();
  const Scenario sc = oneSection({2.0, 3.0, 0.0}, {30.0, 3.0, 0.0}, {box(68.0, 0.44, 0.22)});
  const EnergyFloor floor(sgv, planner, sc, FloorOptions{}, room(34.0, 6.0));
  const SpeedProfiler prof = floor.profiler(0);
  const double cruise = prof.steadyPowerW({planner.max_vel_x, 0.0}) / planner.max_vel_x;
  const FloorProfile p10 = floor.profile(0, {PathPiece::drive(10.0, 0.0, 0.0)}, ProfileObjective::kEnergy);
  const FloorProfile p20 = floor.profile(0, {PathPiece::drive(20.0, 0.0, 0.0)}, ProfileObjective::kEnergy);
  ASSERT_TRUE(p10.ok && p20.ok);
  EXPECT_NEAR((p20.energy_j - p10.energy_j) / 10.0, cruise, 0.001 * cruise);

  // The textbook profile, integrated by hand in time (1 ms) through the same models.
  const double v = planner.max_vel_x, a = planner.acc_lim_x, L = 10.0;
  const double t_ramp = v / a, t_cruise = (L - v * t_ramp) / v;
  double textbook = 0.0;
  for (double t = 0.0005; t < 2 * t_ramp + t_cruise; t += 0.001) {
    const double acc = t < t_ramp ? a : (t < t_ramp + t_cruise ? 0.0 : -a);
    const double vel = t < t_ramp ? a * t : (t < t_ramp + t_cruise ? v : v - a * (t - t_ramp - t_cruise));
    const BodyVelocity u{vel, 0.0};
    textbook += prof.power().motorPowerW(prof.model().inverse(u, {acc, 0.0}), wheelSpeeds(u, prof.model().drive())).sum() * 0.001;
  }
  std::printf("10 m: floor %.1f J, textbook profile %.1f J, cruise %.2f J/m\n", p10.energy_j, textbook, cruise);
  EXPECT_LT(p10.energy_j, textbook - 10.0);
  // The stop: from the last sample at max_vel_x it slows over more than twice the distance
  // braking at acc_lim_x takes, with the motors' torque cut (coasting, then braking gently), so
  // the kinetic energy pays for the way: it draws less than cruising that far would, by more of
  // the kinetic energy at max_vel_x than the textbook stop's braking at the limit saves.
  const std::vector<double>& q = p10.profile.qdot;
  std::size_t last_cruise = q.size() - 1;
  while (last_cruise > 0 && q[last_cruise] < v - 1e-9) --last_cruise;
  const double d_stop = (q.size() - 1 - last_cruise) * floor.options().drive_step_m;
  const double e_stop = p10.profile.energy_j.back() - p10.profile.energy_j[last_cruise];
  double e_brake = 0.0;  // the textbook stop
  for (double t = 0.0005; t < t_ramp; t += 0.001) {
    const BodyVelocity u{v - a * t, 0.0};
    e_brake += prof.power().motorPowerW(prof.model().inverse(u, {-a, 0.0}), wheelSpeeds(u, prof.model().drive())).sum() * 0.001;
  }
  const double d_brake = v * v / (2.0 * a);
  const double kinetic = prof.model().kineticEnergy({v, 0.0});
  std::printf("stop: %.2f m for %.2f J (cruising that far: %.2f J); braking at the limit: %.2f m for %.2f J (%.2f J); "
              "kinetic energy %.2f J\n", d_stop, e_stop, cruise * d_stop, d_brake, e_brake, cruise * d_brake, kinetic);
  EXPECT_GT(d_stop, 2.0 * d_brake);
  EXPECT_GT(cruise * d_stop - e_stop, (cruise * d_brake - e_brake) + 0.1 * kinetic);
}

TEST(SpeedProfile, ConvergesAsItsGridIsRefined) {
  const SgvConfig& sgv = test::shippedConfig();
  const Scenario sc = oneSection({2.0, 3.0, 0.0}, {12.0, 3.0, 0.0}, {box(50.0, -0.2, 0.15)});
  std::vector<double> energy;
  for (double f : {2.0, 1.0, 0.5, 0.25}) {
    FloorOptions o;
    o.drive_step_m *= f;
    o.profile.speed_levels = static_cast<int>(std::lround(o.profile.speed_levels / f));
    const EnergyFloor floor(sgv, shippedPlanner(), sc, o, room(16.0, 6.0));
    // A path with a bend, so the yaw-rate limits take part.
    const FloorProfile p = floor.profile(0, {PathPiece::drive(3.0, 0.0, 0.0), PathPiece::drive(1.0, 0.0, 1.0),
                                             PathPiece::drive(1.0, 1.0, 0.0), PathPiece::drive(4.0, 0.0, 0.0)},
                                         ProfileObjective::kEnergy);
    ASSERT_TRUE(p.ok) << p.reason;
    energy.push_back(p.energy_j);
  }
  std::printf("profile grid 0.1 / 0.05 / 0.025 / 0.0125 m: %.2f %.2f %.2f %.2f J\n", energy[0], energy[1], energy[2], energy[3]);
  const double d1 = std::abs(energy[1] - energy[0]), d2 = std::abs(energy[2] - energy[1]), d3 = std::abs(energy[3] - energy[2]);
  EXPECT_LT(d3, 0.002 * energy[3]);
  EXPECT_LE(d3, d2 + 0.1);
  EXPECT_LE(d2, d1 + 0.1);
}

// --- the floor against trajectories built by hand ------------------------------------------------

// A feasible trajectory by hand: `pieces` from the start with a trapezoidal speed (acc_lim, cruise,
// brake at `brake`), integrated in time (1 ms) through the core's models; checks every limit.
double handEnergy(const EnergyFloor& floor, const std::vector<PathPiece>& pieces, double accel, double brake) {
  const SpeedProfiler prof = floor.profiler(0);
  const MotionLimits& lim = floor.limits();
  const std::vector<PathSample> s = samplePath(floor.scenario().start, pieces, 0.01, 0.01);
  std::vector<double> arc(s.size(), 0.0);
  for (std::size_t i = 1; i < s.size(); ++i) arc[i] = arc[i - 1] + s[i].dq;
  const double L = arc.back(), v = lim.max_vel_x_mps;
  const double t1 = v / accel, t3 = v / brake, d1 = 0.5 * v * t1, d3 = 0.5 * v * t3;
  EXPECT_GT(L, d1 + d3);
  const double t2 = (L - d1 - d3) / v;
  const auto kappaAt = [&](double sv) {
    const std::size_t i = std::min<std::size_t>(s.size() - 2, static_cast<std::size_t>(std::upper_bound(arc.begin(), arc.end(), sv) - arc.begin()) - 1);
    const double t = (sv - arc[i]) / (arc[i + 1] - arc[i]);
    return std::pair<double, double>{(1 - t) * s[i].drive_w + t * s[i + 1].drive_w, (s[i + 1].drive_w - s[i].drive_w) / (arc[i + 1] - arc[i])};
  };
  double e = 0.0;
  const double dt = 0.001;
  for (double t = 0.5 * dt; t < t1 + t2 + t3; t += dt) {
    double vel, acc, pos;
    if (t < t1) vel = accel * t, acc = accel, pos = 0.5 * accel * t * t;
    else if (t < t1 + t2) vel = v, acc = 0.0, pos = d1 + v * (t - t1);
    else vel = v - brake * (t - t1 - t2), acc = -brake, pos = d1 + v * t2 + v * (t - t1 - t2) - 0.5 * brake * (t - t1 - t2) * (t - t1 - t2);
    const auto [kappa, dkappa] = kappaAt(pos);
    const BodyVelocity u{vel, kappa * vel};
    const BodyAcceleration du{acc, dkappa * vel * vel + kappa * acc};
    EXPECT_LE(std::abs(u.omega_rps), lim.max_vel_theta_rps + 1e-9);
    EXPECT_LE(std::abs(du.omega_dot_rps2), lim.acc_lim_theta_rps2 + 1e-9);
    const WheelPair tau = prof.model().inverse(u, du);
    EXPECT_LE(std::max(std::abs(tau.right), std::abs(tau.left)), lim.torque_limit_nm);
    e += prof.power().motorPowerW(tau, wheelSpeeds(u, prof.model().drive())).sum() * dt;
  }
  return e;
}

TEST(EnergyFloor, NeverAboveAStraightRunBuiltByHand) {
  const Scenario sc = oneSection({2.0, 4.0, 0.0}, {14.0, 4.0, 0.0}, {box(68.0, 0.44, 0.22)});
  const EnergyFloor floor(test::shippedConfig(), shippedPlanner(), sc, FloorOptions{}, room(18.0, 8.0));
  const SectionFloor f = floor.solve(0);
  ASSERT_TRUE(f.ok) << f.reason;
  for (double a : {0.3, 0.5, 1.0}) {
    const double hand = handEnergy(floor, {PathPiece::drive(12.0, 0.0, 0.0)}, a, a);
    std::printf("straight 12 m: floor %.1f J (%.2f m, %.1f s), by hand at %.1f m/s² %.1f J\n", f.floor.energy_j,
                f.floor.length_m, f.floor.time_s, a, hand);
    EXPECT_LE(f.floor.energy_j, hand);
  }
  // The goal tolerance lets it stop up to 0.1 m short, no more.
  EXPECT_GT(f.floor.length_m, 12.0 - 0.1 - 1e-6);
  EXPECT_LE(f.floor.length_m, 12.05);
  EXPECT_LE(f.least_time.time_s, f.floor.time_s);
  EXPECT_GE(f.least_time.energy_j, f.floor.energy_j);
}

TEST(EnergyFloor, NeverAboveATurnBuiltByHand) {
  // Straight, a clothoid into a 1.6 m radius, the arc, a clothoid out (0.5 rad of the 90° in
  // the clothoids), straight: it ends heading +y; the goal is where it ends.
  const Pose2D start{2.0, 2.0, 0.0};
  const double k = 0.625, lc = 0.8, arc = (M_PI / 2 - k * lc) / k;
  const std::vector<PathPiece> hand_path{PathPiece::drive(3.0, 0.0, 0.0), PathPiece::drive(lc, 0.0, k),
                                         PathPiece::drive(arc, k, k), PathPiece::drive(lc, k, 0.0),
                                         PathPiece::drive(3.0, 0.0, 0.0)};
  Pose2D goal = endPose(start, hand_path, 0.01);
  ASSERT_NEAR(goal.yaw_rad, M_PI / 2, 1e-3);
  goal.yaw_rad = M_PI / 2;
  const Scenario sc = oneSection(start, goal, {box(43.0, 0.29, -0.15)});
  const EnergyFloor floor(test::shippedConfig(), shippedPlanner(), sc, FloorOptions{}, room(12.0, 12.0));
  const SectionFloor f = floor.solve(0);
  ASSERT_TRUE(f.ok) << f.reason;
  // The best profile along the hand-built path: the search's path is no worse.
  const FloorProfile on_hand_path = floor.profile(0, hand_path, ProfileObjective::kEnergy);
  ASSERT_TRUE(on_hand_path.ok) << on_hand_path.reason;
  EXPECT_LE(f.floor.energy_j, on_hand_path.energy_j);
  for (double a : {0.4, 1.0}) {
    const double hand = handEnergy(floor, hand_path, a, a);
    std::printf("90° turn: floor %.1f J (%.2f m, %.1f s); the hand-built path (%.2f m) with its best profile %.1f J, "
                "at %.1f m/s² %.1f J\n", f.floor.energy_j, f.floor.length_m, f.floor.time_s, drivenLengthM(hand_path),
                on_hand_path.energy_j, a, hand);
    EXPECT_LE(on_hand_path.energy_j, hand);
    EXPECT_LE(f.floor.energy_j, hand);
  }
}

// --- obstacles, loads -------------------------------------------------------------------------

// Whether the padded body at sample s overlaps the obstacle: its outline every 2 cm, and its
// middle line, against the obstacle's own geometry (not the search's grid).
bool bodyTouches(const Obstacle& o, const PathSample& s, double length_m, double width_m) {
  const double c = std::cos(s.yaw_rad), sn = std::sin(s.yaw_rad);
  const auto at = [&](double bx, double by) { return o.contains(s.x_m + c * bx - sn * by, s.y_m + sn * bx + c * by); };
  for (double bx = -0.5 * length_m; bx <= 0.5 * length_m + 1e-9; bx += 0.02)
    if (at(bx, 0.5 * width_m) || at(bx, -0.5 * width_m) || at(bx, 0.0)) return true;
  for (double by = -0.5 * width_m; by <= 0.5 * width_m + 1e-9; by += 0.02)
    if (at(0.5 * length_m, by) || at(-0.5 * length_m, by)) return true;
  return false;
}

TEST(EnergyFloor, GoesRoundAnObstacleOnTheLineAndPaysForIt) {
  const Pose2D start{2.0, 3.0, 0.0}, goal{14.0, 3.0, 0.0};
  const std::vector<BoxLoad> load{box(55.0, 0.3, 0.15)};
  Obstacle o;
  o.shape = Obstacle::Shape::kBox, o.x_m = 8.0, o.y_m = 3.0, o.length_m = 0.6, o.width_m = 0.8;
  const EnergyFloor clear(test::shippedConfig(), shippedPlanner(), oneSection(start, goal, load), FloorOptions{}, room(18.0, 6.0));
  const EnergyFloor blocked(test::shippedConfig(), shippedPlanner(), oneSection(start, goal, load, {o}), FloorOptions{},
                            room(18.0, 6.0));
  const SectionFloor a = clear.solve(0), b = blocked.solve(0);
  ASSERT_TRUE(a.ok) << a.reason;
  ASSERT_TRUE(b.ok) << b.reason;
  const auto maxOffset = [&](const FloorProfile& p) {
    double d = 0.0;
    for (const PathSample& s : p.samples) d = std::max(d, std::abs(s.y_m - 3.0));
    return d;
  };
  EXPECT_LT(maxOffset(a.floor), 0.1);
  // Round the box: the body (0.8 m wide) must clear its 0.8 m width, so P passes ≥ 0.8 m off the line.
  EXPECT_GT(maxOffset(b.floor), 0.8);
  const double body_l = blocked.vehicle().body_length_m, body_w = blocked.vehicle().body_width_m;
  for (const FloorProfile* p : {&b.floor, &b.least_time})
    for (const PathSample& s : p->samples) ASSERT_FALSE(bodyTouches(o, s, body_l, body_w)) << "at (" << s.x_m << ", " << s.y_m << ")";
  std::printf("clear: %.1f J %.2f m; round the box: %.1f J %.2f m\n", a.floor.energy_j, a.floor.length_m, b.floor.energy_j,
              b.floor.length_m);
  EXPECT_GT(b.floor.length_m, a.floor.length_m + 0.05);
  EXPECT_GT(b.floor.energy_j, a.floor.energy_j + 3.0);
  EXPECT_GT(b.least_time.time_s, a.least_time.time_s);
}

TEST(EnergyFloor, AHeavierLoadCostsMore) {
  const Pose2D start{2.0, 3.0, 0.0}, goal{12.0, 3.0, 0.0};
  double last = 0.0;
  for (double mass : {0.0, 40.0, 80.0, 120.0}) {
    const std::vector<BoxLoad> loads = mass > 0 ? std::vector<BoxLoad>{box(mass, 0.1, 0.05)} : std::vector<BoxLoad>{};
    const EnergyFloor floor(test::shippedConfig(), shippedPlanner(), oneSection(start, goal, loads), FloorOptions{}, room(16.0, 6.0));
    const SectionFloor f = floor.solve(0);
    ASSERT_TRUE(f.ok) << f.reason;
    std::printf("load %.0f kg: floor %.1f J\n", mass, f.floor.energy_j);
    EXPECT_GT(f.floor.energy_j, last + 10.0) << mass << " kg";
    last = f.floor.energy_j;
  }
}

TEST(EnergyFloor, TheWaypointRouteKeepsTheLoopThatFreeRoutingWouldSkip) {
  // A loop back to the start round a bench: with the waypoints as gates the floor drives it; with
  // only a via point half-way it still goes round; with neither, it is already at the goal.
  Scenario sc = oneSection({3.0, 1.4, 0.0}, {3.0, 1.4, 0.0}, {});
  sc.sections[0].waypoints = {{6.0, 1.4}, {9.5, 1.4}, {10.6, 3.5}, {9.5, 5.6}, {6.0, 5.6}, {2.5, 5.6}, {1.4, 3.5}, {3.0, 1.4}};
  sc.sections[0].via = {3};
  // the room of test_mission_runner: 12 × 7 m with a bench at x 3.5-8.5, y 3.3-3.7
  const double res = 0.05;
  const int w = 240, h = 140;
  std::vector<OccupancyMap::Cell> cells(w * h, OccupancyMap::Cell::kFree);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      const double x = (i + 0.5) * res, y = (j + 0.5) * res;
      if (x < 0.2 || y < 0.2 || x > 11.8 || y > 6.8 || (x > 3.5 && x < 8.5 && y > 3.3 && y < 3.7))
        cells[static_cast<std::size_t>(j) * w + i] = OccupancyMap::Cell::kOccupied;
    }
  const auto map = std::make_shared<const OccupancyMap>(w, h, res, 0.0, 0.0, std::move(cells));
  FloorOptions route, free;
  free.route = RouteConstraint::kFree;
  const SectionFloor a = EnergyFloor(test::shippedConfig(), shippedPlanner(), sc, route, map).solve(0);
  const SectionFloor b = EnergyFloor(test::shippedConfig(), shippedPlanner(), sc, free, map).solve(0);
  ASSERT_TRUE(a.ok) << a.reason;
  ASSERT_TRUE(b.ok) << b.reason;
  std::printf("loop: waypoints %.1f J %.2f m (%zu gates), via only %.1f J %.2f m\n", a.floor.energy_j, a.floor.length_m,
              a.gates, b.floor.energy_j, b.floor.length_m);
  EXPECT_EQ(a.gates, 7u);
  EXPECT_EQ(b.gates, 1u);
  EXPECT_GT(a.floor.length_m, 15.0);  // round the bench: ≥ 2 × 5 m + the ends
  EXPECT_GT(b.floor.length_m, 10.0);  // to (9.5, 5.6) and back
  EXPECT_GE(a.floor.energy_j, b.floor.energy_j - 1.0);
}

// --- against the simulator --------------------------------------------------------------------

TEST(EnergyFloor, IsBelowWhatTheSimulatorMeasuresForThePlannersRun) {
  // The obstacle world (paper Fig. 2): the energy-aware DWA with the estimated load, as
  // mission_bench runs it, and the floor of the same section.
  const SgvConfig& sgv = test::shippedConfig();
  const PlannerParams& planner = shippedPlanner();
  const Scenario sc = loadScenario(test::sourcePath("worlds/obstacle/scenario.yaml"), sgv);
  const MissionRunner runner(sgv, loadSimParams(test::sourcePath("config/sim.yaml")), planner, sc, MissionOptions{});
  const MissionResult e = runner.run({"E", planner.energy_scale, EnergyPredictor::kPhysics, LoadKnowledge::kEstimated}, 1);
  const MissionResult e0 = runner.run({"E0", 0.0, EnergyPredictor::kPhysics, LoadKnowledge::kNominal}, 1);
  ASSERT_TRUE(e.sections.at(0).success) << e.sections[0].reason;
  ASSERT_TRUE(e0.sections.at(0).success) << e0.sections[0].reason;
  const SectionFloor f = EnergyFloor(sgv, planner, sc, FloorOptions{}).solve(0);
  ASSERT_TRUE(f.ok) << f.reason;
  const SectionResult &m = e.sections[0], &m0 = e0.sections[0];
  std::printf("obstacle world: floor %.0f J %.1f s %.2f m; E %.0f J %.1f s %.2f m (floor %.1f %% below); "
              "E0 %.0f J %.1f s %.2f m (%.1f %% below); share of the avoidable energy E avoids %.0f %%\n",
              f.floor.energy_j, f.floor.time_s, f.floor.length_m, m.energy_j, m.time_s, m.distance_m,
              100 * (m.energy_j - f.floor.energy_j) / m.energy_j, m0.energy_j, m0.time_s, m0.distance_m,
              100 * (m0.energy_j - f.floor.energy_j) / m0.energy_j,
              100 * (m0.energy_j - m.energy_j) / (m0.energy_j - f.floor.energy_j));
  EXPECT_LT(f.floor.energy_j, m.energy_j);
  EXPECT_LT(f.floor.energy_j, m0.energy_j);
  EXPECT_LT(f.least_time.time_s, m.time_s);
  // And not absurdly far below: the planner drives the same aisle at the same top speed.
  EXPECT_GT(f.floor.energy_j, 0.7 * m.energy_j);
}

}  // namespace
}  // namespace edwa
