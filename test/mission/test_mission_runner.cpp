// MissionRunner on a small world of its own: a loop back to the station driven through via points
// (the lab's kind of section), a section blocked by an unexpected wall (reported failed with its
// reason, the run goes on), and repeatability per seed.
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "../support/temp_dir.hpp"
#include "../support/test_config.hpp"
#include "energy_dwa_local_planner/mission/mission_runner.hpp"
#include "energy_dwa_local_planner/planning/planner_params.hpp"
#include "energy_dwa_local_planner/sim/sim_params.hpp"

namespace edwa {
namespace {

// A 12 m x 7 m room, 0.2 m walls, a 5 m x 0.4 m bench in the middle (x 3.5-8.5, y 3.3-3.7).
const char* kScenario = R"(name: loop_room
map: map.yaml
vehicle: table4_sgv
start: {x_m: 3.0, y_m: 1.4, yaw_rad: 0.0}
sections:
  - name: loop
    goal: {x_m: 3.0, y_m: 1.4, yaw_rad: 0.0}
    waypoints:
      - [6.0, 1.4]
      - [9.5, 1.4]
      - [10.4, 1.8]
      - [10.6, 2.5]
      - [10.6, 3.5]
      - [10.6, 4.5]
      - [10.4, 5.2]
      - [9.5, 5.6]
      - [6.0, 5.6]
      - [2.5, 5.6]
      - [1.6, 5.2]
      - [1.4, 4.5]
      - [1.4, 3.5]
      - [1.4, 2.5]
      - [1.6, 1.8]
      - [2.5, 1.4]
      - [3.0, 1.4]
    via: [[10.6, 3.5], [1.4, 3.5]]
    loads:
      - {preset: table5_container, x_m: 0.30, y_m: -0.12, z_m: 0.09}
  - name: blocked
    goal: {x_m: 9.0, y_m: 1.4, yaw_rad: 0.0}
    waypoints:
      - [9.0, 1.4]
    loads: []
  - name: after
    goal: {x_m: 9.5, y_m: 5.6, yaw_rad: 3.14159265}
    waypoints:
      - [9.5, 1.4]
      - [10.4, 1.8]
      - [10.6, 2.5]
      - [10.6, 4.5]
      - [10.4, 5.2]
      - [9.5, 5.6]
    loads: []
obstacles:
  # a wall across the whole room at x = 6 m, only on section `blocked`
  - {shape: box, x_m: 6.0, y_m: 3.5, yaw_rad: 0.0, length_m: 0.3, width_m: 6.6, height_m: 1.0, sections: [blocked]}
)";

std::string writeWorld() {
  static const test::TempDir folder("edwa_mission_test");  // for the whole run of this binary
  const std::string& dir = folder.path();
  const int w = 240, h = 140;  // 0.05 m cells
  std::ofstream pgm(dir + "/map.pgm", std::ios::binary);
  pgm << "P5\n" << w << " " << h << "\n255\n";
  for (int row = 0; row < h; ++row)
    for (int i = 0; i < w; ++i) {
      const double x = (i + 0.5) * 0.05, y = (h - row - 0.5) * 0.05;  // row 0 is the top
      const bool wall = x < 0.2 || y < 0.2 || x > 11.8 || y > 6.8;
      const bool bench = x > 3.5 && x < 8.5 && y > 3.3 && y < 3.7;
      pgm.put(static_cast<char>(wall || bench ? 0 : 254));
    }
  pgm.close();
  std::ofstream(dir + "/map.yaml") << "image: map.pgm\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
                                      "occupied_thresh: 0.65\nfree_thresh: 0.196\n";
  std::ofstream(dir + "/scenario.yaml") << kScenario;
  return dir + "/scenario.yaml";
}

class MissionRunnerTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const SgvConfig& sgv = test::shippedConfig();
    const Scenario sc = loadScenario(writeWorld(), sgv);
    const MissionRunner runner(sgv, loadSimParams(defaultSimConfigPath()), loadPlannerParams(defaultPlannerConfigPath()), sc,
                               MissionOptions{});
    const MissionVariant e{"E", 1.0, EnergyPredictor::kPhysics, LoadKnowledge::kEstimated};
    first_ = new MissionResult(runner.run(e, 7));
    again_ = new MissionResult(runner.run(e, 7));
    route_ = sc.sections[0].routeLengthM(sc.start);
  }
  static void TearDownTestSuite() {
    delete first_;
    delete again_;
  }
  static MissionResult *first_, *again_;
  static double route_;
};
MissionResult* MissionRunnerTest::first_ = nullptr;
MissionResult* MissionRunnerTest::again_ = nullptr;
double MissionRunnerTest::route_ = 0.0;

