#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "../support/temp_dir.hpp"
#include "../support/test_config.hpp"
#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/dynamics/load_composition.hpp"
#include "energy_dwa_local_planner/map/occupancy_map.hpp"
#include "energy_dwa_local_planner/map/scenario.hpp"

namespace edwa {
namespace {

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InvalidInput& err) {
    return err.what();
  }
  return "<no error>";
}

// A 4 × 3 map in a temp folder: row 0 of the image is the top (highest y).
struct TempMap {
  test::TempDir folder{"edwa_map_test"};
  std::string dir = folder.path();
  std::string yaml;
  TempMap(const std::string& yaml_text, bool write_image = true) {
    if (write_image) {
      cv::Mat img(3, 4, CV_8UC1, cv::Scalar(254));
      img.at<uchar>(0, 0) = 0;    // top-left: occupied
      img.at<uchar>(2, 3) = 0;    // bottom-right: occupied
      img.at<uchar>(1, 1) = 205;  // unknown (p = 0.196..0.65)
      cv::imwrite(dir + "/m.png", img);
    }
    yaml = dir + "/m.yaml";
    std::ofstream(yaml) << yaml_text;
  }
};

TEST(OccupancyMap, LoadsMapServerYamlWithImageRowsFlipped) {
  TempMap t("image: m.png\nresolution: 0.5\norigin: [-1.0, 2.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
  const OccupancyMap map = OccupancyMap::load(t.yaml);
  EXPECT_EQ(map.width(), 4);
  EXPECT_EQ(map.height(), 3);
  EXPECT_DOUBLE_EQ(map.resolution(), 0.5);
  EXPECT_TRUE(map.occupied(0, 2));   // image top-left is the map's top row
  EXPECT_TRUE(map.occupied(3, 0));   // image bottom-right is row 0
  EXPECT_EQ(map.at(1, 1), OccupancyMap::Cell::kUnknown);
  EXPECT_EQ(map.at(2, 1), OccupancyMap::Cell::kFree);
  EXPECT_TRUE(map.occupiedAt(-0.9, 3.4));  // cell (0, 2) spans x −1..−0.5, y 3..3.5
  EXPECT_FALSE(map.occupiedAt(0.2, 2.2));
  EXPECT_TRUE(map.occupiedAt(100.0, 0.0));  // outside counts as occupied
}

TEST(OccupancyMap, NegateSwapsFreeAndOccupied) {
  TempMap t("image: m.png\nresolution: 0.5\norigin: [0, 0, 0]\nnegate: 1\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
  const OccupancyMap map = OccupancyMap::load(t.yaml);
  EXPECT_FALSE(map.occupied(0, 2));
  EXPECT_TRUE(map.occupied(2, 1));
}

TEST(OccupancyMap, BadFilesNameTheFieldAndValue) {
  EXPECT_NE(errorOf([] { OccupancyMap::load("/nonexistent/map.yaml"); }).find("/nonexistent/map.yaml"), std::string::npos);
  TempMap no_image("image: missing.png\nresolution: 0.05\norigin: [0, 0, 0]\n", false);
  std::string msg = errorOf([&] { OccupancyMap::load(no_image.yaml); });
  EXPECT_NE(msg.find("image = '" + no_image.dir + "/missing.png'"), std::string::npos) << msg;
  TempMap bad_res("image: m.png\nresolution: -0.05\norigin: [0, 0, 0]\n");
  msg = errorOf([&] { OccupancyMap::load(bad_res.yaml); });
  EXPECT_NE(msg.find("resolution = -0.05"), std::string::npos) << msg;
  TempMap bad_origin("image: m.png\nresolution: 0.05\norigin: [0, zero, 0]\n");
  msg = errorOf([&] { OccupancyMap::load(bad_origin.yaml); });
  EXPECT_NE(msg.find("origin[1] = 'zero'"), std::string::npos) << msg;
  TempMap rotated("image: m.png\nresolution: 0.05\norigin: [0, 0, 0.3]\n");
  EXPECT_NE(errorOf([&] { OccupancyMap::load(rotated.yaml); }).find("origin[2] = 0.3"), std::string::npos);
  TempMap typo("image: m.png\nresolution: 0.05\norigin: [0, 0, 0]\nnegat: 1\n");
  EXPECT_NE(errorOf([&] { OccupancyMap::load(typo.yaml); }).find("negat = unknown field"), std::string::npos);
}

TEST(OccupancyMap, RectanglesCoverExactlyTheOccupiedCells) {
  const OccupancyMap map = OccupancyMap::load(test::sourcePath("worlds/warehouse/map.yaml"));
  std::vector<int> cover(map.cells().size(), 0);
  const auto rects = map.occupiedRectangles();
  for (const auto& r : rects)
    for (int j = r.j0; j <= r.j1; ++j)
      for (int i = r.i0; i <= r.i1; ++i) ++cover[static_cast<std::size_t>(j) * map.width() + i];
  std::size_t occupied = 0;
  for (int j = 0; j < map.height(); ++j)
    for (int i = 0; i < map.width(); ++i) {
      const int c = cover[static_cast<std::size_t>(j) * map.width() + i];
      ASSERT_EQ(c, map.occupied(i, j) ? 1 : 0) << "cell " << i << ", " << j;
      occupied += map.occupied(i, j);
    }
  EXPECT_GT(occupied, 1000u);
  EXPECT_LT(rects.size(), occupied / 50);  // merged, not one box per cell
}

TEST(Scenario, ShippedWorldsLoadWithValidLoadSets) {
  const SgvConfig& cfg = test::shippedConfig();
  for (const char* world : {"obstacle", "corridor", "warehouse", "lab"}) {
    const Scenario sc = loadScenario(scenarioPath(world), cfg);
    EXPECT_EQ(sc.name, world);
    const OccupancyMap map = OccupancyMap::load(sc.map_path);
    EXPECT_FALSE(map.occupiedAt(sc.start.x_m, sc.start.y_m)) << world;
    for (const Section& s : sc.sections) {
      EXPECT_FALSE(map.occupiedAt(s.goal.x_m, s.goal.y_m)) << world << " " << s.name;
      EXPECT_NO_THROW(composeLoads(cfg.vehicle(sc.vehicle), s.loads));
    }
  }
  const Scenario wh = loadScenario(scenarioPath("warehouse"), cfg);
  ASSERT_EQ(wh.sections.size(), 6u);
  double total = 0.0;
  for (std::size_t k = 0; k < wh.sections.size(); ++k) total += wh.sections[k].routeLengthM(wh.sectionStart(k));
  EXPECT_NEAR(total, 110.0, 5.0);  // "about 110 m of route"
  // Table 2's masses per section.
  const double masses[] = {150, 125, 165, 133, 145, 115};
  for (std::size_t k = 0; k < 6; ++k)
    EXPECT_NEAR(composeLoads(cfg.vehicle(wh.vehicle), wh.sections[k].loads).inertial.mass_kg, masses[k], 1e-9);
  EXPECT_GE(wh.obstacles.size(), 5u);
}

TEST(Scenario, ShippedWorldsStartsAndGoalsHaveRoomForTheBody) {
  const SgvConfig& cfg = test::shippedConfig();
  for (const char* world : {"obstacle", "corridor", "warehouse", "lab"}) {
    const Scenario sc = loadScenario(scenarioPath(world), cfg);
    EXPECT_NO_THROW(requireFreePoses(sc, OccupancyMap::load(sc.map_path), cfg.vehicle(sc.vehicle))) << world;
  }
}

TEST(Scenario, AStartInAWallOrOffTheMapIsRejectedAtLoad) {
  const SgvConfig& cfg = test::shippedConfig();
  Scenario sc = loadScenario(scenarioPath("obstacle"), cfg);
  const OccupancyMap map = OccupancyMap::load(sc.map_path);
  const VehicleSpec& v = cfg.vehicle(sc.vehicle);
  // A wall cell of the map: the first occupied one.
  int wi = -1, wj = -1;
  for (int j = 0; j < map.height() && wi < 0; ++j)
    for (int i = 0; i < map.width() && wi < 0; ++i)
      if (map.occupied(i, j)) wi = i, wj = j;
  ASSERT_GE(wi, 0);
  Scenario in_wall = sc;
  in_wall.start = {map.centerX(wi), map.centerY(wj), 0.0};
  std::string msg = errorOf([&] { requireFreePoses(in_wall, map, v); });
  EXPECT_NE(msg.find(": start = ("), std::string::npos) << msg;
  EXPECT_TRUE(msg.find("covers the occupied map cell") != std::string::npos || msg.find("outside the map") != std::string::npos)
      << msg;
  Scenario off_map = sc;
  off_map.sections.back().goal = {1e6, 0.0, 0.0};
  msg = errorOf([&] { requireFreePoses(off_map, map, v); });
  EXPECT_NE(msg.find("sections." + sc.sections.back().name + ".goal = (1e+06, 0, 0)"), std::string::npos) << msg;
  EXPECT_NE(msg.find("the body reaches outside the map"), std::string::npos) << msg;
  // A 1 x 1 map has no room for the SGV anywhere.
  const OccupancyMap tiny(1, 1, 0.05, 0.0, 0.0, {OccupancyMap::Cell::kFree});
  EXPECT_NE(errorOf([&] { requireFreePoses(sc, tiny, v); }).find("outside the map"), std::string::npos);
  // The body, not just its centre: 0.3 m from a wall the 0.76 m wide SGV covers it, sideways.
  const OccupancyMap strip(100, 40, 0.05, 0.0, 0.0, [] {
    std::vector<OccupancyMap::Cell> cells(4000, OccupancyMap::Cell::kFree);
    for (int i = 0; i < 100; ++i) cells[20 * 100 + i] = OccupancyMap::Cell::kOccupied;  // a wall along y = 1.0
    return cells;
  }());
  EXPECT_EQ(strip.bodyProblem({2.5, 0.55, 0.0}, 1.65, 0.76), "");
  EXPECT_NE(strip.bodyProblem({2.5, 0.70, 0.0}, 1.65, 0.76).find("the body covers the occupied map cell at (1.67"), std::string::npos);
  EXPECT_NE(strip.bodyProblem({2.5, 0.55, M_PI / 2}, 1.65, 0.76), "");  // turned, it reaches the wall
  EXPECT_NE(strip.bodyProblem({NAN, 0.5, 0.0}, 1.65, 0.76), "");
}

TEST(Scenario, LabCarriesTable3LoadSets) {
  const SgvConfig& cfg = test::shippedConfig();
  const Scenario lab = loadScenario(scenarioPath("lab"), cfg);
  ASSERT_EQ(lab.sections.size(), 6u);
  // Table 3's total mass and real CoM_g (cm) per attempt: table4_sgv + stacked containers.
  const double masses[] = {174.5, 156, 156, 174.5, 174.5, 156};
  const double rx[] = {10.3, 12.5, -15, -9.8, 0.8, 12.6}, ry[] = {5.5, -6.5, 4.5, -6.3, 1.2, -6.3};
  for (std::size_t k = 0; k < 6; ++k) {
    const Section& s = lab.sections[k];
    EXPECT_EQ(s.name, "attempt" + std::to_string(k + 1));
    const InertialParams g = composeLoads(cfg.vehicle(lab.vehicle), s.loads).inertial;
    EXPECT_NEAR(g.mass_kg, masses[k], 1e-9) << s.name;
    EXPECT_NEAR(g.com_x_m, rx[k] / 100, 0.005) << s.name;
    EXPECT_NEAR(g.com_y_m, ry[k] / 100, 0.005) << s.name;
    // Each attempt is the same loop from the station back to it.
    EXPECT_NEAR(s.goal.x_m, lab.start.x_m, 1e-9) << s.name;
    EXPECT_NEAR(s.goal.y_m, lab.start.y_m, 1e-9) << s.name;
    EXPECT_NEAR(s.routeLengthM(lab.sectionStart(k)), 53.0, 53.0 * 0.15) << s.name;  // DT / 28
  }
  ASSERT_EQ(lab.obstacles.size(), 2u);
  for (const Obstacle& o : lab.obstacles) EXPECT_TRUE(o.sections.empty());  // on every attempt
  // Waypoints 1 (right side) and 2 (left side) are passed without stopping: via points; so are
  // the route points r1-r3 (top aisle, right side, middle aisle again) that keep a shortest-path
  // global planner on the figure of eight.
  const double via[5][2] = {{12.55, 2.4}, {1.45, 6.0}, {9.275, 8.6}, {12.55, 6.0}, {4.725, 5.0}};
  for (const Section& s : lab.sections) {
    ASSERT_EQ(s.via.size(), 5u) << s.name;
    for (int i = 0; i < 5; ++i) {
      EXPECT_NEAR(s.waypoints[s.via[i]].x_m, via[i][0], 1e-9) << s.name << " via " << i;
      EXPECT_NEAR(s.waypoints[s.via[i]].y_m, via[i][1], 1e-9) << s.name << " via " << i;
    }
    for (int i = 1; i < 5; ++i) EXPECT_GT(s.via[i], s.via[i - 1]);  // in route order
  }
}

// Free map cells within r of (x, y): true when none is occupied.
bool clearWithin(const OccupancyMap& map, double x, double y, double r) {
  for (double dx = -r; dx <= r; dx += map.resolution() / 2)
    for (double dy = -r; dy <= r; dy += map.resolution() / 2)
      if (dx * dx + dy * dy <= r * r && map.occupiedAt(x + dx, y + dy)) return false;
  return true;
}

TEST(Scenario, LabRouteIsFreeAndItsObstaclesAreUnexpected) {
  const SgvConfig& cfg = test::shippedConfig();
  const Scenario lab = loadScenario(scenarioPath("lab"), cfg);
  const OccupancyMap map = OccupancyMap::load(lab.map_path);
  EXPECT_NEAR(map.width() * map.resolution(), 14.0, 1e-9);  // a 14 m x 10 m hall
  EXPECT_NEAR(map.height() * map.resolution(), 10.0, 1e-9);
  // Every waypoint has 0.6 m of static free space round it (more than half the SGV's width).
  for (const Section& s : lab.sections)
    for (const PlanarWaypoint& w : s.waypoints) EXPECT_TRUE(clearWithin(map, w.x_m, w.y_m, 0.6)) << s.name << " " << w.x_m << ", " << w.y_m;
  // The two obstacles are not in the static map (the planner meets them through the lidar) and
  // stand on the route: within 0.3 m of the waypoint polyline.
  const Section& s = lab.sections.front();
  std::vector<PlanarWaypoint> poly{{lab.start.x_m, lab.start.y_m}};
  poly.insert(poly.end(), s.waypoints.begin(), s.waypoints.end());
  for (const Obstacle& o : lab.obstacles) {
    EXPECT_FALSE(map.occupiedAt(o.x_m, o.y_m));
    for (double dx : {-0.2, 0.0, 0.2})
      for (double dy : {-0.15, 0.0, 0.15}) EXPECT_FALSE(map.occupiedAt(o.x_m + dx, o.y_m + dy)) << o.x_m << ", " << o.y_m;
    double nearest = 1e9;
    for (std::size_t i = 0; i + 1 < poly.size(); ++i) {
      const double ax = poly[i].x_m, ay = poly[i].y_m, bx = poly[i + 1].x_m - ax, by = poly[i + 1].y_m - ay;
      const double t = std::max(0.0, std::min(1.0, ((o.x_m - ax) * bx + (o.y_m - ay) * by) / (bx * bx + by * by)));
      nearest = std::min(nearest, std::hypot(o.x_m - ax - t * bx, o.y_m - ay - t * by));
    }
    EXPECT_LT(nearest, 0.3) << o.x_m << ", " << o.y_m;
  }
}

TEST(Scenario, BadScenariosNameTheProblem) {
  const SgvConfig& cfg = test::shippedConfig();
  std::ifstream in(scenarioPath("obstacle"));
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  const auto load = [&](const std::string& body) {
    const std::string path = "/tmp/edwa_scenario_test.yaml";
    std::ofstream(path) << body;
    const std::string msg = errorOf([&] { loadScenario(path, cfg); });
    std::remove(path.c_str());
    return msg;
  };
  const auto replaced = [&](const std::string& from, const std::string& to) {
    std::string t = text;
    const auto at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return t.replace(at, from.size(), to);
  };
  std::string msg = load(replaced("x_m: 0.3,", "x_m: 0.8,"));
  EXPECT_NE(msg.find("sections[0].loads"), std::string::npos) << msg;
  EXPECT_NE(msg.find("x_m = 0.8"), std::string::npos) << msg;
  msg = load(replaced("vehicle: table4_sgv", "vehicle: forklift"));
  EXPECT_NE(msg.find("vehicle = 'forklift'"), std::string::npos) << msg;
  msg = load(replaced("shape: box", "shape: cone"));
  EXPECT_NE(msg.find("shape = 'cone'"), std::string::npos) << msg;
  msg = load(replaced("name: obstacle", "name: obstacle\nspeed: 3"));
  EXPECT_NE(msg.find("speed = unknown field"), std::string::npos) << msg;
  // A via point must be one of the section's waypoints, in order, before the goal.
  msg = load(replaced("    waypoints:\n", "    via: [[5.0, 2.7]]\n    waypoints:\n"));
  EXPECT_NE(msg.find("sections[0].via[0] = [5, 2.7]"), std::string::npos) << msg;
  msg = load(replaced("    waypoints:\n", "    via: [[6.0, 2.7], [4.0, 2.7]]\n    waypoints:\n"));
  EXPECT_NE(msg.find("via[1] = [4, 2.7]"), std::string::npos) << msg;
  std::ofstream("/tmp/edwa_scenario_via.yaml") << replaced("    waypoints:\n", "    via: [[4.0, 2.7], [8.0, 2.7]]\n    waypoints:\n");
  const Scenario ok = loadScenario("/tmp/edwa_scenario_via.yaml", cfg);
  std::remove("/tmp/edwa_scenario_via.yaml");
  EXPECT_EQ(ok.sections[0].via, (std::vector<std::size_t>{0, 2}));
}

}  // namespace
}  // namespace edwa
