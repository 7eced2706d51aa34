// The planner's view of obstacles: planner_node's LocalGrid from scans, the obstacle field's
// distances, the grid distances through free space. Heap allocations of this binary are counted
// (support/allocation_counter.hpp): refreshing the grid must make none.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <memory>
#include <random>
#include <utility>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "../support/allocation_counter.hpp"
#include "../support/planner_fixtures.hpp"
#include "energy_dwa_local_planner/planning/grid_distance.hpp"
#include "energy_dwa_local_planner/planning/local_grid.hpp"

namespace edwa {
namespace {

using namespace test;  // support/planner_fixtures.hpp: cfg, params, physics, Floor, straightPlan

TEST(LocalGrid, AFaceSeenAtAGrazingAngleKeepsItsCells) {
  // An open 10 × 5 m map; the lidar at (1, 1) looking along +x sees a wall along y ≈ 2 from the
  // side, at angles down to ~15°. Two scans put the wall in neighbouring cell rows (range noise):
  // the second scan's rays cross the first scan's row on their way, at a grazing angle, just
  // before their own hits. The face is still there, so the first row must stay marked.
  auto map = std::make_shared<const OccupancyMap>(200, 100, 0.05, 0.0, 0.0,
                                                  std::vector<OccupancyMap::Cell>(200 * 100, OccupancyMap::Cell::kFree));
  LocalGridParams gp;
  gp.window_m = 10.0;
  LocalGrid grid(map, gp);
  const auto wallScan = [](double wall_y) {
    LaserScanData scan;
    scan.angle_min_rad = 0.25;
    scan.angle_increment_rad = 0.0025;
    for (int k = 0; k < 500; ++k) scan.ranges.push_back(static_cast<float>((wall_y - 1.0) / std::sin(scan.angle_min_rad + k * scan.angle_increment_rad)));
    return scan;
  };
  const auto rowMarks = [&](double y) {
    grid.update(5.0, 2.5);
    int n = 0;
    for (double x = 1.525; x < 4.0; x += 0.05) n += grid.field().clearance(x, y) <= 0.0f;
    return n;
  };
  grid.addScan({1.0, 1.0, 0.0}, wallScan(2.02));  // row y ∈ [2.00, 2.05)
  const int first = rowMarks(2.025);
  EXPECT_EQ(first, 50);
  grid.addScan({1.0, 1.0, 0.0}, wallScan(2.07));  // the next row up
  EXPECT_EQ(rowMarks(2.075), 50);
  EXPECT_EQ(rowMarks(2.025), first);
}

// Found by test_hostile_messages: a scan claiming obstacles 0.4 m around the scanner in the front
// bumper marked cells under the robot's own body, which its scanner never sees to clear, and the
// SGV stood still for good. The body's cells are cleared (costmap_2d's footprint clearing), the
// rest stays.
TEST(LocalGrid, MarksUnderTheRobotsBodyAreClearedAndOthersStay) {
  auto map = std::make_shared<const OccupancyMap>(200, 100, 0.05, 0.0, 0.0,
                                                  std::vector<OccupancyMap::Cell>(200 * 100, OccupancyMap::Cell::kFree));
  LocalGrid grid(map, LocalGridParams());
  LaserScanData ring;  // hits 0.4 m all around a sensor at (3.8, 2.5)
  ring.angle_min_rad = -M_PI;
  ring.angle_increment_rad = 0.01;
  ring.ranges.assign(629, 0.4f);
  grid.addScan({3.8, 2.5, 0.0}, ring);
  const int before = grid.markedCells();
  ASSERT_GT(before, 40);
  const Pose2D robot{3.0, 2.5, 0.0};  // body 1.2 x 0.8 m: x in [2.4, 3.6], the ring's west arc inside
  grid.clearFootprint(robot, 1.2, 0.8);
  const int after = grid.markedCells();
  EXPECT_LT(after, before);
  EXPECT_GT(after, 0);
  grid.update(robot.x_m, robot.y_m);
  EXPECT_GT(grid.field().clearance(3.41, 2.5), 0.0f);   // was on the ring (3.8 - 0.4), under the body
  float east = 1.0f;  // the ring's east side, ahead of the body, stays marked
  for (float x = 4.1f; x < 4.3f; x += 0.01f) east = std::min(east, grid.field().clearance(x, 2.5f));
  EXPECT_LE(east, 0.0f);
}

// ObstacleField's own exact Euclidean distance transform (it runs in the control loop, where
// OpenCV's allocates) gives cv::distanceTransform's precise distances, on windows of several
// shapes and obstacle densities; without any lethal cell every distance is kNoObstacleM.
TEST(ObstacleField, DistancesAreOpenCvsPreciseTransformAndRecomputingAllocatesNothing) {
  std::mt19937 rng(7);
  const int sizes[][2] = {{1, 1}, {1, 9}, {9, 1}, {160, 160}, {97, 131}, {200, 40}};
  double worst = 0.0;
  int compared = 0;
  for (const auto& wh : sizes)
    for (const double density : {0.0005, 0.01, 0.1, 0.6, 1.0}) {
      ObstacleField f;
      f.resize(wh[0], wh[1], 0.05);
      std::bernoulli_distribution lethal(density);
      int n_lethal = 0;
      for (int j = 0; j < wh[1]; ++j)
        for (int i = 0; i < wh[0]; ++i) n_lethal += (f.lethal().at<std::uint8_t>(j, i) = lethal(rng) ? 255 : 0) != 0;
      const std::size_t before = g_allocations;
      f.recompute();
      EXPECT_EQ(g_allocations - before, 0u) << wh[0] << " x " << wh[1];
      if (n_lethal == 0) {
        for (int j = 0; j < wh[1]; ++j)
          for (int i = 0; i < wh[0]; ++i) ASSERT_EQ(f.distance().at<float>(j, i), ObstacleField::kNoObstacleM);
        continue;
      }
      cv::Mat free_cells, cv_distance;
      cv::compare(f.lethal(), 0, free_cells, cv::CMP_EQ);
      cv::distanceTransform(free_cells, cv_distance, cv::DIST_L2, cv::DIST_MASK_PRECISE);
      for (int j = 0; j < wh[1]; ++j)
        for (int i = 0; i < wh[0]; ++i) {
          const double expected = 0.05 * cv_distance.at<float>(j, i), got = f.distance().at<float>(j, i);
          worst = std::max(worst, std::abs(got - expected));
          ++compared;
          ASSERT_NEAR(got, expected, 1e-5) << "cell (" << i << ", " << j << ") of " << wh[0] << " x " << wh[1]
                                           << " at density " << density;
        }
    }
  std::printf("ObstacleField against cv::distanceTransform: %d cells, worst difference %.2e m\n", compared, worst);
}

// clearance(): the cell under a point inside the window, −1 outside it, at its edges, and for
// coordinates that are not numbers (a NaN must not become an index).
TEST(ObstacleField, ClearanceLooksUpTheCellUnderThePointAndIsMinusOneOutside) {
  ObstacleField f;
  f.resize(40, 20, 0.05);  // 2 m x 1 m
  f.setOrigin(-1.0, 3.0);
  f.lethal().at<std::uint8_t>(10, 0) = 255;  // cell (0, 10): x -1.00..-0.95, y 3.50..3.55
  f.recompute();
  EXPECT_FLOAT_EQ(f.clearance(-0.99f, 3.51f), 0.0f);
  EXPECT_FLOAT_EQ(f.clearance(-0.99f + 0.05f * 3, 3.51f), 0.15f);       // three cells along x
  EXPECT_NEAR(f.clearance(-0.99f + 0.05f * 3, 3.51f + 0.05f * 4), 0.25f, 1e-6f);  // (3, 4): 5 cells
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  for (const auto& xy : {std::pair<float, float>{-1.001f, 3.2f}, {0.999f + 0.002f, 3.2f}, {0.0f, 2.999f}, {0.0f, 4.0f},
                         {nan, 3.2f}, {0.0f, nan}, {inf, 3.2f}, {-inf, 3.2f}, {0.0f, inf}})
    EXPECT_EQ(f.clearance(xy.first, xy.second), -1.0f) << xy.first << ", " << xy.second;
  EXPECT_GE(f.clearance(0.999f, 3.999f), 0.0f);  // the last cell is inside
}

// planner_node's grid refresh (static map, marks, the window, the distances) allocates nothing.
TEST(LocalGrid, UpdateAllocatesNothing) {
  auto map = std::make_shared<const OccupancyMap>(200, 100, 0.05, 0.0, 0.0,
                                                  std::vector<OccupancyMap::Cell>(200 * 100, OccupancyMap::Cell::kFree));
  LocalGridParams gp;
  gp.window_m = 8.0;
  LocalGrid grid(map, gp);
  LaserScanData scan;
  scan.angle_min_rad = -1.0;
  scan.angle_increment_rad = 0.01;
  scan.ranges.assign(200, 2.0f);
  grid.addScan({5.0, 2.5, 0.0}, scan);
  grid.update(5.0, 2.5);  // warm
  const std::size_t before = g_allocations;
  for (int i = 0; i < 10; ++i) {
    grid.clearFootprint({5.0 + 0.01 * i, 2.5, 0.0}, 1.65, 0.76);
    grid.addScan({5.0 + 0.01 * i, 2.5, 0.0}, scan);
    grid.update(5.0 + 0.01 * i, 2.5);
  }
  EXPECT_EQ(g_allocations - before, 0u);
  // The scans' arcs, 2 m around where the scanner was (5.00 to 5.09 m), are in the field.
  const float c = grid.field().clearance(5.5f, 2.5f);
  EXPECT_GT(c, 1.4f);
  EXPECT_LT(c, 1.65f);
}

TEST(GridDistance, ChamferDistancesAroundWallsAndSoftWallsAndNoneIntoEnclosures) {
  // 4 × 4 m at 5 cm: the grid works on 10 cm cells. Seed in the cell at (0.05, 0.05).
  Floor floor(4.0, 4.0);
  GridDistance g;
  EXPECT_EQ(g.compute(floor.f, {{0.05, 0.05, 0.0}}, 0.0), 1);
  EXPECT_NEAR(g.cell(1.05, 0.05), 1.0, 1e-5);  // 10 straight steps of 5 fifths
  EXPECT_NEAR(g.cell(1.05, 1.05), 1.4, 1e-5);  // 10 diagonal steps of 7 fifths
  EXPECT_NEAR(g.cell(3.05, 1.05), 3.4, 1e-5);  // 10 diagonal and 20 straight steps
  // A wall from the floor's edge up to y = 3 m between x = 2.0 and 2.2: the way from the seed to
  // (3.05, 0.05) runs over its top: 190 fifths to the cell above the wall, 5 across it, 168 down
  // to the goal = 7.26 m (the straight line is 3 m). A wall clearance of 0 keeps the wall a wall.
  floor.box(2.0, 0.0, 2.2, 3.0);
  g.compute(floor.f, {{0.05, 0.05, 0.0}}, 0.0);
  const float around = g.cell(3.05, 0.05);
  EXPECT_NEAR(around, 7.26f, 1e-4);
  EXPECT_GE(g.cell(2.1, 1.0), g.unreachable());  // inside the wall
  // With a 0.3 m wall clearance the cells beside the wall cost 10× to cross: the way round grows,
  // but stays a way (soft, not impassable).
  g.compute(floor.f, {{0.05, 0.05, 0.0}}, 0.3);
  EXPECT_GT(g.cell(3.05, 0.05), around + 0.3f);
  EXPECT_LT(g.cell(3.05, 0.05), g.unreachable());
  // An enclosure: nothing inside it is reachable from outside; a seed inside reaches it.
  Floor box(4.0, 4.0);
  box.box(1.0, 1.0, 3.0, 1.2);
  box.box(1.0, 2.8, 3.0, 3.0);
  box.box(1.0, 1.0, 1.2, 3.0);
  box.box(2.8, 1.0, 3.0, 3.0);
  g.compute(box.f, {{0.05, 0.05, 0.0}}, 0.0);
  EXPECT_GE(g.cell(2.0, 2.0), g.unreachable());
  EXPECT_LT(g.cell(3.95, 3.95), g.unreachable());
  g.compute(box.f, {{2.0, 2.0, 0.0}}, 0.0);
  EXPECT_NEAR(g.cell(2.0, 2.0), 0.0, 1e-6);
  EXPECT_GE(g.cell(0.05, 0.05), g.unreachable());
}

}  // namespace
}  // namespace edwa