TEST_F(MissionRunnerTest, DrivesALoopBackToTheStationThroughItsViaPoints) {
  ASSERT_EQ(first_->sections.size(), 3u);
  const SectionResult& loop = first_->sections[0];
  EXPECT_TRUE(loop.success) << loop.reason;
  EXPECT_EQ(loop.collisions, 0);
  // The whole loop, not a goal "reached" where it started: about the route's length.
  EXPECT_GT(loop.distance_m, 0.8 * route_);  // DWA rounds the corners
  EXPECT_LT(loop.distance_m, 1.15 * route_);
  EXPECT_GT(loop.energy_j, 0.0);
  // Through the via points without stopping: the trace never stands still between leaving the
  // station and the last 1.5 m before it.
  bool left = false;
  int stopped = 0;
  for (const TraceSample& t : first_->trace) {
    if (t.section != 0) continue;
    const double from_station = std::hypot(t.x - 3.0, t.y - 1.4);
    if (from_station > 2.0) left = true;
    if (left && from_station > 1.5 && std::abs(t.v) < 0.02) ++stopped;
  }
  EXPECT_TRUE(left);
  EXPECT_EQ(stopped, 0);
}

TEST_F(MissionRunnerTest, ABlockedSectionFailsWithItsReasonAndTheRunGoesOn) {
  ASSERT_EQ(first_->sections.size(), 3u);
  const SectionResult& blocked = first_->sections[1];
  EXPECT_FALSE(blocked.success);
  EXPECT_FALSE(blocked.reason.empty());
  EXPECT_EQ(blocked.collisions, 0) << blocked.reason;
  const SectionResult& after = first_->sections[2];
  EXPECT_TRUE(after.success) << after.reason;
  EXPECT_EQ(after.collisions, 0);
  EXPECT_EQ(first_->failedSections(), 1);
}

// Every section carries the simulator's energy breakdown over that section: its total is the
// section's energy and the named buckets add up to it within 0.5 % (a loop of DWA driving, with
// turns and a stop at the station).
TEST_F(MissionRunnerTest, EachSectionsBreakdownAddsUpToItsEnergy) {
  for (const SectionResult& r : first_->sections) {
    if (r.energy_j <= 0.0) continue;
    const EnergyBreakdown& b = r.breakdown;
    EXPECT_TRUE(b.itemised);
    EXPECT_NEAR(b.total_j, r.energy_j, 1e-9 * r.energy_j) << r.name;
    EXPECT_NEAR(b.electrical_j.right, r.energy_right_j, 1e-9 * r.energy_j) << r.name;
    EXPECT_LT(std::abs(b.residual_j), 0.005 * b.total_j) << r.name << ": residual " << b.residual_j << " J of " << b.total_j;
    EXPECT_GT(b.idle_j.sum(), 0.0) << r.name;
  }
  const EnergyBreakdown& loop = first_->sections[0].breakdown;
  EXPECT_NEAR(loop.idle_j.sum(), 2 * test::shippedConfig().motor.idle_power_w * first_->sections[0].time_s, 1.0);
  EXPECT_GT(loop.turningShare(), 0.01);  // a loop turns through 360°
  EXPECT_GT(loop.wheel_rolling_j.sum(), 0.0);
  EXPECT_GT(loop.caster_rolling_j, 0.0);
}

TEST_F(MissionRunnerTest, TheSameSeedGivesTheSameMission) {
  ASSERT_EQ(first_->sections.size(), again_->sections.size());
  for (std::size_t k = 0; k < first_->sections.size(); ++k) {
    EXPECT_EQ(first_->sections[k].energy_j, again_->sections[k].energy_j) << k;
    EXPECT_EQ(first_->sections[k].time_s, again_->sections[k].time_s) << k;
    EXPECT_EQ(first_->sections[k].distance_m, again_->sections[k].distance_m) << k;
    EXPECT_EQ(first_->sections[k].reason, again_->sections[k].reason) << k;
  }
}

}  // namespace
}  // namespace edwa
