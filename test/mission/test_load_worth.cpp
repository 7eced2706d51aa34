// load_worth's cases (issue 12, item 3): the mirror image of a world is the world mirrored, a
// closed side sends the floor round the other one, and on a mirrored pair with the load to one
// side the floor with the true load says what physics says: the turn towards the load is the
// cheaper one (the heavier wheel is the inner wheel and rolls the shorter way).
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <unistd.h>

#include "../support/floor_fixtures.hpp"
#include "../support/test_config.hpp"
#include "energy_dwa_local_planner/dynamics/load_composition.hpp"
#include "energy_dwa_local_planner/floor/energy_floor.hpp"
#include "energy_dwa_local_planner/mission/load_worth.hpp"
#include "energy_dwa_local_planner/mission/mission_runner.hpp"
#include "energy_dwa_local_planner/planning/dwa_planner.hpp"
#include "energy_dwa_local_planner/sim/sim_params.hpp"
#include "energy_dwa_local_planner/map/occupancy_map.hpp"

namespace edwa {
namespace {

using test::shippedPlanner;

std::string workDir(const std::string& name) {
  const char* tmp = std::getenv("TMPDIR");
  return std::string(tmp && *tmp ? tmp : "/tmp") + "/edwa_test_load_worth_" + std::to_string(::getpid()) + "/" + name;
}

const Scenario& corridor() {
  static const Scenario sc = loadScenario(scenarioPath("corridor"), test::shippedConfig());
  return sc;
}

const Scenario& obstacleWorld() {
  static const Scenario sc = loadScenario(scenarioPath("obstacle"), test::shippedConfig());
  return sc;
}

TEST(LoadWorth, MirrorScenarioMirrorsMapRouteObstaclesAndLoads) {
  const Scenario& sc = corridor();
  const Scenario m = mirrorScenario(sc, workDir("mirror"));
  const OccupancyMap a = OccupancyMap::load(sc.map_path), b = OccupancyMap::load(m.map_path);
  ASSERT_EQ(a.width(), b.width());
  ASSERT_EQ(a.height(), b.height());
  int differing = 0;
  for (int j = 0; j < a.height(); ++j)
    for (int i = 0; i < a.width(); ++i) differing += a.occupied(i, j) != b.occupied(i, a.height() - 1 - j);
  EXPECT_EQ(differing, 0);
  const double yc = a.originY() + 0.5 * a.height() * a.resolution();
  EXPECT_NEAR(m.start.y_m, 2 * yc - sc.start.y_m, 1e-12);
  ASSERT_EQ(m.sections.size(), sc.sections.size());
  EXPECT_NEAR(m.sections[0].goal.yaw_rad, -sc.sections[0].goal.yaw_rad, 1e-12);  // the left turn is now a right turn
  for (std::size_t k = 0; k < sc.sections[0].waypoints.size(); ++k) {
    EXPECT_DOUBLE_EQ(m.sections[0].waypoints[k].x_m, sc.sections[0].waypoints[k].x_m);
    EXPECT_NEAR(m.sections[0].waypoints[k].y_m, 2 * yc - sc.sections[0].waypoints[k].y_m, 1e-12);
  }
  ASSERT_EQ(m.sections[0].loads.size(), sc.sections[0].loads.size());
  for (std::size_t k = 0; k < sc.sections[0].loads.size(); ++k)
    EXPECT_DOUBLE_EQ(m.sections[0].loads[k].y_m, -sc.sections[0].loads[k].y_m);
}

TEST(LoadWorth, AClosedSideSendsTheFloorRoundTheOther) {
  const Scenario& sc = obstacleWorld();
  const OccupancyMap map = OccupancyMap::load(sc.map_path);
  const double y0 = map.originY(), y1 = y0 + map.height() * map.resolution();
  const Obstacle& o = sc.obstacles.at(0);
  for (const Side closed : {Side::kLeft, Side::kRight}) {
    const Scenario forced = blockSide(sc, 0, closed, y0, y1);
    ASSERT_EQ(forced.obstacles.size(), sc.obstacles.size() + 1);
    const SectionFloor f = EnergyFloor(test::shippedConfig(), shippedPlanner(), forced, FloorOptions{}).solve(0);
    ASSERT_TRUE(f.ok) << f.reason;
    std::vector<double> xs, ys;
    for (const PathSample& s : f.floor.samples) xs.push_back(s.x_m), ys.push_back(s.y_m);
    EXPECT_EQ(passSide(xs, ys, o.x_m, o.y_m), closed == Side::kLeft ? Side::kRight : Side::kLeft) << toString(closed);
  }
}

// The corridor's 90° left turn and its mirror image (a right turn) with a 150 kg box 0.22 m left
// of the centre line: CoM_g 0.15 m left of P puts more of the weight on the left wheel and the
// left casters (support_loads.hpp), and in a left turn those are on the inside and roll the
// shorter way, so rolling resistance takes less. Moving the box to the right reverses the order.
// (In steady motion eq. 6 has no term in CoM_y at all: r_y enters only with v̇ and ω̇.)
TEST(LoadWorth, OnAMirroredPairTheTurnTowardsTheLoadCostsLessWithTheTrueLoad) {
  const SgvConfig& sgv = test::shippedConfig();
  const Scenario mirrored = mirrorScenario(corridor(), workDir("pair"));
  double gap_left_load = 0.0;
  for (const double y : {0.22, -0.22}) {
    const std::vector<BoxLoad> load = massBox(150.0, 0.30, y, 0.40, 0.30, 0.25);
    const Scenario left_turn = withLoads(corridor(), load, "_load");
    const Scenario right_turn = withLoads(mirrored, load, "_load");
    const SectionFloor l = EnergyFloor(sgv, shippedPlanner(), left_turn, FloorOptions{}).solve(0);
    const SectionFloor r = EnergyFloor(sgv, shippedPlanner(), right_turn, FloorOptions{}).solve(0);
    ASSERT_TRUE(l.ok) << l.reason;
    ASSERT_TRUE(r.ok) << r.reason;
    std::printf("load y %+.2f m: floor left turn %.2f J, right turn %.2f J\n", y, l.floor.energy_j, r.floor.energy_j);
    if (y > 0) {
      EXPECT_LT(l.floor.energy_j, r.floor.energy_j) << "load on the left: the left turn should cost less";
      gap_left_load = r.floor.energy_j - l.floor.energy_j;
    } else {
      EXPECT_LT(r.floor.energy_j, l.floor.energy_j) << "load on the right: the right turn should cost less";
      // The vehicle's own CoM_i (2 cm right of P) is not mirrored; the gap is much larger than
      // what that changes, so the two gaps agree in size to within a third.
      EXPECT_NEAR(l.floor.energy_j - r.floor.energy_j, gap_left_load, gap_left_load / 3.0);
    }
  }
}

// E-norm and E-oracle-norm (MissionVariant::energy_scale_per_mass): δ is energy_scale × unloaded
// mass / the assumed load's mass from the moment the load is set: at the station for the oracle,
// when the estimate arrives for E (the nominal δ until then).
TEST(LoadWorth, EnergyScalePerMassFollowsTheAssumedLoad) {
  const SgvConfig& sgv = test::shippedConfig();
  Scenario sc = withLoads(obstacleWorld(), massBox(100.0, 0.30, 0.0, 0.40, 0.30, 0.25), "_short");
  sc.obstacles.clear();
  sc.sections[0].goal = {12.0, sc.start.y_m, 0.0};  // 10 m: the estimate arrives on the way
  sc.sections[0].waypoints = {{4.0, sc.start.y_m}, {6.0, sc.start.y_m}, {8.0, sc.start.y_m}, {10.0, sc.start.y_m}, {12.0, sc.start.y_m}};
  const double delta = 3.0, m0 = sgv.vehicle(sc.vehicle).own.mass_kg;
  const double m = composeLoads(sgv.vehicle(sc.vehicle), sc.sections[0].loads).inertial.mass_kg;
  for (const LoadKnowledge k : {LoadKnowledge::kOracle, LoadKnowledge::kEstimated}) {
    std::vector<double> scales;
    MissionOptions options;
    options.cycle_observer = [&](const CycleView& v) { scales.push_back(v.planner.params().energy_scale); };
    const MissionRunner runner(sgv, loadSimParams(defaultSimConfigPath()), shippedPlanner(), sc, options);
    const MissionResult r = runner.run({"norm", delta, EnergyPredictor::kPhysics, k, true}, 1);
    ASSERT_TRUE(r.sections.at(0).success) << r.sections[0].reason;
    ASSERT_GT(scales.size(), 10u);
    if (k == LoadKnowledge::kOracle) {
      EXPECT_NEAR(scales.front(), delta * m0 / m, 1e-9);
      EXPECT_NEAR(scales.back(), delta * m0 / m, 1e-9);
    } else {
      const SectionResult& s = r.sections[0];
      ASSERT_TRUE(s.est_quality == "good" || s.est_quality == "weak") << s.est_quality;  // what the planner takes
      EXPECT_NEAR(scales.front(), delta, 1e-9);                      // nominal until the estimate
      EXPECT_NEAR(scales.back(), delta * m0 / s.est_mass_kg, 1e-9);  // then the estimate's mass
      EXPECT_NEAR(s.est_mass_kg, m, 0.05 * m);
      std::printf("estimate %.1f kg (%s) of %.1f kg: δ %.3f -> %.3f\n", s.est_mass_kg, s.est_quality.c_str(), m, scales.front(), scales.back());
    }
  }
}

}  // namespace
}  // namespace edwa
