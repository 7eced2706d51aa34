// DwaPlanner as a whole: around obstacles, loads, limits, the goal, bad input, its cycle's time.
// Heap allocations of this binary are counted (support/allocation_counter.hpp): the planning
// cycle must make none.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <new>

#include <gtest/gtest.h>

#include "../support/allocation_counter.hpp"
#include "../support/planner_fixtures.hpp"
#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/dynamics/kinematics.hpp"
#include "energy_dwa_local_planner/dynamics/load_composition.hpp"
#include "energy_dwa_local_planner/planning/critic_registry.hpp"
#include "energy_dwa_local_planner/planning/energy_critic.hpp"
#include "energy_dwa_local_planner/planning/grid_distance.hpp"
#include "energy_dwa_local_planner/planning/local_grid.hpp"
#include "energy_dwa_local_planner/planning/progress_monitor.hpp"
#include "energy_dwa_local_planner/planning/torque_predictor_factory.hpp"
#include "energy_dwa_local_planner/planning/twirling_critic.hpp"
#include "energy_dwa_local_planner/sim/sim_params.hpp"
#include "energy_dwa_local_planner/map/scenario.hpp"
#include "energy_dwa_local_planner/sim/lidar.hpp"

namespace edwa {
namespace {

using namespace test;  // support/planner_fixtures.hpp: cfg, params, physics, Floor, straightPlan

// Drives the planner's own commands (ideal tracking, 20 Hz) until the goal or `cycles`; returns
// the lateral offset from the plan's line where the SGV passes `pass_x`.
double passOffset(DwaPlanner& planner, CostmapView& view, Pose2D pose, double pass_x, double line_y, int cycles) {
  BodyVelocity u{0.0, 0.0};
  double offset = 0.0;
  for (int c = 0; c < cycles && !planner.goalReached(); ++c) {
    view.update(pose.x_m, pose.y_m);
    const PlanningResult res = planner.computeVelocity(pose, u, view);
    u = res.ok() ? res.command : BodyVelocity{};
    const double dt = 0.05, mid = pose.yaw_rad + 0.5 * u.omega_rps * dt;
    const double x0 = pose.x_m;
    pose = {pose.x_m + u.v_mps * std::cos(mid) * dt, pose.y_m + u.v_mps * std::sin(mid) * dt, pose.yaw_rad + u.omega_rps * dt};
    if (x0 < pass_x && pose.x_m >= pass_x) offset = pose.y_m - line_y;
  }
  return offset;
}

// The paper's headline behaviour: passing an obstacle on the plan, the energy-aware DWA goes round
// on the side the load sits on (turning toward the loaded side is cheaper), and flips when the
// load moves to the other side. The world is symmetric about the plan, so only energy decides.
TEST(DwaPlanner, LeftOrRightAroundAnObstacleFollowsTheLoadsSide) {
  const double line = 3.025;  // a cell centre: the grids are symmetric about it
  for (const double side : {0.2, -0.2}) {
    Floor floor(14, 6.05);
    floor.box(6.0, 2.75, 6.6, 3.30);  // centred on the line
    PlannerParams p = params();
    p.vth_samples = 41;  // symmetric about ω = 0
    p.energy_scale = 0.3;
    DwaPlanner planner(p, cfg().vehicle("table2_sgv"), cfg(), physics());
    ASSERT_TRUE(planner.setPlan(straightPlan(0.5, 12.0, line), nullptr));
    planner.setLoad(composeLoads(cfg().vehicle("table2_sgv"), {BoxLoad{68, 0.4, 0.3, 0.25, 0.0, side, 0.125}}).inertial, true);
    const double offset = passOffset(planner, floor, {2.0, line, 0.0}, 6.3, line, 400);
    EXPECT_GT(std::copysign(1.0, side) * offset, 0.5) << "load at y = " << side << " m: passed at " << offset << " m";
    EXPECT_TRUE(planner.goalReached());
  }
}

// Each rejection is booked to the critic that made it: at full speed 0.18 m short of a wall (the
// body reaches 0.825 m ahead of base_link), with dwa_local_planner's one-period window, every
// candidate hits it, all rejected by the obstacle critic, and the monitor's reason says so.
TEST(DwaPlanner, CountsTheCandidatesEachCriticRejected) {
  Floor floor(14, 6.05);
  floor.box(3.0, 1.0, 3.3, 5.0);
  PlannerParams p = params();
  p.use_dwa = true;
  DwaPlanner planner(p, cfg().vehicle("table2_sgv"), cfg(), physics());
  ASSERT_TRUE(planner.setPlan(straightPlan(0.5, 12.0, 3.0), nullptr));
  const PlanningResult r = planner.computeVelocity({2.0, 3.0, 0.0}, {0.8, 0.0}, floor);
  ASSERT_EQ(r.status, PlannerStatus::kNoValidTrajectory);
  ASSERT_GT(r.n_critics, 2);
  int total = 0, obstacle = -1;
  for (int i = 0; i < r.n_critics; ++i) {
    total += r.rejected_by[i];
    if (std::string(r.critics[i]) == "obstacle") obstacle = r.rejected_by[i];
  }
  const int batch = planner.rollouts().batch;
  EXPECT_EQ(total, batch);
  EXPECT_EQ(obstacle, batch);
  ProgressMonitor monitor(params());
  const ProgressVerdict& v = monitor.update(0.0, {2.0, 3.0, 0.0}, 10.0, r, batch);
  EXPECT_NE(v.reason.find("(rejected by obstacle " + std::to_string(batch) + ")"), std::string::npos) << v.reason;
}

// The time of critic `name`'s stage in the planner's last cycle (negative: it did not run).
float criticStageMs(const DwaPlanner& planner, const std::string& name) {
  const std::vector<std::string>& names = planner.stageNames();
  const auto it = std::find(names.begin(), names.end(), "critic " + name);
  if (it == names.end()) ADD_FAILURE() << "no stage for critic " << name;
  return it == names.end() ? 0.0f : planner.lastStages().ms[static_cast<std::size_t>(it - names.begin())];
}

// Each critic owns its weight (its parameter's) and an enabled flag. One that does not run
// (weight 0, or disabled) is skipped entirely: its stage has no time (neither prepare nor score
// ran), it adds nothing and rejects nothing. A guard (obstacle, oscillation) runs at weight 0.
TEST(DwaPlanner, ZeroWeightAndDisabledCriticsAreNotRun) {
  Floor floor(12, 6);
  floor.box(2.5, 3.9, 6.0, 4.5);  // beside the plan (not blocking it): sharp left turns collide
  PlannerParams p = params();
  p.energy_scale = 0.0;  // E0
  p.occdist_scale = 0.0;
  DwaPlanner planner(p, cfg().vehicle("table2_sgv"), cfg(), physics());
  EXPECT_EQ(planner.critic("path_distance")->weight(), p.path_distance_bias);
  EXPECT_EQ(planner.critic("goal_distance")->weight(), p.goal_distance_bias);
  EXPECT_EQ(planner.critic("path_align")->weight(), p.alignment_bias_share * p.path_distance_bias);
  EXPECT_EQ(planner.critic("goal_align")->weight(), p.alignment_bias_share * p.goal_distance_bias);
  EXPECT_EQ(planner.critic("velocity")->weight(), p.forward_velocity_scale);
  for (const char* off : {"energy", "velocity", "twirling"}) EXPECT_FALSE(planner.critic(off)->runs()) << off;
  for (const char* on : {"oscillation", "obstacle", "path_distance", "goal_distance", "path_align", "goal_align"})
    EXPECT_TRUE(planner.critic(on)->runs()) << on;
  EXPECT_EQ(planner.stopDeceleration(), p.acc_lim_x);  // the energy model's stop only with the term on
  ASSERT_TRUE(planner.setPlan(straightPlan(0.5, 11.0, 3.0), nullptr));
  const PlanningResult res = planner.computeVelocity({2.0, 3.0, 0.0}, {0.6, 0.0}, floor);
  ASSERT_EQ(res.status, PlannerStatus::kFollowing);
  for (const char* off : {"energy", "velocity", "twirling"}) EXPECT_LT(criticStageMs(planner, off), 0.0f) << off;
  for (const char* on : {"oscillation", "obstacle", "path_distance", "goal_align"}) EXPECT_GE(criticStageMs(planner, on), 0.0f) << on;
  EXPECT_EQ(planner.critic("energy")->lastTerm().size(), 0);
  // The obstacle critic at weight 0 still rejects (and adds no cost).
  int obstacle_rejected = -1;
  for (int i = 0; i < res.n_critics; ++i)
    if (std::string(res.critics[i]) == "obstacle") obstacle_rejected = res.rejected_by[i];
  EXPECT_GT(obstacle_rejected, 0);
  for (int i = 0; i < res.n_critics; ++i)
    if (!planner.critic(res.critics[i])->runs()) EXPECT_EQ(res.rejected_by[i], 0) << res.critics[i];

  // Disabled: the same cycle on a twin planner without path_distance costs each candidate its
  // weighted term less.
  DwaPlanner twin(p, cfg().vehicle("table2_sgv"), cfg(), physics());
  ASSERT_TRUE(twin.setCriticEnabled("path_distance", false));
  EXPECT_FALSE(twin.setCriticEnabled("no_such_critic", false));
  EXPECT_FALSE(twin.critic("path_distance")->runs());
  ASSERT_TRUE(twin.setPlan(straightPlan(0.5, 11.0, 3.0), nullptr));
  twin.computeVelocity({2.0, 3.0, 0.0}, {0.6, 0.0}, floor);
  EXPECT_LT(criticStageMs(twin, "path_distance"), 0.0f);
  const Eigen::ArrayXf& term = planner.critic("path_distance")->lastTerm();
  ASSERT_EQ(term.size(), planner.costs().size());
  int compared = 0, differs = 0;
  for (int b = 0; b < term.size(); ++b) {
    const float with = planner.costs()[b], without = twin.costs()[b];
    ASSERT_EQ(std::isfinite(with), std::isfinite(without)) << b;
    if (!std::isfinite(with)) continue;
    const float expected = with - static_cast<float>(p.path_distance_bias) * term[b];
    EXPECT_NEAR(without, expected, 1e-4f * std::max(1.0f, std::abs(with))) << b;
    ++compared, differs += term[b] > 0.0f;
  }
  EXPECT_GT(compared, 0);
  EXPECT_GT(differs, 0);
}

// The `critics` parameter makes the critics, in its order; a critic it leaves out is not made
// (without the energy critic the predictor waits in the planner for a later list that has one). An
// unknown or repeated name, or a list without obstacle, is an InvalidInput naming the field, the
// value and what was expected, and the planner keeps the critics it had.
TEST(DwaPlanner, TheCriticsParameterChoosesTheCriticsAndTheirOrder) {
  EXPECT_EQ(PlannerParams{}.critics, criticNames());  // the default: all, in the registry's order
  Floor floor(12, 6);
  PlannerParams p = params();
  p.critics = {"obstacle", "goal_distance", "oscillation"};
  DwaPlanner planner(p, cfg().vehicle("table2_sgv"), cfg(), physics());
  ASSERT_EQ(planner.critics().size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(planner.critics()[i]->name(), p.critics[i]);
    EXPECT_EQ(planner.stageNames()[3 + i], "critic " + p.critics[i]);
  }
  EXPECT_EQ(planner.critic("energy"), nullptr);
  EXPECT_EQ(planner.stopDeceleration(), p.acc_lim_x);
  planner.setLoad(composeLoads(cfg().vehicle("table2_sgv"), {BoxLoad{68, 0.4, 0.3, 0.25, 0.1, 0.2, 0.125}}).inertial, true);
  ASSERT_TRUE(planner.setPlan(straightPlan(0.5, 11.0, 3.0), nullptr));
  PlanningResult res = planner.computeVelocity({2.0, 3.0, 0.0}, {0.5, 0.0}, floor);
  ASSERT_EQ(res.status, PlannerStatus::kFollowing);
  ASSERT_EQ(res.n_critics, 3);
  EXPECT_STREQ(res.critics[0], "obstacle");
  EXPECT_STREQ(res.critics[2], "oscillation");
  // Back to every critic: the energy critic returns with the kept predictor and the load.
  planner.reconfigure(params());
  ASSERT_EQ(planner.critics().size(), criticNames().size());
  const auto* energy = dynamic_cast<const EnergyCritic*>(planner.critic("energy"));
  ASSERT_NE(energy, nullptr);
  EXPECT_EQ(energy->load(), planner.load());
  res = planner.computeVelocity({2.0, 3.0, 0.0}, {0.5, 0.0}, floor);
  ASSERT_EQ(res.status, PlannerStatus::kFollowing);
  EXPECT_EQ(energy->lastTerm().size(), planner.rollouts().batch);

  const auto rejects = [&](const std::vector<std::string>& list, const std::string& text) {
    PlannerParams bad = params();
    bad.critics = list;
    try {
      planner.reconfigure(bad);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const InvalidInput& err) {
      EXPECT_NE(std::string(err.what()).find(text), std::string::npos) << err.what();
    }
    EXPECT_EQ(planner.critics().size(), criticNames().size()) << "kept its critics";
    EXPECT_EQ(planner.params().critics, criticNames());
  };
  rejects({"obstacle", "energie"}, "critics = 'energie' (entry 1): expected a critic name: one of oscillation, obstacle, "
                                   "path_distance, goal_distance, path_align, goal_align, velocity, twirling, energy");
  rejects({"obstacle", "energy", "obstacle"}, "critics = 'obstacle' listed twice (entry 2): expected each critic at most once");
  rejects({"energy", "path_distance"}, "critics = [energy path_distance]: expected a list that includes obstacle");
  rejects({}, "critics = []: expected a list that includes obstacle");
  EXPECT_EQ(planner.computeVelocity({2.0, 3.0, 0.0}, {0.5, 0.0}, floor).status, PlannerStatus::kFollowing);
}

// A load the vehicle cannot carry (its CoM outside the wheels and casters, as a bad estimate put
// it: test_hostile_messages) is refused by setLoad with the field named, and the planner keeps the
// load it had and plans on without throwing.
TEST(DwaPlanner, SetLoadRefusesALoadTheVehicleCannotCarryAndKeepsTheOneItHad) {
  Floor floor(14, 6.05);
  DwaPlanner planner(params(), cfg().vehicle("table2_sgv"), cfg(), physics());
  ASSERT_TRUE(planner.setPlan(straightPlan(0.5, 12.0, 3.0), nullptr));
  const InertialParams good = composeLoads(cfg().vehicle("table2_sgv"), {BoxLoad{68, 0.4, 0.3, 0.25, 0.0, 0.1, 0.125}}).inertial;
  planner.setLoad(good, true);
  InertialParams tipping = good;
  tipping.com_x_m = -1.0;
  try {
    planner.setLoad(tipping, true);
    ADD_FAILURE() << "a CoM 1 m behind the axle was taken";
  } catch (const InvalidInput& err) {
    EXPECT_NE(std::string(err.what()).find("load.com = (-1, "), std::string::npos) << err.what();
  }
  InertialParams light = good;
  light.mass_kg = 1e-300;
  EXPECT_THROW(planner.setLoad(light, true), InvalidInput);
  Pose2D robot{2.0, 3.0, 0.0};
  PlanningResult result;
  EXPECT_NO_THROW(result = planner.computeVelocity(robot, {0.0, 0.0}, floor));
  EXPECT_GT(result.admissible, 0);
}

// The to_goal energy term is an estimate of the energy left to the goal, so a strong weight (here
// over three times config/planner.yaml's) does not make standing still, braking or crawling up to
// the goal look cheap. Known limit: with the DWA window from rest, every candidate is a crawl held
// over sim_time, and from about 20x the default weight the crawl's per-second losses make standing
// look cheaper; the planner then waits at rest (mission_bench's delta sweep stays well below).
TEST(DwaPlanner, AHeavyEnergyWeightStillStartsCruisesAndArrives) {
  Floor floor(14, 6);
  PlannerParams p = params();
  p.energy_scale = 10.0;
  for (const bool use_dwa : {true, false}) {
    p.use_dwa = use_dwa;
    DwaPlanner planner(p, cfg().vehicle("table2_sgv"), cfg(), physics());
    planner.setLoad(composeLoads(cfg().vehicle("table2_sgv"), {BoxLoad{68, 0.4, 0.3, 0.25, 0.2, 0.1, 0.125}}).inertial, true);
    ASSERT_TRUE(planner.setPlan(straightPlan(1.0, 9.0, 3.0), nullptr));
    // From rest it moves off.
    PlanningResult r = planner.computeVelocity({1.0, 3.0, 0.0}, {0.0, 0.0}, floor);
    EXPECT_GT(r.command.v_mps, 0.04) << "use_dwa " << use_dwa;
    // Cruising on a straight plan it holds its speed (a planner that has been commanding it).
    DwaPlanner cruising(p, cfg().vehicle("table2_sgv"), cfg(), physics());
    cruising.setLoad(planner.load(), true);
    ASSERT_TRUE(cruising.setPlan(straightPlan(1.0, 9.0, 3.0), nullptr));
    for (int c = 0; c < 3; ++c) r = cruising.computeVelocity({4.0 + 0.04 * c, 3.0, 0.0}, {p.max_vel_x, 0.0}, floor);
    EXPECT_GE(r.command.v_mps, p.max_vel_x - 1e-6) << "use_dwa " << use_dwa;
    // And it drives all the way to the goal.
    passOffset(planner, floor, {1.0, 3.0, 0.0}, 5.0, 3.0, 400);
    EXPECT_TRUE(planner.goalReached()) << "use_dwa " << use_dwa;
  }
}

// The velocity controller's reference follows the command and the measured velocity lags it
// (here a first-order lag of 0.3 s). Planning from the command, the SGV still accelerates at the
// limit: from rest to max_vel_x in about max_vel_x / acc_lim_x. (Planning from the lagging
// measurement each cycle re-commanded what was under way: about 0.17 m/s² here.)
TEST(DwaPlanner, AcceleratesAtTheLimitThoughTheMeasuredVelocityLags) {
  Floor floor(20, 6);
  PlannerParams p = params();
  DwaPlanner planner(p, cfg().vehicle("table2_sgv"), cfg(), physics());
  ASSERT_TRUE(planner.setPlan(straightPlan(1.0, 18.0, 3.0), nullptr));
  Pose2D pose{1.0, 3.0, 0.0};
  BodyVelocity measured{0.0, 0.0};
  const double dt = 1.0 / p.controller_frequency, tau = 0.3;
  double t_cruise = -1.0;
  for (int c = 0; c < 60 && t_cruise < 0.0; ++c) {
    const PlanningResult r = planner.computeVelocity(pose, measured, floor);
    ASSERT_TRUE(r.ok()) << toString(r.status);
    if (r.command.v_mps >= p.max_vel_x - 1e-6) t_cruise = (c + 1) * dt;
    measured.v_mps += (r.command.v_mps - measured.v_mps) * dt / tau;
    pose.x_m += measured.v_mps * dt;
  }
  ASSERT_GT(t_cruise, 0.0) << "did not command max_vel_x within 3 s";
  EXPECT_LT(t_cruise, 1.5 * p.max_vel_x / p.acc_lim_x);
}

// Limits are limits (issue 13): an SGV measured faster than max_vel_x and max_vel_theta (the
// controller overshooting, a push) is sampled only within them, and no command exceeds them, not
// even by the float rounding of the rollouts.
TEST(DwaPlanner, CommandsStayWithinTheLimitsWhenTheSgvRunsPastThem) {
  PlannerParams p = params();
  p.use_dwa = true;
  Rollouts r;
  const double period = 1.0 / p.controller_frequency;
  TrajectoryGenerator(p).generate({0, 0, 0}, {p.max_vel_x + 0.1, p.max_vel_theta + 0.3}, r);
  EXPECT_LE(r.v_sample.maxCoeff(), static_cast<float>(p.max_vel_x));
  EXPECT_LE(r.w_sample.maxCoeff(), static_cast<float>(p.max_vel_theta));
  // The window the acceleration limits reach in one period lies beyond the limits: the limit is the nearest sample.
  EXPECT_EQ(r.v_sample.minCoeff(), static_cast<float>(p.max_vel_x));
  EXPECT_EQ(r.w_sample.minCoeff(), static_cast<float>(p.max_vel_theta));
  Floor floor(20, 6);
  DwaPlanner planner(p, cfg().vehicle("table2_sgv"), cfg(), physics());
  ASSERT_TRUE(planner.setPlan(straightPlan(1.0, 18.0, 3.0), nullptr));
  Pose2D pose{1.0, 3.0, 0.0};
  BodyVelocity measured{0.0, 0.0};
  double peak_v = 0.0, peak_w = 0.0;
  for (int c = 0; c < 60; ++c) {  // accelerating to cruise, then running 10 % fast
    const PlanningResult res = planner.computeVelocity(pose, measured, floor);
    ASSERT_TRUE(res.ok()) << toString(res.status);
    peak_v = std::max(peak_v, std::abs(res.command.v_mps));
    peak_w = std::max(peak_w, std::abs(res.command.omega_rps));
    measured = {std::min(res.command.v_mps + p.acc_lim_x * period, 1.1 * p.max_vel_x), res.command.omega_rps};
    pose.x_m += measured.v_mps * period;
  }
  EXPECT_EQ(peak_v, p.max_vel_x);  // reached, and exactly not beyond
  EXPECT_LE(peak_w, p.max_vel_theta);
}

// Braking, noise or a late lidar mark can leave the SGV standing with its padded footprint
// touching an obstacle (here a shelf 1 cm from its side, inside the 2 cm padding). It must not
// freeze: rollouts that get no closer stay admissible, and the path and goal grids still show the
// way out, so it drives off along the shelf to the goal.
TEST(DwaPlanner, StandingTooCloseToAnObstacleDrivesOffInsteadOfFreezing) {
  Floor floor(14, 6);
  const double y = 2.0, half_width = 0.38;
  floor.box(2.0, y + half_width + 0.01, 6.0, y + half_width + 0.31);  // a shelf along the left side
  PlannerParams p = params();
  DwaPlanner planner(p, cfg().vehicle("table2_sgv"), cfg(), physics());
  ASSERT_TRUE(planner.setPlan(straightPlan(3.0, 10.0, y), nullptr));
  const PlanningResult first = planner.computeVelocity({3.0, y, 0.0}, {0.0, 0.0}, floor);
  ASSERT_TRUE(first.ok()) << toString(first.status);
  EXPECT_GT(first.admissible, 0);
  // 1 cm from the shelf it may only creep (V_a: it must be able to stop within the clearance it
  // has), so give it time: 1500 cycles, 75 s.
  passOffset(planner, floor, {3.0, y, 0.0}, 8.0, y, 1500);
  EXPECT_TRUE(planner.goalReached());
}

TEST(DwaPlanner, PicksACollisionFreeCommandInTheObstacleWorld) {
  const Scenario sc = loadScenario(scenarioPath("obstacle"), cfg());
  auto map = std::make_shared<const OccupancyMap>(OccupancyMap::load(sc.map_path));
  LocalGrid grid(map, LocalGridParams{});
  // The unexpected box as the lidar would mark it.
  SimParams sp = loadSimParams(test::sourcePath("config/sim.yaml"));
  sp.lidar.noise_std_m = 0.0;
  const Lidar lidar(sp.lidar, map.get(), sc.obstacles);
  std::mt19937_64 rng(1);
  LaserScanData scan;
  DwaPlanner planner(params(), cfg().vehicle(), cfg(), physics());
  std::vector<Pose2D> plan{sc.start};
  for (const PlanarWaypoint& w : sc.sections[0].waypoints) plan.push_back({w.x_m, w.y_m, 0.0});
  ASSERT_TRUE(planner.setPlan(plan, nullptr));
  // Drive the planner's own commands (ideal tracking) past the obstacle.
  Pose2D pose = sc.start;
  BodyVelocity u{0, 0};
  const Obstacle& box = sc.obstacles[0];
  double min_gap = 1e9;
  int stalled = 0;
  for (int cycle = 0; cycle < 600 && !planner.goalReached(); ++cycle) {
    lidar.scan(pose, 0.0, rng, scan);
    grid.addScan({pose.x_m + std::cos(pose.yaw_rad) * sp.lidar.x_m, pose.y_m + std::sin(pose.yaw_rad) * sp.lidar.x_m, pose.yaw_rad}, scan);
    grid.update(pose.x_m, pose.y_m);
    const PlanningResult res = planner.computeVelocity(pose, u, grid);
    stalled += !res.ok();  // a cycle without a valid trajectory: the host stops for that cycle
    u = res.ok() ? res.command : BodyVelocity{};
    const double dt = 0.05, mid = pose.yaw_rad + 0.5 * u.omega_rps * dt;
    pose = {pose.x_m + u.v_mps * std::cos(mid) * dt, pose.y_m + u.v_mps * std::sin(mid) * dt, pose.yaw_rad + u.omega_rps * dt};
    // Clearance of the true rectangle to the box.
    for (double a = -0.825; a <= 0.825; a += 0.05)
      for (double b = -0.38; b <= 0.38; b += 0.05) {
        const double x = pose.x_m + std::cos(pose.yaw_rad) * a - std::sin(pose.yaw_rad) * b;
        const double y = pose.y_m + std::sin(pose.yaw_rad) * a + std::cos(pose.yaw_rad) * b;
        const double gx = std::max(std::abs(x - box.x_m) - 0.5 * box.length_m, 0.0);
        const double gy = std::max(std::abs(y - box.y_m) - 0.5 * box.width_m, 0.0);
        min_gap = std::min(min_gap, std::hypot(gx, gy));
      }
  }
  EXPECT_TRUE(planner.goalReached());
  EXPECT_LT(stalled, 10);
  EXPECT_GT(min_gap, 0.05) << "came within " << min_gap << " m of the box";
  EXPECT_NEAR(pose.x_m, sc.sections[0].goal.x_m, 0.15);
}

TEST(DwaPlanner, PlanningCycleAllocatesNothingAfterWarmUp) {
  Floor floor(12, 6);
  floor.box(6.0, 2.7, 6.6, 3.3);
  DwaPlanner planner(params(), cfg().vehicle("table2_sgv"), cfg(), physics());
  ASSERT_TRUE(planner.setPlan(straightPlan(0.5, 11.0, 3.0), nullptr));
  planner.computeVelocity({2.0, 3.0, 0.0}, {0.5, 0.0}, floor);  // warm-up
  const std::size_t before = g_allocations;
  for (int i = 0; i < 20; ++i) planner.computeVelocity({2.0 + 0.02 * i, 3.0, 0.0}, {0.5, 0.05}, floor);
  EXPECT_EQ(g_allocations - before, 0u);
}

// Each cycle times its stages: the local plan, the trajectories, every critic and the selection
// while following; only the local plan and the goal approach while stopping at the goal. What the
// stages hold is the cycle's time (a missing or double-counted stage would show).
TEST(DwaPlanner, TimesEveryStageOfACycleAndTheStagesAddUpToIt) {
  Floor floor(12, 6);
  DwaPlanner planner(params(), cfg().vehicle("table2_sgv"), cfg(), physics());
  const std::vector<std::string>& names = planner.stageNames();
  ASSERT_EQ(names.size(), 4 + planner.critics().size());
  EXPECT_EQ(names.front(), "local plan");
  EXPECT_EQ(names.back(), "selection");
  EXPECT_EQ(names[3 + planner.critics().size() - 1], "critic energy");
  ASSERT_TRUE(planner.setPlan(straightPlan(0.5, 11.0, 3.0), nullptr));
  planner.computeVelocity({2.0, 3.0, 0.0}, {0.5, 0.0}, floor);  // warm-up
  const auto t0 = std::chrono::steady_clock::now();
  const PlanningResult res = planner.computeVelocity({2.02, 3.0, 0.0}, {0.5, 0.0}, floor);
  const double wall_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(res.status, PlannerStatus::kFollowing);
  const StageTimes& t = planner.lastStages();
  ASSERT_EQ(t.count, static_cast<int>(names.size()));
  double sum = 0;
  for (int i = 0; i < t.count; ++i) {
    if (i == 1) {
      EXPECT_LT(t.ms[1], 0.0f) << "the goal approach did not run";
      continue;
    }
    if (i >= 3 && i < t.count - 1 && !planner.critics()[static_cast<std::size_t>(i - 3)]->runs()) {
      EXPECT_LT(t.ms[static_cast<std::size_t>(i)], 0.0f) << names[static_cast<std::size_t>(i)] << " (weight 0) did not run";
      continue;
    }
    EXPECT_GE(t.ms[static_cast<std::size_t>(i)], 0.0f) << names[static_cast<std::size_t>(i)];
    sum += t.ms[static_cast<std::size_t>(i)];
  }
  EXPECT_LE(sum, wall_ms);
  EXPECT_GE(sum, 0.9 * wall_ms - 0.02) << "stages " << sum << " ms of a " << wall_ms << " ms cycle";
  // At the goal: stopping, no trajectories.
  ASSERT_TRUE(planner.setPlan(straightPlan(0.5, 2.0, 3.0), nullptr));
  const PlanningResult stop = planner.computeVelocity({1.98, 3.0, 0.0}, {0.3, 0.0}, floor);
  ASSERT_EQ(stop.status, PlannerStatus::kStoppingAtGoal);
  EXPECT_GE(planner.lastStages().ms[0], 0.0f);
  EXPECT_GE(planner.lastStages().ms[1], 0.0f);
  EXPECT_LT(planner.lastStages().ms[2], 0.0f);
}

// The same with model 2 in the energy critic (energy_predictor: mlp, the shipped model): its
// batch of 4 points per candidate goes through the MLP with no allocation either.
TEST(DwaPlanner, PlanningCycleWithTheMlpPredictorAllocatesNothing) {
  Floor floor(12, 6);
  floor.box(6.0, 2.7, 6.6, 3.3);
  PlannerParams p = params();
  p.energy_predictor = EnergyPredictor::kMlp;
  DwaPlanner planner(p, cfg().vehicle("table2_sgv"), cfg(), makeTorquePredictor(p, cfg().vehicle("table2_sgv"), cfg()));
  planner.setLoad(composeLoads(cfg().vehicle("table2_sgv"), {BoxLoad{68, 0.4, 0.3, 0.25, 0.1, 0.2, 0.125}}).inertial, true);
  ASSERT_TRUE(planner.setPlan(straightPlan(0.5, 11.0, 3.0), nullptr));
  PlanningResult first = planner.computeVelocity({2.0, 3.0, 0.0}, {0.5, 0.0}, floor);  // warm-up
  ASSERT_TRUE(first.ok());
  const std::size_t before = g_allocations;
  int ok = 0;
  for (int i = 0; i < 20; ++i) ok += planner.computeVelocity({2.0 + 0.02 * i, 3.0, 0.0}, {0.5, 0.05}, floor).ok();
  EXPECT_EQ(g_allocations - before, 0u);
  EXPECT_EQ(ok, 20);
}

// dynamic_reconfigure can switch energy_predictor: the planner takes the new predictor, keeps
// its plan and load, and its energy term then is the MLP's (close to, but not equal to, the
// inverse dynamics'). A null predictor is refused and changes nothing.
TEST(DwaPlanner, ReconfiguringThePredictorKeepsThePlanAndUsesTheNewOne) {
  Floor floor(12, 6);
  PlannerParams p = params();
  const VehicleSpec& v = cfg().vehicle("table2_sgv");
  DwaPlanner planner(p, v, cfg(), physics());
  planner.setLoad(composeLoads(v, {BoxLoad{68, 0.4, 0.3, 0.25, 0.1, 0.2, 0.125}}).inertial, true);
  ASSERT_TRUE(planner.setPlan(straightPlan(0.5, 11.0, 3.0), nullptr));
  ASSERT_TRUE(planner.computeVelocity({2.0, 3.0, 0.0}, {0.5, 0.0}, floor).ok());
  const Eigen::ArrayXf physics_energy = planner.critic("energy")->lastTerm();
  PlannerParams q = p;
  q.energy_predictor = EnergyPredictor::kMlp;
  EXPECT_THROW(planner.reconfigure(q, nullptr), InvalidInput);
  planner.reconfigure(q, makeTorquePredictor(q, v, cfg()));
  EXPECT_EQ(planner.params().energy_predictor, EnergyPredictor::kMlp);
  const PlanningResult r = planner.computeVelocity({2.0, 3.0, 0.0}, {0.5, 0.0}, floor);
  ASSERT_TRUE(r.ok()) << toString(r.status);  // the plan survived
  const Eigen::ArrayXf mlp_energy = planner.critic("energy")->lastTerm();
  ASSERT_EQ(mlp_energy.size(), physics_energy.size());
  const double diff = (mlp_energy - physics_energy).abs().maxCoeff(), scale = physics_energy.abs().maxCoeff();
  EXPECT_GT(diff, 0.0) << "the energy term did not change: still the old predictor";
  EXPECT_LT(diff, 0.5 * scale) << "MLP and physics energies should agree roughly";
}

TEST(DwaPlanner, StopsThenTurnsToTheGoalYaw) {
  Floor floor(8, 6);
  PlannerParams p = params();
  DwaPlanner planner(p, cfg().vehicle(), cfg(), physics());
  std::vector<Pose2D> plan = straightPlan(1.0, 3.0, 3.0);
  plan.back().yaw_rad = 1.2;
  ASSERT_TRUE(planner.setPlan(plan, nullptr));
  PlanningResult r = planner.computeVelocity({2.95, 3.0, 0.0}, {0.4, 0.0}, floor);
  EXPECT_EQ(r.status, PlannerStatus::kStoppingAtGoal);
  EXPECT_NEAR(r.command.v_mps, 0.4 - p.acc_lim_x / p.controller_frequency, 1e-9);
  r = planner.computeVelocity({2.97, 3.0, 0.0}, {0.0, 0.0}, floor);
  EXPECT_EQ(r.status, PlannerStatus::kRotatingToGoal);
  EXPECT_GT(r.command.omega_rps, 0.0);
  EXPECT_EQ(r.command.v_mps, 0.0);
  // Latched: drifting out of the xy tolerance does not restart the approach.
  r = planner.computeVelocity({2.85, 3.0, 1.15}, {0.0, 0.1}, floor);
  EXPECT_EQ(r.status, PlannerStatus::kGoalReached);
  EXPECT_TRUE(planner.goalReached());
}

TEST(DwaPlanner, BadPlansAndParametersAreRejectedWithReasons) {
  PlannerParams p = params();
  DwaPlanner planner(p, cfg().vehicle(), cfg(), physics());
  std::string why;
  EXPECT_FALSE(planner.setPlan({}, &why));
  EXPECT_EQ(why, "the plan is empty");
  EXPECT_FALSE(planner.setPlan({{0, 0, 0}, {NAN, 0, 0}}, &why));
  EXPECT_EQ(why, "plan pose 1 is not finite");
  Floor floor(4, 4);
  EXPECT_EQ(planner.computeVelocity({1, 1, 0}, {0, 0}, floor).status, PlannerStatus::kNoPlan);
  const auto rejects = [&](auto edit, const std::string& text) {
    PlannerParams bad = params();
    edit(bad);
    try {
      planner.reconfigure(bad);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const InvalidInput& err) {
      EXPECT_NE(std::string(err.what()).find(text), std::string::npos) << err.what();
    }
  };
  rejects([](PlannerParams& q) { q.max_vel_x = -0.5; }, "max_vel_x = -0.5");
  rejects([](PlannerParams& q) { q.vx_samples = 0; }, "vx_samples = 0");
  rejects([](PlannerParams& q) { q.energy_scale = NAN; }, "energy_scale = nan");
  rejects([](PlannerParams& q) { q.acc_lim_theta = 0; }, "acc_lim_theta = 0");
  rejects([](PlannerParams& q) { q.min_vel_x = 2.0; }, "min_vel_x = 2");
  // Each within its range, together 16 million rollout poses (was accepted: one command per 4-6 s).
  rejects([](PlannerParams& q) { q.vx_samples = 200, q.vth_samples = 400, q.sim_time = 10.0; },
          "vx_samples x vth_samples x steps = 200 x 400 x 200 = 16000000 rollout poses: expected at most 4000000");
  EXPECT_EQ(planner.params().max_vel_x, p.max_vel_x);  // unchanged after the rejections
}

TEST(DwaPlanner, RemainingPlanShrinksAsTheRobotAdvancesAndNeverGrowsBack) {
  Floor floor(8, 6);
  DwaPlanner planner(params(), cfg().vehicle(), cfg(), physics());
  ASSERT_TRUE(planner.setPlan(straightPlan(1.0, 5.0, 3.0), nullptr));
  EXPECT_NEAR(planner.remainingPlanM(), 4.0, 1e-9);
  planner.computeVelocity({2.0, 3.0, 0.0}, {0.3, 0.0}, floor);
  EXPECT_NEAR(planner.remainingPlanM(), 3.0, 0.03);
  planner.computeVelocity({1.5, 3.0, 0.0}, {0.3, 0.0}, floor);  // pushed back: the furthest point counts
  EXPECT_NEAR(planner.remainingPlanM(), 3.0, 0.03);
}

TEST(DwaPlanner, AGoalTenThousandKilometresAwayIsRejectedWithoutFillingMemory) {
  PlannerParams p = params();
  DwaPlanner planner(p, cfg().vehicle(), cfg(), physics());
  std::string why;
  EXPECT_FALSE(planner.setPlan({{1.0, 1.0, 0.0}, {1e7, 1.0, 0.0}}, &why));  // was 9.6 GB of poses, bad_alloc
  EXPECT_NE(why.find("plan length = 9999999 m (2 poses): expected at most 10000 m"), std::string::npos) << why;
  EXPECT_FALSE(planner.setPlan({{0.0, 0.0, 0.0}, {1e300, 0.0, 0.0}}, &why));  // no int overflow either
  EXPECT_NE(why.find("plan length = 1e+300 m"), std::string::npos) << why;
  // Many short segments add up the same way.
  std::vector<Pose2D> zigzag;
  for (int i = 0; i < 20001; ++i) zigzag.push_back({0.0, i % 2 ? 1.0 : 0.0, 0.0});
  EXPECT_FALSE(planner.setPlan(zigzag, &why));
  EXPECT_NE(why.find("plan length = 20000 m (20001 poses)"), std::string::npos) << why;
  // The planner keeps working: a plan of the allowed length, then a short one it drives.
  EXPECT_TRUE(planner.setPlan({{1.0, 1.0, 0.0}, {9001.0, 1.0, 0.0}}, &why)) << why;
  Floor floor(8, 6);
  ASSERT_TRUE(planner.setPlan(straightPlan(1.0, 5.0, 3.0), &why)) << why;
  const PlanningResult r = planner.computeVelocity({1.0, 3.0, 0.0}, {0.0, 0.0}, floor);
  EXPECT_EQ(r.status, PlannerStatus::kFollowing);
  EXPECT_GT(r.command.v_mps, 0.0);
}

}  // namespace
}  // namespace edwa
