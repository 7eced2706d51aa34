// The energy floor driven in the simulator (issue 12, item 2): the reference trajectory against
// its profile, the tracking law, and FloorDriver on a straight and a curved section of a walled
// room, measured first and bounded with the reasons given at each bound:
//   straight 11.9 m, 60 kg: driven / model 1.0163-1.0167 over seeds 1-12 (1.0156 without sensor
//     noise), lateral max 0.54-0.59 cm, ends 5-6 mm from the trajectory's end, 0.094 m from the goal;
//   90° left turn, 43 kg off the centre: floor 1.034-1.035, least time 1.041-1.044 (seeds 1-8),
//     lateral max 0.5-0.6 cm (floor) and 1.0-1.1 cm (least time), ends 5-11 mm from the end.
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "../support/floor_fixtures.hpp"
#include "../support/test_config.hpp"
#include "energy_dwa_local_planner/floor/floor_drive.hpp"
#include "energy_dwa_local_planner/floor/floor_trajectory.hpp"
#include "energy_dwa_local_planner/floor/tracking_controller.hpp"

namespace edwa {
namespace {

using test::box;
using test::oneSection;
using test::room;
using test::shippedPlanner;

const SimParams& shippedSim() {
  static const SimParams p = loadSimParams(test::sourcePath("config/sim.yaml"));
  return p;
}

// --- the reference trajectory and the tracking law ---------------------------------------------

TEST(FloorTrajectory, ReproducesTheProfileAtItsSamplesAndCoversThePathInItsTime) {
  const Scenario sc = oneSection({2.0, 3.0, 0.0}, {10.0, 3.0, 0.0}, {box(40.0, 0.1, 0.1)});
  const EnergyFloor floor(test::shippedConfig(), shippedPlanner(), sc, FloorOptions{}, room(14.0, 8.0));
  // A bend, a stop and a turn on the spot, so every kind of step is in it.
  const FloorProfile p = floor.profile(0, {PathPiece::drive(2.0, 0.0, 0.0), PathPiece::drive(1.0, 0.0, 0.8),
                                           PathPiece::drive(1.0, 0.8, 0.0), PathPiece::turn(-0.6),
                                           PathPiece::drive(2.0, 0.0, 0.0)},
                                       ProfileObjective::kEnergy);
  ASSERT_TRUE(p.ok) << p.reason;
  const FloorTrajectory ref(p.samples, p.profile);
  EXPECT_DOUBLE_EQ(ref.durationS(), p.time_s);
  for (std::size_t i = 0; i < p.samples.size(); i += 7) {
    const TrajectoryPoint at = ref.at(p.profile.t_s[i]);
    EXPECT_NEAR(at.pose.x_m, p.samples[i].x_m, 1e-9) << i;
    EXPECT_NEAR(at.pose.y_m, p.samples[i].y_m, 1e-9) << i;
    if (p.samples[i].dq > 0.0 || i == 0) {  // at a stop the reference is the next step's start
      EXPECT_NEAR(at.velocity.v_mps, p.samples[i].drive_v * p.profile.qdot[i], 1e-9) << i;
      EXPECT_NEAR(at.velocity.omega_rps, p.samples[i].drive_w * p.profile.qdot[i], 1e-9) << i;
    }
  }
  // ∫ v dt and ∫ |ω| dt over the reference: the path's length and its total turning.
  double length = 0.0, turned = 0.0, yaw_path = 0.0;
  for (std::size_t i = 1; i < p.samples.size(); ++i) yaw_path += std::abs(wrapAngle(p.samples[i].yaw_rad - p.samples[i - 1].yaw_rad));
  const double dt = 1e-4;
  for (double t = 0.5 * dt; t < ref.durationS(); t += dt) {
    const TrajectoryPoint at = ref.at(t);
    length += at.velocity.v_mps * dt;
    turned += std::abs(at.velocity.omega_rps) * dt;
  }
  EXPECT_NEAR(length, p.length_m, 1e-3);
  EXPECT_NEAR(turned, yaw_path, 1e-3);
  EXPECT_EQ(ref.at(-1.0).velocity.v_mps, 0.0);
  EXPECT_EQ(ref.at(ref.durationS() + 1.0).velocity.v_mps, 0.0);
  EXPECT_NEAR(ref.at(ref.durationS() + 1.0).pose.x_m, p.samples.back().x_m, 1e-12);
}

TEST(TrackingController, FeedsTheReferenceForwardOnItAndSteersBackToItOffIt) {
  const Scenario sc = oneSection({2.0, 3.0, 0.0}, {10.0, 3.0, 0.0}, {});
  const EnergyFloor floor(test::shippedConfig(), shippedPlanner(), sc, FloorOptions{}, room(14.0, 8.0));
  const FloorProfile p = floor.profile(0, {PathPiece::drive(8.0, 0.0, 0.0)}, ProfileObjective::kEnergy);
  ASSERT_TRUE(p.ok) << p.reason;
  const FloorTrajectory ref(p.samples, p.profile);
  TrackingGains g;
  g.lead_s = 0.0;
  const TrackingController c(g, 0.8, 1.0);
  const double t = 0.5 * ref.durationS();
  const TrajectoryPoint on = ref.at(t);
  const BodyVelocity u = c.command(ref, t, on.pose);
  EXPECT_NEAR(u.v_mps, on.velocity.v_mps, 1e-12);
  EXPECT_NEAR(u.omega_rps, 0.0, 1e-12);
  // 10 cm right of the line, heading along it: turn left; behind the reference: faster (up to max_vel_x).
  Pose2D right = on.pose;
  right.y_m -= 0.1;
  EXPECT_GT(c.command(ref, t, right).omega_rps, 0.05);
  Pose2D behind = on.pose;
  behind.x_m -= 0.05;
  EXPECT_GT(c.command(ref, 1.0, {ref.at(1.0).pose.x_m - 0.05, 3.0, 0.0}).v_mps, ref.at(1.0).velocity.v_mps);
  EXPECT_LE(c.command(ref, t, behind).v_mps, 0.8);
  // Ahead of a reference at rest: no reversing.
  EXPECT_EQ(c.command(ref, ref.durationS() + 1.0, {ref.endPose().x_m + 0.2, 3.0, 0.0}).v_mps, 0.0);
}

// --- driven in the simulator -------------------------------------------------------------------

TEST(FloorDrive, AStraightFreeSectionReachesTheGoalOnTheLineWithin3PercentAboveTheModelFloor) {
  const SgvConfig& sgv = test::shippedConfig();
  const PlannerParams& planner = shippedPlanner();
  const Scenario sc = oneSection({2.0, 3.0, 0.0}, {14.0, 3.0, 0.0}, {box(60.0, 0.2, 0.0)});
  const auto map = room(18.0, 6.0);
  const SectionFloor f = EnergyFloor(sgv, planner, sc, FloorOptions{}, map).solve(0);
  ASSERT_TRUE(f.ok) << f.reason;
  FloorDriver driver(sgv, shippedSim(), planner, sc, FloorDriveOptions{}, map);
  const FloorDrive d = driver.drive(0, f.floor);
  std::printf("straight %.2f m: model %.1f J %.2f s; driven %.1f J %.2f s %.2f m (ratio %.4f), lateral max %.2f cm "
              "RMS %.2f cm, along max %.2f cm, end %.3f m from the goal; idle %.1f copper %.1f drivetrain %.1f rolling "
              "%.1f + %.1f braking %.1f kinetic %.1f residual %.1f J\n",
              f.floor.length_m, f.floor.energy_j, f.floor.time_s, d.energy_j, d.time_s, d.distance_m, d.ratio(),
              100 * d.lateral_max_m, 100 * d.lateral_rms_m, 100 * d.along_max_m, d.goal_distance_m,
              d.breakdown.idle_j.sum(), d.breakdown.copper_j.sum(), d.breakdown.drivetrain_j.sum(),
              d.breakdown.wheel_rolling_j.sum(), d.breakdown.caster_rolling_j, d.breakdown.braking_j.sum(),
              d.breakdown.kinetic_j, d.breakdown.residual_j);
  EXPECT_TRUE(d.ok) << d.reason;
  EXPECT_TRUE(d.within_goal_tolerance) << d.reason;  // reaches the goal
  EXPECT_LT(d.end_offset_m, 0.02);                    // and the trajectory's end (measured 6 mm)
  EXPECT_EQ(d.model_energy_j, f.floor.energy_j);
  // The band [1.00, 1.03] of the model's floor. Below 1: the simulator has every loss the model has
  // (the same power model and resistances, SgvSimulator::power) and more (wheel spin inertia,
  // contact compliance, the velocity controller's tracking), so measuring less on the model's own
  // optimum would mean the two disagree on a shared term. Above: on a straight the extra is only
  // what starting and stopping add (measured 1.6 %); 3 % is about twice that, so a change that
  // doubles the simulator's extra losses or breaks the tracking fails here.
  EXPECT_GE(d.ratio(), 1.0);
  EXPECT_LE(d.ratio(), 1.03);
  // On the path within footprint_padding (2 cm; measured 0.6 cm): the floor's path keeps the padded
  // footprint clear, so tracking within the padding keeps the body where the floor checked it.
  EXPECT_LT(d.lateral_max_m, planner.footprint_padding);
  EXPECT_NEAR(d.distance_m, f.floor.length_m, 0.05);
  EXPECT_NEAR(d.time_s, f.floor.time_s, 1.0);
  EXPECT_NEAR(d.breakdown.total_j, d.energy_j, 1e-6 * d.energy_j);
}

TEST(FloorDrive, ACurvedSectionReachesTheGoalOnThePathWithin6PercentAboveTheModelFloor) {
  // A 90° left turn with a load off the centre line: straight, round, straight, heading +y.
  const SgvConfig& sgv = test::shippedConfig();
  const PlannerParams& planner = shippedPlanner();
  const Scenario sc = oneSection({2.0, 2.0, 0.0}, {7.0, 7.0, M_PI / 2}, {box(43.0, 0.29, -0.15)});
  const auto map = room(10.0, 10.0);
  const SectionFloor f = EnergyFloor(sgv, planner, sc, FloorOptions{}, map).solve(0);
  ASSERT_TRUE(f.ok) << f.reason;
  double max_kappa = 0.0;
  for (const PathSample& s : f.floor.samples) max_kappa = std::max(max_kappa, std::abs(s.drive_w));
  ASSERT_GT(max_kappa, 0.3);  // it is a curve
  FloorDriver driver(sgv, shippedSim(), planner, sc, FloorDriveOptions{}, map);
  for (const FloorProfile* p : {&f.floor, &f.least_time}) {
    const FloorDrive d = driver.drive(0, *p);
    std::printf("90° turn (%s) %.2f m: model %.1f J %.2f s; driven %.1f J %.2f s %.2f m (ratio %.4f), lateral max "
                "%.2f cm RMS %.2f cm, end %.3f m %.3f rad from the goal, settle %.2f s\n",
                p == &f.floor ? "floor" : "least time", p->length_m, p->energy_j, p->time_s, d.energy_j, d.time_s,
                d.distance_m, d.ratio(), 100 * d.lateral_max_m, 100 * d.lateral_rms_m, d.goal_distance_m,
                d.goal_yaw_error_rad, d.settle_s);
    EXPECT_TRUE(d.ok) << d.reason;
    EXPECT_TRUE(d.within_goal_tolerance) << d.reason;
    EXPECT_LT(d.end_offset_m, 0.02);  // measured 5-11 mm
    // At least the model (as on the straight); at most 6 % above it: the curve adds what turning costs
    // the simulator beyond the model (the yaw loop's tracking, the contacts' side slip) to the straight's 1.6 %,
    // measured 3.5 % (floor) and 4.4 % (least time); 6 % leaves 1.5 points over the larger.
    EXPECT_GE(d.ratio(), 1.0);
    EXPECT_LE(d.ratio(), 1.06);
    EXPECT_LT(d.lateral_max_m, planner.footprint_padding);  // as on the straight (measured ≤ 1.1 cm)
  }
}

TEST(FloorDrive, IsRepeatableForTheSameSeed) {
  const SgvConfig& sgv = test::shippedConfig();
  const Scenario sc = oneSection({2.0, 3.0, 0.0}, {8.0, 3.0, 0.0}, {box(30.0, 0.0, 0.1)});
  const auto map = room(12.0, 6.0);
  const SectionFloor f = EnergyFloor(sgv, shippedPlanner(), sc, FloorOptions{}, map).solve(0);
  ASSERT_TRUE(f.ok) << f.reason;
  FloorDriver driver(sgv, shippedSim(), shippedPlanner(), sc, FloorDriveOptions{}, map);
  const FloorDrive a = driver.drive(0, f.floor), b = driver.drive(0, f.floor);
  EXPECT_EQ(a.energy_j, b.energy_j);
  EXPECT_EQ(a.time_s, b.time_s);
  EXPECT_EQ(a.lateral_max_m, b.lateral_max_m);
}

}  // namespace
}  // namespace edwa
