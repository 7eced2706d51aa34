// The lidar's voxel walk over its flat slice (issue 15) against OctoMap's OcTree::castRay, which
// it replaced: the same ranges to the bit on every world and section, from poses anywhere on the
// maps (in the open, beside walls, inside them, off the map), and the distances of simple
// geometry worked out by hand.
#include <cmath>
#include <cstring>
#include <iostream>
#include <random>

#include <gtest/gtest.h>

#include "../support/allocation_counter.hpp"
#include "../support/test_config.hpp"
#include "energy_dwa_local_planner/sim/lidar.hpp"
#include "energy_dwa_local_planner/map/occupancy_map.hpp"
#include "energy_dwa_local_planner/map/scenario.hpp"
#include "energy_dwa_local_planner/sim/sgv_simulator.hpp"
#include "energy_dwa_local_planner/sim/sim_params.hpp"

namespace edwa {
namespace {

LidarParams shippedLidar() { return loadSimParams(test::sourcePath("config/sim.yaml")).lidar; }

struct Comparison {
  int scans = 0, rays = 0, hits = 0, differing_scans = 0;
};

// Scans from `poses` random poses on the map with both walks, the same RNG seed for each (the
// noise is drawn per hit, so equal hits draw equal noise).
void compareScans(const Lidar& lidar, const OccupancyMap& map, int poses, std::uint64_t seed, Comparison& c) {
  std::mt19937_64 pick(seed);
  const double x0 = map.originX() - 1.0, x1 = map.originX() + map.width() * map.resolution() + 1.0;
  const double y0 = map.originY() - 1.0, y1 = map.originY() + map.height() * map.resolution() + 1.0;
  std::uniform_real_distribution<double> ux(x0, x1), uy(y0, y1), uyaw(-M_PI, M_PI);
  LaserScanData fast, reference;
  for (int k = 0; k < poses; ++k) {
    const Pose2D pose{ux(pick), uy(pick), uyaw(pick)};
    std::mt19937_64 rng_a(seed + k), rng_b(seed + k);
    lidar.scan(pose, 1.0, rng_a, fast);
    lidar.scanWithOctreeCastRay(pose, 1.0, rng_b, reference);
    ++c.scans;
    c.rays += static_cast<int>(fast.ranges.size());
    for (const float r : fast.ranges) c.hits += std::isfinite(r) ? 1 : 0;
    const bool same = fast.ranges.size() == reference.ranges.size() &&
                      std::memcmp(fast.ranges.data(), reference.ranges.data(), fast.ranges.size() * sizeof(float)) == 0;
    if (!same) {
      ++c.differing_scans;
      for (std::size_t i = 0; i < fast.ranges.size() && c.differing_scans <= 3; ++i)
        if (std::memcmp(&fast.ranges[i], &reference.ranges[i], sizeof(float)) != 0)
          ADD_FAILURE() << map.source() << " pose (" << pose.x_m << ", " << pose.y_m << ", " << pose.yaw_rad << ") ray " << i
                        << ": " << fast.ranges[i] << " m, castRay " << reference.ranges[i] << " m";
    }
    EXPECT_EQ(rng_a(), rng_b());  // the same noise drawn
  }
}

TEST(Lidar, WalkGivesCastRaysRangesBitForBitOnEveryWorldAndSection) {
  for (const char* world : {"warehouse", "lab", "obstacle", "corridor"}) {
    const Scenario sc = loadScenario(scenarioPath(world), test::shippedConfig());
    const OccupancyMap map = OccupancyMap::load(sc.map_path);
    for (const bool noise : {false, true}) {
      LidarParams p = shippedLidar();
      if (!noise) p.noise_std_m = 0.0;
      Lidar lidar(p, &map, sc.obstacles);
      Comparison c;
      compareScans(lidar, map, 60, 7, c);  // section "": every obstacle
      for (const Section& s : sc.sections) {
        lidar.setSection(s.name);
        compareScans(lidar, map, 30, 11 + c.scans, c);
      }
      std::cout << "  " << world << (noise ? " (noise)" : "") << ": " << c.scans << " scans, " << c.rays << " rays, "
                << c.hits << " hits, " << c.differing_scans << " scans differing\n";
      EXPECT_EQ(c.differing_scans, 0) << world;
      EXPECT_GT(c.hits, c.rays / 4) << world;       // walls were seen ...
      EXPECT_LT(c.hits, c.rays - c.rays / 20) << world;  // ... and open space beyond the range
    }
  }
}

TEST(Lidar, ShortAndLongRangesAndOtherMountsGiveCastRaysRanges) {
  const Scenario sc = loadScenario(scenarioPath("warehouse"), test::shippedConfig());
  const OccupancyMap map = OccupancyMap::load(sc.map_path);
  for (const double range : {0.3, 2.0, 30.0}) {
    LidarParams p = shippedLidar();
    p.range_max_m = range;
    p.rays = 720;
    p.fov_rad = 2.0 * M_PI;
    p.x_m = -0.13, p.y_m = 0.21, p.yaw_rad = 0.4, p.z_m = 0.5;
    Lidar lidar(p, &map, sc.obstacles);
    Comparison c;
    compareScans(lidar, map, 40, 3, c);
    EXPECT_EQ(c.differing_scans, 0) << "range " << range;
  }
}

// A map built in code: free 10 m x 10 m with a wall of cells at x in [6, 6.5) m.
OccupancyMap wallMap() {
  const int w = 200, h = 200;
  std::vector<OccupancyMap::Cell> cells(static_cast<std::size_t>(w) * h, OccupancyMap::Cell::kFree);
  for (int j = 0; j < h; ++j)
    for (int i = 120; i < 130; ++i) cells[static_cast<std::size_t>(j) * w + i] = OccupancyMap::Cell::kOccupied;
  return OccupancyMap(w, h, 0.05, 0.0, 0.0, std::move(cells));
}

TEST(Lidar, RangesToAWallAndACylinderAreTheGeometrys) {
  const OccupancyMap map = wallMap();
  LidarParams p = shippedLidar();
  p.noise_std_m = 0.0;
  p.x_m = p.y_m = p.yaw_rad = 0.0;
  p.rays = 3;
  p.fov_rad = M_PI / 2;  // -45°, 0, +45°
  Obstacle post;
  post.shape = Obstacle::Shape::kCylinder;
  post.x_m = 3.0, post.y_m = 1.0, post.radius_m = 0.3, post.height_m = 1.0;
  Lidar lidar(p, &map, {post});
  std::mt19937_64 rng(1);
  LaserScanData scan;
  lidar.scan({2.0, 3.0, 0.0}, 0.0, rng, scan);  // 4 m before the wall's face
  EXPECT_NEAR(scan.ranges[1], 4.0, 1e-5);
  EXPECT_NEAR(scan.ranges[2], 4.0 * std::sqrt(2.0), 1e-4);  // +45° to the wall's face
  // -45°: the ray passes 0.71 m from the post's centre (radius 0.3 m) and leaves the map at
  // (5, 0), before the wall: nothing within 10 m (off the map is unknown, not occupied).
  EXPECT_TRUE(std::isinf(scan.ranges[0]));
  // Facing the post from 2 m: its surface at 1.7 m, within one voxel (the rasterised circle).
  lidar.scan({1.0, 1.0, 0.0}, 0.0, rng, scan);
  EXPECT_NEAR(scan.ranges[1], 1.7, 0.05);
  // Out of range: the wall 5.5 m away with a 5 m lidar.
  p.range_max_m = 5.0;
  Lidar short_lidar(p, &map, {});
  short_lidar.scan({0.5, 3.0, 0.0}, 0.0, rng, scan);
  EXPECT_TRUE(std::isinf(scan.ranges[1]));
  short_lidar.scan({1.5, 3.0, 0.0}, 0.0, rng, scan);
  EXPECT_NEAR(scan.ranges[1], 4.5, 1e-5);
}

TEST(Lidar, WithoutAMapOnlyTheObstaclesAreSeen) {
  LidarParams p = shippedLidar();
  p.noise_std_m = 0.0;
  Obstacle box;
  box.shape = Obstacle::Shape::kBox;
  box.x_m = 4.0, box.y_m = 0.0, box.length_m = 1.0, box.width_m = 2.0, box.height_m = 1.0;
  Lidar lidar(p, nullptr, {box});
  std::mt19937_64 rng(1), rng_ref(1);
  LaserScanData scan, reference;
  lidar.scan({0.0, 0.0, 0.0}, 0.0, rng, scan);
  lidar.scanWithOctreeCastRay({0.0, 0.0, 0.0}, 0.0, rng_ref, reference);
  EXPECT_NEAR(scan.ranges[scan.ranges.size() / 2], 3.5 - p.x_m, 0.05);
  EXPECT_EQ(0, std::memcmp(scan.ranges.data(), reference.ranges.data(), scan.ranges.size() * sizeof(float)));
  lidar.setSection("none");  // still present: it lists no section
  Lidar empty(p, nullptr, {});
  empty.scan({0.0, 0.0, 0.0}, 0.0, rng, scan);
  for (const float r : scan.ranges) EXPECT_TRUE(std::isinf(r));
}

// The hot path allocates nothing (operator new; ODE's own arena is malloc'd and reused): steps
// with their contacts, broad phase and controller ticks, and the scans every 100th step.
TEST(Lidar, ScansAndSimulatorStepsAllocateNothing) {
  const Scenario sc = loadScenario(scenarioPath("warehouse"), test::shippedConfig());
  auto map = std::make_shared<const OccupancyMap>(OccupancyMap::load(sc.map_path));
  SimParams p = loadSimParams(test::sourcePath("config/sim.yaml"));
  p.lidar.enabled = true;
  SgvSimulator sim(test::shippedConfig(), p, test::shippedConfig().vehicle(sc.vehicle), map, sc.obstacles);
  sim.reset(sc.start);
  sim.setSection(sc.sections[0].name);
  sim.setLoads(sc.sections[0].loads);
  sim.commandVelocity({0.5, 0.1});
  sim.run(0.3);  // buffers sized by the first scans
  const std::size_t before = g_allocations;
  const std::uint64_t scans = sim.scanSequence();
  for (int k = 0; k < 2000; ++k) {
    if (k % 20 == 0) sim.commandVelocity({0.5, 0.1});
    sim.step();
  }
  EXPECT_EQ(g_allocations - before, 0u);
  EXPECT_EQ(sim.scanSequence() - scans, 20u);
}

}  // namespace
}  // namespace edwa
