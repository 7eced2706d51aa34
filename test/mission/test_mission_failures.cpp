// The mission runner and the simulator under the planner, headless (issue 7): failures are
// reported per section with their reason and the run goes on; and the replay that once spun a
// braked wheel up under ODE's QuickStep solver stays physical.
#include <cmath>
#include <cstdio>
#include <fstream>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "../support/temp_dir.hpp"
#include "../support/test_config.hpp"
#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/mission/mission_report.hpp"
#include "energy_dwa_local_planner/mission/mission_runner.hpp"
#include "energy_dwa_local_planner/planning/dwa_planner.hpp"
#include "energy_dwa_local_planner/planning/torque_predictor_factory.hpp"
#include "energy_dwa_local_planner/sim/sgv_simulator.hpp"

namespace edwa {
namespace {

using test::shippedConfig;
using test::sourcePath;

// The obstacle world's hall with four sections: a wall across the hall blocks the first, the
// second's goal stands in a pen too small for the SGV, the third carries 400 kg (more than the
// motors can accelerate at acc_lim_x), the fourth is an ordinary 2.5 m drive. The wall and the
// pen exist only on their sections.
std::string writeFailingScenario() {
  static const test::TempDir folder("edwa_test_failing");  // for the whole run of this binary
  const std::string path = folder.file("scenario.yaml");
  std::ofstream(path) << "name: failing\n"
                         "description: a blocked corridor, an unreachable goal, an overload, then a normal section\n"
                         "map: " << sourcePath("worlds/obstacle/map.yaml") << "\n"
                         "vehicle: table4_sgv\n"
                         "start: {x_m: 2.0, y_m: 2.7, yaw_rad: 0.0}\n"
                         "sections:\n"
                         "  - name: blocked\n    from: start\n    to: s1\n"
                         "    goal: {x_m: 9.0, y_m: 2.7, yaw_rad: 0.0}\n"
                         "    waypoints: [[5.0, 2.7], [9.0, 2.7]]\n"
                         "    loads: [{preset: table5_container, x_m: 0.3, y_m: 0.15, z_m: 0.09}]\n"
                         "  - name: unreachable\n    from: s1\n    to: s2\n"
                         "    goal: {x_m: 12.0, y_m: 2.7, yaw_rad: 0.0}\n"
                         "    waypoints: [[12.0, 2.7]]\n"
                         "    loads: []\n"
                         "  - name: overload\n    from: s2\n    to: s3\n"
                         "    goal: {x_m: 14.5, y_m: 2.7, yaw_rad: 0.0}\n"
                         "    waypoints: [[14.5, 2.7]]\n"
                         "    loads: [{mass_kg: 400.0, length_m: 1.0, width_m: 0.6, height_m: 0.3, x_m: 0.0, y_m: 0.0, z_m: 0.15}]\n"
                         "  - name: normal\n    from: s3\n    to: end\n"
                         "    goal: {x_m: 17.0, y_m: 2.7, yaw_rad: 0.0}\n"
                         "    waypoints: [[14.5, 2.7], [17.0, 2.7]]\n"
                         "    loads: []\n"
                         "obstacles:\n"
                         "  - {shape: box, x_m: 6.0, y_m: 2.5, yaw_rad: 0.0, length_m: 0.3, width_m: 5.0, height_m: 1.0, sections: [blocked]}\n"
                         "  - {shape: box, x_m: 11.3, y_m: 2.7, yaw_rad: 0.0, length_m: 0.1, width_m: 1.5, height_m: 1.0, sections: [unreachable]}\n"
                         "  - {shape: box, x_m: 12.7, y_m: 2.7, yaw_rad: 0.0, length_m: 0.1, width_m: 1.5, height_m: 1.0, sections: [unreachable]}\n"
                         "  - {shape: box, x_m: 12.0, y_m: 2.0, yaw_rad: 0.0, length_m: 1.5, width_m: 0.1, height_m: 1.0, sections: [unreachable]}\n"
                         "  - {shape: box, x_m: 12.0, y_m: 3.4, yaw_rad: 0.0, length_m: 1.5, width_m: 0.1, height_m: 1.0, sections: [unreachable]}\n";
  return path;
}

TEST(MissionRunner, FailedSectionsAreReportedWithTheirReasonAndTheRunGoesOn) {
  const SgvConfig& sgv = shippedConfig();
  const Scenario sc = loadScenario(writeFailingScenario(), sgv);
  const PlannerParams pp = loadPlannerParams(sourcePath("config/planner.yaml"));
  MissionOptions opt;
  opt.section_timeout_factor = 1.0;
  const MissionRunner runner(sgv, loadSimParams(sourcePath("config/sim.yaml")), pp, sc, opt);
  const MissionResult m = runner.run({"E", pp.energy_scale, EnergyPredictor::kPhysics, LoadKnowledge::kEstimated}, 1);
  ASSERT_EQ(m.sections.size(), 4u);
  EXPECT_FALSE(m.sections[0].success);
  EXPECT_FALSE(m.sections[0].reason.empty());
  EXPECT_EQ(m.sections[0].collisions, 0) << "the planner must stop before the wall, not hit it";
  EXPECT_FALSE(m.sections[1].success);
  EXPECT_FALSE(m.sections[1].reason.empty());
  EXPECT_EQ(m.sections[1].collisions, 0) << "the planner must not drive into the pen";
  EXPECT_FALSE(m.sections[2].success);
  EXPECT_NE(m.sections[2].reason.find("overload"), std::string::npos) << m.sections[2].reason;
  EXPECT_GT(m.sections[2].total_mass_kg, 400.0);  // what it carried is still reported
  EXPECT_TRUE(m.sections[3].success) << m.sections[3].reason;
  EXPECT_GT(m.sections[3].energy_j, 0.0);
  EXPECT_EQ(m.failedSections(), 3);
  for (const SectionResult& r : m.sections) std::printf("%s: %s\n", r.name.c_str(), r.success ? "ok" : r.reason.c_str());
}

// The general DWA with the window reachable within sim_time in the warehouse's section d: under
// dWorldQuickStep the right wheel, braking, jumped from 0.97 to 3.91 rad/s at t = 22.4 s and then
// slipped by up to 24 rad/s (ODE's iterative solver and rolling friction). The wheels must roll.
TEST(MissionRunner, WheelsRollWithoutSlipThroughTheSectionDReplay) {
  const SgvConfig& sgv = shippedConfig();
  SimParams sp = loadSimParams(sourcePath("config/sim.yaml"));
  sp.sensors.noise = NoiseType::kType1;
  PlannerParams pp = loadPlannerParams(sourcePath("config/planner.yaml"));
  pp.energy_scale = 0.0;
  pp.use_dwa = false;
  const Scenario sc = loadScenario(scenarioPath("warehouse"), sgv);
  auto map = std::make_shared<const OccupancyMap>(OccupancyMap::load(sc.map_path));
  const VehicleSpec& veh = sgv.vehicle(sc.vehicle);
  SgvSimulator sim(sgv, sp, veh, map, sc.obstacles);
  const std::size_t k = 3;
  const Section& s = sc.sections[k];
  sim.reset(sc.sectionStart(k));
  sim.setSection(s.name);
  sim.setLoads(s.loads);
  DwaPlanner planner(pp, veh, sgv, makeTorquePredictor(pp, veh, sgv));
  planner.setLoad(sim.loadedVehicle().inertial, true);
  LocalGrid grid(map, LocalGridParams{});
  std::vector<Pose2D> plan{sim.groundTruth().pose};
  for (const PlanarWaypoint& w : s.waypoints) plan.push_back({w.x_m, w.y_m, 0.0});
  plan.back() = s.goal;
  ASSERT_TRUE(planner.setPlan(plan, nullptr));
  std::uint64_t last = sim.scanSequence();
  const double b = veh.drive.half_track_m, r = veh.drive.wheel_radius_m;
  double worst = 0.0, worst_t = 0.0;
  for (int c = 0; c < 460; ++c) {  // 23 s at 20 Hz: past the moment it went wrong
    const GroundTruth g = sim.groundTruth();
    if (sim.scanSequence() != last) {
      last = sim.scanSequence();
      const double co = std::cos(g.pose.yaw_rad), si = std::sin(g.pose.yaw_rad);
      grid.addScan({g.pose.x_m + co * sp.lidar.x_m - si * sp.lidar.y_m, g.pose.y_m + si * sp.lidar.x_m + co * sp.lidar.y_m,
                    g.pose.yaw_rad + sp.lidar.yaw_rad},
                   sim.scan());
    }
    grid.update(g.pose.x_m, g.pose.y_m);
    const PlanningResult res = planner.computeVelocity(g.pose, sim.odometry().velocity, grid);
    sim.commandVelocity(res.ok() ? res.command : BodyVelocity{});
    for (int i = 0; i < 5; ++i) {
      sim.run(0.01);
      const GroundTruth h = sim.groundTruth();
      const double slip = std::max(std::abs(h.wheel_speed_rps.right - (h.velocity.v_mps + h.velocity.omega_rps * b) / r),
                                   std::abs(h.wheel_speed_rps.left - (h.velocity.v_mps - h.velocity.omega_rps * b) / r));
      if (slip > worst) worst = slip, worst_t = sim.time();
    }
  }
  EXPECT_LT(worst, 0.5) << "a wheel slipped by " << worst << " rad/s at t = " << worst_t << " s";
  EXPECT_EQ(sim.collisions().events, 0);
}

// The report writer: the JSON that scripts/mission_report.py reads holds every run and section
// with escaped text and null for numbers JSON cannot hold; a folder that does not exist is an
// error naming the stem.
TEST(MissionReportWriter, WritesEveryRunAndSectionAsValidJson) {
  Scenario sc;
  sc.name = "hall \"B\"";
  sc.sections.push_back({});
  sc.sections[0].name = "a";
  MissionResult run;
  run.variant = {"E", 3.0, EnergyPredictor::kPhysics, LoadKnowledge::kEstimated};
  run.seed = 7;
  SectionResult s;
  s.name = "a", s.from = "P0", s.to = "P1", s.energy_j = 1234.5, s.success = false;
  s.reason = "no valid trajectory for 10 s\nthen gave up";
  s.est_mass_kg = std::nan("");
  s.breakdown.idle_j = {100.0, 100.5};
  s.breakdown.caster_rolling_j = 300.25;
  s.breakdown.turning_j = 40.0;
  s.breakdown.total_j = 1234.5;
  run.sections = {s, s};
  run.trace.push_back({0.1f, 1.0f, 2.0f, 0.5f, 0.0f, 10.0f, 11.0f, 0});
  const std::string stem = ::testing::TempDir() + "edwa_report_test";
  {
    MissionReportWriter w(stem, sc, 3.0, 1, "dc_motor");
    w.add(run, true);
    run.variant.name = "E0";
    w.add(run, false);
    w.close(12.5);
  }
  const YAML::Node doc = YAML::LoadFile(stem + ".json");
  EXPECT_EQ(doc["world"].as<std::string>(), "hall \"B\"");
  ASSERT_EQ(doc["runs"].size(), 2u);
  EXPECT_EQ(doc["runs"][1]["variant"].as<std::string>(), "E0");
  EXPECT_EQ(doc["runs"][0]["seed"].as<int>(), 7);
  ASSERT_EQ(doc["runs"][0]["sections"].size(), 2u);
  const YAML::Node sec = doc["runs"][0]["sections"][1];
  EXPECT_DOUBLE_EQ(sec["energy_j"].as<double>(), 1234.5);
  EXPECT_FALSE(sec["success"].as<bool>());
  EXPECT_EQ(sec["reason"].as<std::string>(), s.reason);
  EXPECT_TRUE(sec["est_mass_kg"].IsNull());
  const YAML::Node bd = sec["breakdown"];
  EXPECT_TRUE(bd["itemised"].as<bool>());
  EXPECT_DOUBLE_EQ(bd["total_j"].as<double>(), 1234.5);
  EXPECT_DOUBLE_EQ(bd["idle_j"].as<double>(), 200.5);
  EXPECT_DOUBLE_EQ(bd["right"]["idle_j"].as<double>(), 100.0);
  EXPECT_DOUBLE_EQ(bd["left"]["idle_j"].as<double>(), 100.5);
  EXPECT_DOUBLE_EQ(bd["caster_rolling_j"].as<double>(), 300.25);
  EXPECT_DOUBLE_EQ(bd["turning_j"].as<double>(), 40.0);
  for (const char* key : {"copper_j", "drivetrain_j", "wheel_rolling_j", "braking_j", "kinetic_j", "residual_j", "shaft_work_j"})
    EXPECT_TRUE(bd[key].IsDefined()) << key;
  EXPECT_DOUBLE_EQ(doc["wall_s"].as<double>(), 12.5);
  std::ifstream trace(stem + "_trace.csv");
  std::string header, line;
  std::getline(trace, header);
  std::getline(trace, line);
  EXPECT_EQ(line, "E,a,0.1,1,2,0.5,0,10,11");
  try {
    MissionReportWriter("/nonexistent-folder/report", sc, 3.0, 1, "dc_motor");
    ADD_FAILURE() << "no error for a folder that does not exist";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-folder/report"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace edwa
