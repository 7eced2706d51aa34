// trajectory_energy_bench's core (issue 17, item 3): a planner candidate replayed in the simulator
// (TrajectoryReplay) against the energy the planner's critic predicts for it (CandidateEnergy), and
// the ranking measures. The candidates are the planner's own (TrajectoryGenerator) from a cruise
// at 0.5 m/s.
#include <cmath>
#include <iostream>
#include <limits>

#include <gtest/gtest.h>

#include "../support/test_config.hpp"
#include "energy_dwa_local_planner/dynamics/load_composition.hpp"
#include "energy_dwa_local_planner/mission/ranking_agreement.hpp"
#include "energy_dwa_local_planner/mission/trajectory_replay.hpp"
#include "energy_dwa_local_planner/planning/trajectory_generator.hpp"
#include "energy_dwa_local_planner/sim/sim_params.hpp"

namespace edwa {
namespace {

struct Fixture {
  const SgvConfig& sgv = test::shippedConfig();
  const VehicleSpec& vehicle = sgv.vehicle();
  PlannerParams params = loadPlannerParams(defaultPlannerConfigPath());
  SimParams sim = loadSimParams(defaultSimConfigPath());
  Rollouts rollouts;
  Fixture() {
    params.controller_frequency = 20.0;  // the mission's
    TrajectoryGenerator(params).generate(Pose2D{}, {0.5, 0.0}, rollouts);
  }
  // The candidate nearest to sampling (v, ω).
  int nearest(double v, double w) const {
    int best = 0;
    for (int b = 1; b < rollouts.batch; ++b)
      if (std::hypot(rollouts.v_sample[b] - v, rollouts.w_sample[b] - w) <
          std::hypot(rollouts.v_sample[best] - v, rollouts.w_sample[best] - w))
        best = b;
    return best;
  }
  std::vector<BoxLoad> offCentreLoad() const { return {BoxLoad{60.0, 0.4, 0.3, 0.25, 0.3, 0.15, 0.125}}; }
};

TEST(VelocityProfile, FollowsTheRolloutsRampThenHold) {
  Fixture f;
  const int b = f.nearest(0.8, 1.0);
  const VelocityProfile p = VelocityProfile::fromRollout(f.rollouts, b);
  EXPECT_NEAR(p.duration_s, f.rollouts.steps * f.rollouts.dt, 1e-6);
  // The rollout's v, ω of step k are the profile's means over that step.
  for (int k = 0; k < f.rollouts.steps; ++k) {
    double v = 0, w = 0;
    constexpr int kSub = 50;
    for (int q = 0; q < kSub; ++q) {
      const BodyVelocity u = p.at((k + (q + 0.5) / kSub) * f.rollouts.dt);
      v += u.v_mps / kSub, w += u.omega_rps / kSub;
    }
    EXPECT_NEAR(v, f.rollouts.v(b, k), 1e-4) << "step " << k;
    EXPECT_NEAR(w, f.rollouts.w(b, k), 1e-4) << "step " << k;
  }
  EXPECT_NEAR(p.at(10.0).v_mps, f.rollouts.v_sample[b], 1e-6);
  EXPECT_NEAR(p.at(10.0).omega_rps, f.rollouts.w_sample[b], 1e-6);
}

// Straight on at the start speed: the controller has settled, nothing accelerates, and the power
// is the idle draw plus the rolling and drivetrain losses at 0.5 m/s, which the inverse dynamics
// models. The replay tracks the profile, and the prediction is the measurement within 3 %.
TEST(TrajectoryReplay, StraightCruisePredictedAndMeasuredAgree) {
  Fixture f;
  const int b = f.nearest(0.5, 0.0);
  ASSERT_NEAR(f.rollouts.v_sample[b], 0.5, 0.03);
  ASSERT_EQ(f.rollouts.w_sample[b], 0.0f);
  const TrajectoryReplay replay(f.sgv, f.sim, f.vehicle);
  CandidateEnergy physics(f.params, f.sgv, f.vehicle, std::make_unique<PhysicsTorquePredictor>(f.vehicle, f.sgv.resistance));
  for (const std::vector<BoxLoad>& loads : {std::vector<BoxLoad>{}, f.offCentreLoad()}) {
    SCOPED_TRACE(loads.empty() ? "unloaded" : "60 kg off centre");
    const ReplayResult r = replay.replay(loads, VelocityProfile::fromRollout(f.rollouts, b), ReplayOptions{});
    InertialParams loaded = f.vehicle.own;
    if (!loads.empty()) loaded = composeLoads(f.vehicle, loads).inertial;
    physics.setLoad(loaded);
    const double predicted = physics.energiesJ(f.rollouts)[b];
    std::cout << "  straight: measured " << r.energy_j << " J, predicted " << predicted << " J over " << r.duration_s
              << " s; start " << r.start_velocity.v_mps << " m/s; rms tracking " << r.v_rms_error_mps << " m/s "
              << r.w_rms_error_rps << " rad/s\n";
    EXPECT_NEAR(r.duration_s, f.rollouts.steps * f.rollouts.dt, 0.5e-3);  // whole 1 ms steps
    EXPECT_NEAR(r.start_velocity.v_mps, 0.5, 0.02);
    EXPECT_LT(r.v_rms_error_mps, 0.02);
    EXPECT_LT(r.w_rms_error_rps, 0.02);
    EXPECT_GT(r.energy_j, 0.0);
    EXPECT_NEAR(predicted, r.energy_j, 0.03 * r.energy_j);
  }
}

// From the same cruise: speeding up to 0.8 m/s while turning at 1 rad/s costs more than going on
// straight, and braking (no regeneration) less, in the simulator and in the prediction alike.
TEST(TrajectoryReplay, HarderCandidateCostsMoreAndThePredictionOrdersThemSo) {
  Fixture f;
  const int brake = f.nearest(0.0, 0.0), straight = f.nearest(0.5, 0.0), hard = f.nearest(0.8, 1.0);
  ASSERT_GT(f.rollouts.v_sample[hard], 0.75);
  ASSERT_GT(f.rollouts.w_sample[hard], 0.9);
  const TrajectoryReplay replay(f.sgv, f.sim, f.vehicle);
  CandidateEnergy physics(f.params, f.sgv, f.vehicle, std::make_unique<PhysicsTorquePredictor>(f.vehicle, f.sgv.resistance));
  const std::vector<BoxLoad> loads = f.offCentreLoad();
  physics.setLoad(composeLoads(f.vehicle, loads).inertial);
  const Eigen::ArrayXf predicted = physics.energiesJ(f.rollouts);
  std::vector<double> m, p;
  for (int b : {brake, straight, hard}) {
    m.push_back(replay.replay(loads, VelocityProfile::fromRollout(f.rollouts, b), ReplayOptions{}).energy_j);
    p.push_back(predicted[b]);
    std::cout << "  (" << f.rollouts.v_sample[b] << " m/s, " << f.rollouts.w_sample[b] << " rad/s): measured " << m.back()
              << " J, predicted " << p.back() << " J\n";
  }
  EXPECT_LT(m[0], m[1]);
  EXPECT_LT(m[1], m[2]);
  EXPECT_LT(p[0], p[1]);
  EXPECT_LT(p[1], p[2]);
  EXPECT_DOUBLE_EQ(spearmanCorrelation(p, m), 1.0);
  const PairOrder order = pairOrderAgreement(p, m, 0.0);
  EXPECT_EQ(order.pairs, 3);
  EXPECT_EQ(order.right, 3);
}

TEST(TrajectoryReplay, SameSeedSameEnergy) {
  Fixture f;
  const TrajectoryReplay replay(f.sgv, f.sim, f.vehicle);
  const VelocityProfile p = VelocityProfile::fromRollout(f.rollouts, f.nearest(0.2, -0.5));
  EXPECT_EQ(replay.replay(f.offCentreLoad(), p, ReplayOptions{}).energy_j,
            replay.replay(f.offCentreLoad(), p, ReplayOptions{}).energy_j);
}

TEST(RankingAgreement, SpearmanOfOrderReversedAndTies) {
  EXPECT_DOUBLE_EQ(spearmanCorrelation({1, 2, 3, 4}, {10, 20, 35, 40}), 1.0);
  EXPECT_DOUBLE_EQ(spearmanCorrelation({1, 2, 3, 4}, {4, 3, 2, 1}), -1.0);
  // Ranks with ties averaged: a = (0, 1.5, 1.5, 3), b = (0, 1, 2, 3): r = 4.5 / sqrt(4.5 · 5).
  EXPECT_NEAR(spearmanCorrelation({1, 2, 2, 3}, {1, 2, 3, 4}), 4.5 / std::sqrt(4.5 * 5.0), 1e-12);
  EXPECT_TRUE(std::isnan(spearmanCorrelation({1}, {2})));
  EXPECT_TRUE(std::isnan(spearmanCorrelation({1, 1, 1}, {1, 2, 3})));
  EXPECT_THROW(spearmanCorrelation({1, 2}, {1}), std::invalid_argument);
}

TEST(RankingAgreement, PairOrderCountsPairsBeyondTheGap) {
  // measured 10, 11, 20: pairs (10, 11) differ by 1, the others by 9 and 10.
  const std::vector<double> measured{10, 11, 20}, predicted{12, 11, 30};  // (10, 11) the wrong way round
  const PairOrder all = pairOrderAgreement(predicted, measured, 0.0);
  EXPECT_EQ(all.pairs, 3);
  EXPECT_EQ(all.right, 2);
  EXPECT_DOUBLE_EQ(all.share(), 2.0 / 3.0);
  const PairOrder big = pairOrderAgreement(predicted, measured, 2.0);
  EXPECT_EQ(big.pairs, 2);
  EXPECT_EQ(big.right, 2);
  EXPECT_TRUE(std::isnan(pairOrderAgreement({1, 2}, {5, 5}, 0.0).share()));
}

}  // namespace
}  // namespace edwa
