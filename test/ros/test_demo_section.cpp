// rostest (demo_section_a.test): the demo's ROS stack drives the warehouse's section a end to end.
#include <cmath>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <ros/ros.h>
#include <yaml-cpp/yaml.h>

#include "energy_dwa_local_planner/MissionSection.h"
#include "energy_dwa_local_planner/planning/planner_params.hpp"

namespace {

TEST(Demo, SectionAEndToEndSucceedsWithoutCollisionAndLogsItsEnergy) {
  ros::NodeHandle nh;
  std::string stem;
  ASSERT_TRUE(nh.getParam("report_stem", stem));
  std::remove((stem + ".json").c_str());
  energy_dwa_local_planner::MissionSection result;
  bool got = false;
  ros::Subscriber sub = nh.subscribe<energy_dwa_local_planner::MissionSection>(
      "mission_node/section_result", 4, [&](const energy_dwa_local_planner::MissionSection::ConstPtr& m) {
        result = *m;
        got = true;
      });
  const ros::WallTime until = ros::WallTime::now() + ros::WallDuration(270.0);
  while (!got && ros::WallTime::now() < until) ros::WallDuration(0.2).sleep();
  ASSERT_TRUE(got) << "no section result from mission_node";
  EXPECT_EQ(result.section, "a");
  EXPECT_TRUE(result.success) << result.reason;
  EXPECT_EQ(result.collisions, 0);
  // The energy is logged, per motor and in total, and is physically plausible: the two motors add
  // up to the total, and the SGV spends tens of joules per metre (mission_bench: about 90 J/m over
  // the warehouse with config/sgv.yaml's dc_motor model, much of it copper losses).
  EXPECT_GT(result.energy_j, 0.0);
  EXPECT_NEAR(result.energy_right_j + result.energy_left_j, result.energy_j, 0.01 * result.energy_j + 1.0);
  // Where it went: the simulator's breakdown over the section adds up to its energy within 0.5 %.
  const energy_dwa_local_planner::EnergyBreakdown& b = result.breakdown;
  EXPECT_TRUE(b.itemised);
  EXPECT_NEAR(b.total_j, result.energy_j, 1e-6 * result.energy_j);
  const double named = b.idle_j + b.copper_j + b.drivetrain_j + b.wheel_rolling_j + b.caster_rolling_j + b.braking_j + b.kinetic_j;
  EXPECT_LT(std::abs(b.total_j - named), 0.005 * b.total_j) << "residual " << b.total_j - named << " J";
  EXPECT_GT(b.idle_j, 0.0);
  EXPECT_GT(b.caster_rolling_j, 0.0);
  EXPECT_GT(b.turning_j, 0.0);
  ASSERT_GT(result.distance_m, 0.0);
  EXPECT_GT(result.energy_j / result.distance_m, 20.0);
  EXPECT_LT(result.energy_j / result.distance_m, 250.0);
  // It followed the route (cutting its corners a little), not a shortcut or a detour.
  EXPECT_GT(result.distance_m, 0.8 * result.route_length_m);
  EXPECT_LT(result.distance_m, 1.3 * result.route_length_m);
  // The estimator saw the section's load.
  EXPECT_NEAR(result.est_mass_kg, result.total_mass_kg, 0.1 * result.total_mass_kg);
  // And the report was written in mission_bench's format.
  std::string json;
  for (int i = 0; i < 50 && json.empty(); ++i) {
    std::ifstream in(stem + ".json");
    std::stringstream ss;
    ss << in.rdbuf();
    json = ss.str();
    if (json.empty()) ros::WallDuration(0.2).sleep();
  }
  EXPECT_NE(json.find("\"section\": \"a\""), std::string::npos) << stem << ".json: " << json;
  EXPECT_NE(json.find("\"caster_rolling_j\""), std::string::npos) << stem << ".json: " << json;
  // It records the energy_scale that ran: demo.launch leaves it to config/planner.yaml.
  const YAML::Node report = YAML::Load(json);
  const double ran = edwa::loadPlannerParams(edwa::defaultPlannerConfigPath()).energy_scale;
  ASSERT_TRUE(report["energy_scale"]) << json;
  EXPECT_DOUBLE_EQ(report["energy_scale"].as<double>(), ran);
  ASSERT_TRUE(report["runs"] && report["runs"][0]["energy_scale"]) << json;
  EXPECT_DOUBLE_EQ(report["runs"][0]["energy_scale"].as<double>(), ran);
  std::printf("section a: %.1f s, %.1f m of %.1f m, %.0f J (%.0f right, %.0f left), mass %.1f kg (estimated %.1f)\n",
              result.time_s, result.distance_m, result.route_length_m, result.energy_j, result.energy_right_j,
              result.energy_left_j, result.total_mass_kg, result.est_mass_kg);
}

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_demo_section");
  ros::AsyncSpinner spinner(1);
  spinner.start();
  return RUN_ALL_TESTS();
}
