// dwa_local_planner's parameters in the planner core, with their meanings: min_vel_trans /
// min_vel_theta (slow samples dropped), max_vel_trans, angular_sim_granularity, stop_time_buffer,
// scaling_speed / max_scaling_factor, sum_scores, twirling_scale; reversing refused; and the
// ProgressMonitor that turns "no admissible trajectory" and standing still into reported failures.
#include <cmath>

#include <gtest/gtest.h>

#include "../support/candidates.hpp"
#include "../support/open_floor.hpp"
#include "../support/test_config.hpp"
#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/planning/footprint.hpp"
#include "energy_dwa_local_planner/planning/obstacle_critic.hpp"
#include "energy_dwa_local_planner/planning/oscillation_critic.hpp"
#include "energy_dwa_local_planner/planning/twirling_critic.hpp"
#include "energy_dwa_local_planner/planning/progress_monitor.hpp"
#include "energy_dwa_local_planner/planning/trajectory_generator.hpp"

namespace edwa {
namespace {

PlannerParams params() { return loadPlannerParams(test::sourcePath("config/planner.yaml")); }

using Floor = test::OpenFloor;

using test::Candidates;

Candidates generate(const PlannerParams& p, const Pose2D& pose, const BodyVelocity& u) {
  return test::generateCandidates(p, pose, u);
}

// The rollouts scored by the obstacle critic alone (cost: +inf rejected).
Candidates scoreObstacles(const PlannerParams& p, const ObstacleField& field, const Pose2D& pose, const BodyVelocity& u) {
  Candidates r = generate(p, pose, u);
  ObstacleCritic critic(p, Footprint::fromVehicle(test::shippedConfig().vehicle("table2_sgv"), p.footprint_padding), p.occdist_scale);
  PlanningContext c;
  c.field = &field;
  critic.prepare(c);
  critic.score(r, r.cost);
  return r;
}

TEST(DwaParameters, SlowerThanMinVelTransAndTurningSlowerThanMinVelThetaIsNotACandidate) {
  PlannerParams p = params();
  p.min_vel_trans = 0.2;
  p.min_vel_theta = 0.4;
  const Candidates r = generate(p, {0, 0, 0}, {0.3, 0.0});
  int dropped = 0;
  for (int b = 0; b < r.batch; ++b) {
    const bool slow = std::abs(r.v_sample[b]) + 1e-4f < 0.2f && std::abs(r.w_sample[b]) + 1e-4f < 0.4f;
    EXPECT_EQ(std::isinf(r.cost[b]), slow) << "v " << r.v_sample[b] << " w " << r.w_sample[b];
    dropped += slow;
  }
  EXPECT_GT(dropped, 0);
  // Standing still (0, 0) is among them: the planner cannot choose to stand away from the goal.
  bool zero_seen = false;
  for (int b = 0; b < r.batch; ++b) zero_seen = zero_seen || (r.v_sample[b] == 0.0f && r.w_sample[b] == 0.0f && std::isinf(r.cost[b]));
  EXPECT_TRUE(zero_seen);
  // Turning in place fast enough stays: |w| >= min_vel_theta.
  bool spin_kept = false;
  for (int b = 0; b < r.batch; ++b) spin_kept = spin_kept || (r.v_sample[b] == 0.0f && std::abs(r.w_sample[b]) >= 0.4f && r.cost[b] == 0.0f);
  EXPECT_TRUE(spin_kept);
}

TEST(DwaParameters, TheShippedMinimaDropNothingAndTurnsAreSampledAsTheyCome) {
  const PlannerParams p = params();
  ASSERT_EQ(p.min_vel_trans, 0.0);
  ASSERT_EQ(p.min_vel_theta, 0.0);
  const Candidates r = generate(p, {0, 0, 0}, {0.3, 0.1});
  EXPECT_TRUE((r.cost == 0.0f).all());
  // Sample turn rates are the window's grid (no longer raised to min_vel_theta).
  PlannerParams q = p;
  q.min_vel_theta = 0.5;
  const Candidates s = generate(q, {0, 0, 0}, {0.3, 0.1});
  EXPECT_TRUE((s.w_sample == r.w_sample).all());
}

TEST(DwaParameters, MaxVelTransCapsTheSampledSpeed) {
  PlannerParams p = params();
  p.max_vel_trans = 0.5;
  const Candidates r = generate(p, {0, 0, 0}, {0.45, 0.0});
  EXPECT_LE(r.v_sample.maxCoeff(), 0.5f + 1e-6f);
  EXPECT_NEAR(r.v_sample.maxCoeff(), 0.5f, 1e-6f);
  EXPECT_LE((r.v.abs()).maxCoeff(), 0.5f + 1e-5f);
}

TEST(DwaParameters, AngularSimGranularityBoundsTheTurnBetweenCheckedPoses) {
  PlannerParams p = params();
  EXPECT_DOUBLE_EQ(p.stepDt(), 0.05);  // the shipped 0.1 rad at 1 rad/s allows 0.1 s: sim_dt rules
  p.angular_sim_granularity = 0.02;
  EXPECT_LE(p.stepDt() * p.max_vel_theta, 0.02 + 1e-12);
  const Candidates r = generate(p, {0, 0, 0}, {0.0, 1.0});
  for (int k = 0; k < r.steps; ++k) EXPECT_LE(std::abs(r.yaw(r.batch - 1, k + 1) - r.yaw(r.batch - 1, k)), 0.02f + 1e-5f);
}

// The SGV 0.3 m beside a long wall on its left, driving along it at v0.
struct AlongAWall {
  Floor floor{20, 6};
  Pose2D pose{3.0, 3.0, 0.0};
  AlongAWall(double side_clearance_m) { floor.box(0, 3.0 + 0.38 + 0.02 + side_clearance_m, 20, 6); }
  // The fastest admissible sample driving straight.
  static float fastestStraight(const Candidates& r) {
    float best = -1.0f;
    for (int b = 0; b < r.batch; ++b)
      if (r.w_sample[b] == 0.0f && std::isfinite(r.cost[b])) best = std::max(best, r.v_sample[b]);
    return best;
  }
};

TEST(DwaParameters, StopTimeBufferKeepsFastRolloutsFromPassingWhereTheyCouldNotStopInTime) {
  AlongAWall wall(0.15);
  PlannerParams p = params();
  const BodyVelocity u{0.5, 0.0};
  const float without = AlongAWall::fastestStraight(scoreObstacles(p, wall.floor.f, wall.pose, u));
  p.stop_time_buffer = 0.5;
  const float with = AlongAWall::fastestStraight(scoreObstacles(p, wall.floor.f, wall.pose, u));
  ASSERT_GT(without, 0.0f);
  EXPECT_LT(with, without) << "a reaction time before braking leaves less speed beside the wall";
  EXPECT_GE(with, 0.0f) << "a slow straight rollout stays admissible";
  // Far from every obstacle the buffer changes nothing.
  Floor open(20, 6);
  PlannerParams q = params();
  const Candidates a = scoreObstacles(q, open.f, {3, 3, 0}, u);
  q.stop_time_buffer = 0.5;
  const Candidates b = scoreObstacles(q, open.f, {3, 3, 0}, u);
  EXPECT_TRUE((a.cost == b.cost).all());
}

// V_a's caution applies to passes closer than stop_clearance: beside a wall 0.3 m away the SGV
// keeps max_vel_x (counting every pose, as before 2026-12-19, it could not); 0.05 m away it slows.
TEST(DwaParameters, StopClearanceSlowsOnlyPassesCloserThanIt) {
  PlannerParams p = params();
  ASSERT_DOUBLE_EQ(p.stop_clearance, 0.05);
  const BodyVelocity u{0.5, 0.0};
  AlongAWall far(0.3), near(0.04);
  const float far_default = AlongAWall::fastestStraight(scoreObstacles(p, far.floor.f, far.pose, u));
  const float near_default = AlongAWall::fastestStraight(scoreObstacles(p, near.floor.f, near.pose, u));
  EXPECT_FLOAT_EQ(far_default, static_cast<float>(p.max_vel_x));
  EXPECT_GE(near_default, 0.0f) << "a slow straight rollout stays admissible";
  EXPECT_LT(near_default, 0.7f);
  p.stop_clearance = 10.0;  // every pose counts
  const float far_all = AlongAWall::fastestStraight(scoreObstacles(p, far.floor.f, far.pose, u));
  EXPECT_LT(far_all, 0.75f);
  EXPECT_GE(far_all, 0.5f);
}

TEST(DwaParameters, FootprintScalingWithSpeedRejectsAFastPassThatTheTrueBodyWouldMake) {
  // 0.2 m between the padded body and the wall (0.14 m from the circles that cover it)
  AlongAWall wall(0.2);
  PlannerParams p = params();
  const BodyVelocity u{0.3, 0.0};
  const Candidates off = scoreObstacles(p, wall.floor.f, wall.pose, u);
  p.scaling_speed = 0.1;
  p.max_scaling_factor = 1.0;  // 1.43 times the body at 0.4 m/s: its side reaches 0.2 m into the wall
  const Candidates on = scoreObstacles(p, wall.floor.f, wall.pose, u);
  bool fast_off = false, fast_on = false, slow_on = false;
  for (int b = 0; b < off.batch; ++b) {
    if (off.w_sample[b] != 0.0f) continue;
    const float v = off.v_sample[b];
    if (v >= 0.3f && v <= 0.5f) fast_off = fast_off || std::isfinite(off.cost[b]), fast_on = fast_on || std::isfinite(on.cost[b]);
    if (v <= 0.1f) slow_on = slow_on || std::isfinite(on.cost[b]);
  }
  EXPECT_TRUE(fast_off) << "the true body passes at 0.3-0.5 m/s";
  EXPECT_FALSE(fast_on) << "the scaled footprint does not";
  EXPECT_TRUE(slow_on) << "below scaling_speed the footprint is the body";
}

TEST(DwaParameters, SumScoresAddsTheCostOfEveryPoseNearAnObstacle) {
  AlongAWall wall(0.3);
  PlannerParams p = params();
  p.occdist_scale = 1.0;
  const BodyVelocity u{0.3, 0.0};
  const Candidates worst = scoreObstacles(p, wall.floor.f, wall.pose, u);
  p.sum_scores = true;
  const Candidates summed = scoreObstacles(p, wall.floor.f, wall.pose, u);
  int larger = 0;
  for (int b = 0; b < worst.batch; ++b) {
    EXPECT_EQ(std::isfinite(worst.cost[b]), std::isfinite(summed.cost[b]));
    if (!std::isfinite(worst.cost[b])) continue;
    EXPECT_GE(summed.cost[b], worst.cost[b] * (1.0f - 1e-5f));
    larger += summed.cost[b] > 2.0f * worst.cost[b];
  }
  EXPECT_GT(larger, 0) << "rollouts that stay near the wall cost more summed over their poses";
}

TEST(DwaParameters, TwirlingScaleCostsTheSamplesTurnRate) {
  PlannerParams p = params();
  Candidates r = generate(p, {0, 0, 0}, {0.3, 0.0});
  TwirlingCritic(0.0).score(r, r.cost);
  EXPECT_TRUE((r.cost == 0.0f).all());
  TwirlingCritic(2.0).score(r, r.cost);
  for (int b = 0; b < r.batch; ++b) EXPECT_FLOAT_EQ(r.cost[b], 2.0f * std::abs(r.w_sample[b]));
}

TEST(DwaParameters, ReversingAndInconsistentMinimaAreRefusedNamingTheValue) {
  const auto error = [](auto edit) {
    PlannerParams p = params();
    edit(p);
    try {
      p.validate("planner: ");
    } catch (const InvalidInput& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  const std::string rev = error([](PlannerParams& p) { p.min_vel_x = -0.26; });
  EXPECT_NE(rev.find("planner: min_vel_x = -0.26: expected a finite value >= 0 (this planner does not drive backwards"),
            std::string::npos) << rev;
  EXPECT_NE(error([](PlannerParams& p) { p.min_vel_trans = 0.9; }).find("min_vel_trans = 0.9: expected <= max_vel_trans (0.8)"),
            std::string::npos);
  EXPECT_NE(error([](PlannerParams& p) { p.min_vel_theta = 1.5; }).find("min_vel_theta = 1.5: expected <= max_vel_theta (1)"),
            std::string::npos);
  EXPECT_NE(error([](PlannerParams& p) { p.stop_time_buffer = -0.2; }).find("stop_time_buffer = -0.2"), std::string::npos);
  EXPECT_NE(error([](PlannerParams& p) { p.standstill_patience_s = 0; }).find("standstill_patience_s = 0"), std::string::npos);
}

// mission_bench --param (scripts/sweep.py's E0 weights): NAME=VALUE over the loaded file, read and
// checked as the file is.
TEST(DwaParameters, OverridesSetNamedParametersAndRefuseBadOnesNamingThem) {
  const PlannerParams base = params();
  const PlannerParams p = overridePlannerParams(
      base, {"path_distance_bias=16", "goal_distance_bias=48.5", "vx_samples=10", "use_dwa=true", "energy_normalization=per_metre"},
      "--param");
  EXPECT_EQ(p.path_distance_bias, 16.0);
  EXPECT_EQ(p.goal_distance_bias, 48.5);
  EXPECT_EQ(p.vx_samples, 10);
  EXPECT_TRUE(p.use_dwa);
  EXPECT_EQ(p.energy_normalization, EnergyNormalization::kPerMetre);
  EXPECT_EQ(p.max_vel_x, base.max_vel_x);  // the rest as loaded
  EXPECT_EQ(p.energy_scale, base.energy_scale);
  EXPECT_EQ(overridePlannerParams(base, {}, "--param").sim_time, base.sim_time);
  const auto error = [&](std::vector<std::string> a) {
    try {
      overridePlannerParams(base, a, "--param");
    } catch (const InvalidInput& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(error({"path_distance_bias"}).find("--param = 'path_distance_bias': expected NAME=VALUE"), std::string::npos)
      << error({"path_distance_bias"});
  EXPECT_NE(error({"=3"}).find("expected NAME=VALUE"), std::string::npos);
  EXPECT_NE(error({"path_distance_bias="}).find("expected NAME=VALUE"), std::string::npos);
  EXPECT_NE(error({"path_bias=3"}).find("--param: path_bias = unknown field: expected one of: max_vel_x"), std::string::npos)
      << error({"path_bias=3"});
  EXPECT_NE(error({"path_distance_bias=-1"}).find("--param: path_distance_bias = -1"), std::string::npos)
      << error({"path_distance_bias=-1"});
  EXPECT_NE(error({"max_vel_x=fast"}).find("max_vel_x"), std::string::npos) << error({"max_vel_x=fast"});
  EXPECT_NE(error({"vx_samples=2.5"}).find("vx_samples"), std::string::npos);
  EXPECT_NE(error({"sim_time=1", "sim_time=2"}).find("--param: sim_time = given twice"), std::string::npos)
      << error({"sim_time=1", "sim_time=2"});
  // A value is one scalar, not YAML that could set another field.
  EXPECT_NE(error({"sim_time=1\nmax_vel_x: 5"}).find("sim_time"), std::string::npos);
}

// ----- ProgressMonitor

PlanningResult following(double v, double w, int admissible = 700) {
  PlanningResult r;
  r.status = PlannerStatus::kFollowing;
  r.command = {v, w};
  r.admissible = admissible;
  r.chosen = 0;
  return r;
}

TEST(ProgressMonitor, NoAdmissibleTrajectoryFailsAtOnceAndIsLoggedOncePerEpisode) {
  ProgressMonitor m(params());
  PlanningResult blocked;
  blocked.status = PlannerStatus::kNoValidTrajectory;
  const ProgressVerdict& first = m.update(0.0, {1, 1, 0}, 5.0, blocked, 800);
  EXPECT_TRUE(first.failing);
  EXPECT_TRUE(first.first);
  EXPECT_NE(first.reason.find("no admissible trajectory 5.00 m from the goal: none of the 800 candidates"), std::string::npos)
      << first.reason;
  const ProgressVerdict& again = m.update(0.05, {1, 1, 0}, 5.0, blocked, 800);
  EXPECT_TRUE(again.failing);
  EXPECT_FALSE(again.first);  // the same episode: not logged again
  // A valid moving command is passed on, but the episode lasts until the robot moves.
  EXPECT_FALSE(m.update(0.10, {1, 1, 0}, 5.0, following(0.2, 0.0), 800).failing);
  EXPECT_FALSE(m.update(0.15, {1.02, 1, 0}, 5.0, blocked, 800).first);
  const ProgressVerdict& moved = m.update(0.20, {1.1, 1, 0}, 4.9, following(0.2, 0.0), 800);
  EXPECT_FALSE(moved.failing);
  EXPECT_TRUE(moved.resumed);
  EXPECT_TRUE(m.update(0.25, {1.1, 1, 0}, 4.9, blocked, 800).first);  // a new episode
}

TEST(ProgressMonitor, StandingStillAwayFromTheGoalFailsAfterStandstillPatience) {
  PlannerParams p = params();
  ASSERT_DOUBLE_EQ(p.standstill_patience_s, 3.0);
  ProgressMonitor m(p);
  double t = 10.0;
  for (; t < 12.95; t += 0.05) ASSERT_FALSE(m.update(t, {2, 2, 0}, 8.0, following(0.0, 0.0), 640).failing) << t;
  const ProgressVerdict v = m.update(13.1, {2, 2, 0}, 8.0, following(0.01, -0.02, 600), 640);
  EXPECT_TRUE(v.failing);
  EXPECT_TRUE(v.first);
  EXPECT_NE(v.reason.find("standing still for 3.1 s (standstill_patience_s 3.0) 8.00 m from the goal: the best of the 600 "
                          "admissible candidates (of 640) is to stand (v 0.010 m/s, w -0.020 rad/s)"),
            std::string::npos)
      << v.reason;
  // From now on it fails whatever the command (a crawl between standing commands would keep
  // move_base's controller_patience from running out), not logged again ...
  const ProgressVerdict& crawl = m.update(13.15, {2, 2, 0}, 8.0, following(0.3, 0.0), 640);
  EXPECT_TRUE(crawl.failing);
  EXPECT_FALSE(crawl.first);
  EXPECT_TRUE(m.update(13.2, {2.03, 2, 0}, 8.0, following(0.0, 0.0), 640).failing);
  // ... until it has moved oscillation_reset_dist from where it failed ...
  const ProgressVerdict& moved = m.update(13.3, {2.06, 2, 0}, 7.9, following(0.3, 0.0), 640);
  EXPECT_FALSE(moved.failing);
  EXPECT_TRUE(moved.resumed);
  EXPECT_FALSE(m.update(13.35, {2.06, 2, 0}, 7.9, following(0.0, 0.0), 640).failing);
  EXPECT_FALSE(m.update(16.25, {2.06, 2, 0}, 7.9, following(0.0, 0.0), 640).failing);  // 2.95 s since
  // ... or turned oscillation_reset_angle.
  EXPECT_FALSE(m.update(16.4, {2.06, 2, 0.25}, 7.9, following(0.0, 0.0), 640).failing)
      << "3.1 s, but it turned 0.25 rad (more than oscillation_reset_angle): progress";
}

TEST(ProgressMonitor, AfterARecoveryBehaviourAMovingCommandPassesButStandingStillFailsAtOnce) {
  ProgressMonitor m(params());
  for (double t = 0; t < 3.5; t += 0.05) m.update(t, {2, 2, 0}, 8.0, following(0.0, 0.0), 640);
  ASSERT_TRUE(m.verdict().failing);
  ASSERT_TRUE(m.update(3.5, {2, 2, 0}, 8.0, following(0.3, 0.0), 640).failing);  // before: sticky
  m.retry();  // move_base cleared the costmaps
  // Standing still again fails at once (a valid command would restart move_base's recoveries) ...
  const ProgressVerdict& still = m.update(3.55, {2, 2, 0}, 8.0, following(0.0, 0.0), 640);
  EXPECT_TRUE(still.failing);
  EXPECT_FALSE(still.first) << "the same episode";
  // ... a command that moves is passed on, and moving ends the episode.
  EXPECT_FALSE(m.update(3.6, {2, 2, 0}, 8.0, following(0.3, 0.0), 640).failing);
  EXPECT_TRUE(m.update(3.7, {2.1, 2, 0}, 7.9, following(0.3, 0.0), 640).resumed);
}

TEST(ProgressMonitor, ACommandThatMovesEndsNoEpisodeOfNoAdmissibleTrajectoryButIsPassedOn) {
  ProgressMonitor m(params());
  PlanningResult blocked;
  blocked.status = PlannerStatus::kNoValidTrajectory;
  EXPECT_TRUE(m.update(0.0, {1, 1, 0}, 5.0, blocked, 800).failing);
  EXPECT_FALSE(m.update(0.05, {1, 1, 0}, 5.0, following(0.2, 0.0), 800).failing);
}

TEST(ProgressMonitor, AtTheGoalStoppingAndTurningAreNeverAFailure) {
  ProgressMonitor m(params());
  PlanningResult turning;
  turning.status = PlannerStatus::kRotatingToGoal;
  for (double t = 0; t < 10; t += 0.05) EXPECT_FALSE(m.update(t, {5, 5, 0}, 0.05, turning, 640).failing);
  PlanningResult stopping;
  stopping.status = PlannerStatus::kStoppingAtGoal;
  for (double t = 10; t < 20; t += 0.05) EXPECT_FALSE(m.update(t, {5, 5, 0}, 0.05, stopping, 640).failing);
}

TEST(ProgressMonitor, ANewGoalOrALongGapBetweenCallsStartsAfresh) {
  ProgressMonitor m(params());
  for (double t = 0; t < 3.5; t += 0.05) m.update(t, {2, 2, 0}, 8.0, following(0.0, 0.0), 640);
  ASSERT_TRUE(m.verdict().failing);
  m.reset();  // a new goal
  EXPECT_FALSE(m.update(3.6, {2, 2, 0}, 8.0, following(0.0, 0.0), 640).failing);
  for (double t = 3.6; t < 7.0; t += 0.05) m.update(t, {2, 2, 0}, 8.0, following(0.0, 0.0), 640);
  ASSERT_TRUE(m.verdict().failing);
  // move_base stopped calling (it aborted, or ran a long recovery): the next call starts afresh.
  EXPECT_FALSE(m.update(7.0 + ProgressMonitor::kNewSessionS + 0.1, {2, 2, 0}, 8.0, following(0.0, 0.0), 640).failing);
}

}  // namespace
}  // namespace edwa
