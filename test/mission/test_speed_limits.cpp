// Limits are limits (issue 13 item 5): over a whole headless mission (the warehouse's first three
// sections, through the mission runner, as mission_bench drives them), the planner's commands stay
// within max_vel_x and max_vel_theta exactly, and the simulated SGV's ground truth within them plus
// the velocity controller's tracking overshoot (ControllerOvershoot, sim/speed_peaks.hpp), for the
// general DWA and the energy-aware planner. The peaks are what the mission report records per section.
#include <algorithm>
#include <iostream>

#include <gtest/gtest.h>

#include "../support/test_config.hpp"
#include "energy_dwa_local_planner/mission/mission_runner.hpp"
#include "energy_dwa_local_planner/planning/planner_params.hpp"
#include "energy_dwa_local_planner/sim/sim_params.hpp"
#include "energy_dwa_local_planner/sim/speed_peaks.hpp"

namespace edwa {
namespace {

TEST(SpeedLimits, AWarehouseMissionStaysWithinMaxVelXAndMaxVelTheta) {
  const SgvConfig& sgv = test::shippedConfig();
  Scenario sc = loadScenario(scenarioPath("warehouse"), sgv);
  ASSERT_GE(sc.sections.size(), 3u);
  sc.sections.resize(3);  // a, b, c: every load change of the mission's first half, ~70 s driven
  const PlannerParams pp = loadPlannerParams(defaultPlannerConfigPath());
  const MissionRunner runner(sgv, loadSimParams(defaultSimConfigPath()), pp, sc, MissionOptions{});
  for (const MissionVariant& variant : {MissionVariant{"E0", 0.0, EnergyPredictor::kPhysics, LoadKnowledge::kNominal},
                                        MissionVariant{"E", pp.energy_scale, EnergyPredictor::kPhysics, LoadKnowledge::kEstimated}}) {
    const MissionResult m = runner.run(variant, 1);
    ASSERT_EQ(m.sections.size(), 3u);
    SpeedPeaks all;
    for (const SectionResult& r : m.sections) {
      SCOPED_TRACE(variant.name + " section " + r.name);
      EXPECT_TRUE(r.success) << r.reason;
      const SpeedPeaks& p = r.peaks;
      std::cout << "  " << variant.name << " " << r.name << ": command " << p.command_v_mps << " m/s " << p.command_omega_rps
                << " rad/s; ground truth " << p.v_mps << " m/s " << p.omega_rps << " rad/s; odometry " << p.odom_v_mps << " m/s "
                << p.odom_omega_rps << " rad/s\n";
      EXPECT_LE(p.command_v_mps, pp.max_vel_x);
      EXPECT_LE(p.command_omega_rps, pp.max_vel_theta);
      EXPECT_LE(p.v_mps, pp.max_vel_x + ControllerOvershoot::v_mps);
      EXPECT_LE(p.omega_rps, pp.max_vel_theta + ControllerOvershoot::omega_rps);
      all.command_v_mps = std::max(all.command_v_mps, p.command_v_mps);
      all.v_mps = std::max(all.v_mps, p.v_mps);
    }
    // The mission drives at the limit (so the checks above are made where they can fail).
    EXPECT_EQ(all.command_v_mps, pp.max_vel_x) << variant.name;
    EXPECT_GT(all.v_mps, pp.max_vel_x) << variant.name << ": the SGV never reached max_vel_x";
  }
}

}  // namespace
}  // namespace edwa
