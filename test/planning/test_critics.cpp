// The critics one by one: obstacles, energy, oscillation; the registry that makes them by name,
// with their weights, and the critics list as configuration reads it.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "../support/candidates.hpp"
#include "../support/planner_fixtures.hpp"
#include "energy_dwa_local_planner/dynamics/kinematics.hpp"
#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/dynamics/load_composition.hpp"
#include "energy_dwa_local_planner/planning/critic_registry.hpp"
#include "energy_dwa_local_planner/planning/oscillation_critic.hpp"
#include "energy_dwa_local_planner/planning/obstacle_critic.hpp"
#include "energy_dwa_local_planner/planning/energy_critic.hpp"

namespace edwa {
namespace {

using namespace test;  // support/planner_fixtures.hpp: cfg, params, physics, Floor, straightPlan

// The critic's 7-point integral of the two ramp phases and the hold equals a fine midpoint-rule
// integral of the same power along the same velocity profile.
TEST(EnergyCritic, IntegratesBothRampPhasesAndTheHold) {
  PlannerParams p = params();
  p.use_dwa = false;
  p.energy_normalization = EnergyNormalization::kPerHorizon;
  const PowerModel power(cfg().power_model, cfg().motor);
  const InertialParams load = composeLoads(cfg().vehicle("table2_sgv"), {BoxLoad{68, 0.4, 0.3, 0.25, 0.1, 0.2, 0.125}}).inertial;
  EnergyCritic critic(p, power, cfg().vehicle().drive, physics(), load, p.energy_scale);
  PlanningContext ctx;
  critic.prepare(ctx);
  Candidates r = generateCandidates(p, {0, 0, 0}, {0.3, -0.4});
  critic.score(r, r.cost);
  auto reference = physics();
  reference->setLoad(load);
  const double horizon = r.steps * r.dt;
  const double b_m = cfg().vehicle().drive.half_track_m;
  for (int b = 0; b < r.batch; b += 53) {
    // Where a wheel reverses on the way (v − bω changes sign), the power has a kink (Coulomb
    // friction, clipping at zero) that the quadrature does not resolve exactly.
    bool kink = false;
    for (const double sgn : {1.0, -1.0})
      kink |= (r.v0 + sgn * b_m * r.w0) * (r.v_sample[b] + sgn * b_m * r.w_sample[b]) < 0.0;
    double e = 0.0;
    const int n = 4000;
    for (int i = 0; i < n; ++i) {
      const double t = (i + 0.5) * horizon / n;
      const float v = r.v0 + r.v_accel[b] * static_cast<float>(std::min<double>(t, r.ramp_v_s[b]));
      const float w = r.w0 + r.w_accel[b] * static_cast<float>(std::min<double>(t, r.ramp_w_s[b]));
      const float vd = t < r.ramp_v_s[b] ? r.v_accel[b] : 0.0f, wd = t < r.ramp_w_s[b] ? r.w_accel[b] : 0.0f;
      float tr = 0, tl = 0;
      reference->predict(1, {&v, &w, &vd, &wd}, &tr, &tl);
      e += power.motorPowerW({tr, tl}, wheelSpeeds({v, w}, cfg().vehicle().drive)).sum() * horizon / n;
    }
    EXPECT_NEAR(critic.lastTerm()[b], e, (kink ? 0.01 : 0.002) * e + 0.05) << "v " << r.v_sample[b] << " w " << r.w_sample[b];
  }
}

TEST(ObstacleCritic, RejectsCollidingRolloutsAndKeepsFreeOnes) {
  Floor floor(10, 6);
  floor.box(2.6, 2.6, 3.2, 3.4);  // a box 0.6 m ahead of the SGV's front bumper
  PlannerParams p = params();
  p.use_dwa = true;  // samples held at about 0.6 m/s: the straight ones cannot stop in time
  p.max_vel_x = 1.0;
  p.acc_lim_theta = 20.0;  // a wide window of turn rates, so some candidates can get round
  const Footprint fp = Footprint::fromVehicle(cfg().vehicle(), p.footprint_padding);
  EXPECT_LE(fp.overshoot_m, 0.1f);
  ObstacleCritic critic(p, fp, p.occdist_scale);
  Candidates r = generateCandidates(p, {1.0, 3.0, 0.0}, {0.6, 0.0});
  PlanningContext ctx;
  ctx.field = &floor.field();
  critic.prepare(ctx);
  critic.score(r, r.cost);
  int straight_rejected = 0, straight = 0;
  for (int b = 0; b < r.batch; ++b) {
    if (r.w_sample[b] == 0.0f) {
      ++straight;
      straight_rejected += std::isinf(r.cost[b]);
    }
    // Every kept rollout really keeps its footprint off the box (sampled densely here).
    if (std::isfinite(r.cost[b]))
      for (int k = 0; k <= r.steps; ++k)
        for (double u = -0.845; u <= 0.845; u += 0.05)
          for (double v = -0.40; v <= 0.40; v += 0.05) {
            const double c = std::cos(r.yaw(b, k)), s = std::sin(r.yaw(b, k));
            const double x = r.x(b, k) + c * u - s * v, y = r.y(b, k) + s * u + c * v;
            ASSERT_FALSE(x >= 2.6 && x < 3.2 && y >= 2.6 && y < 3.4) << "rollout " << b << " step " << k;
          }
  }
  EXPECT_EQ(straight_rejected, straight);
  EXPECT_LT((r.cost.isInf()).count(), r.batch);  // some turn away in time
  EXPECT_GT((r.cost.isInf()).count(), 0);
}

TEST(EnergyCritic, PrefersWhatThePhysicsSaysIsCheaper) {
  // Held turns (the one-period window): with use_dwa = false the candidates ramp their turn rate
  // up across the horizon, and the ramp's yaw acceleration terms blur the comparison below.
  PlannerParams p = params();
  p.use_dwa = true;
  EnergyCritic critic(p, PowerModel(cfg().power_model, cfg().motor), cfg().vehicle().drive, physics(),
                      composeLoads(cfg().vehicle("table2_sgv"), {BoxLoad{68, 0.4, 0.3, 0.25, 0.0, 0.2, 0.125}}).inertial, p.energy_scale);
  PlanningContext ctx;
  critic.prepare(ctx);
  Candidates r = generateCandidates(p, {0, 0, 0}, {0.5, 0.0});
  critic.score(r, r.cost);
  const Eigen::ArrayXf& e = critic.lastTerm();
  // Among equal speeds, a left turn (toward the loaded side) costs less than the mirror right turn.
  for (int b = 0; b < r.batch; ++b)
    for (int c = 0; c < r.batch; ++c) {
      if (r.v_sample[b] == r.v_sample[c] && r.v_sample[b] > 0.2f && r.w_sample[b] > 0.3f &&
          std::abs(r.w_sample[b] + r.w_sample[c]) < 1e-6f) {
        EXPECT_LT(e[b], e[c]) << "v " << r.v_sample[b] << " w " << r.w_sample[b];
      }
    }
  // Accelerating costs more over the horizon than holding the speed.
  int hold = -1, faster = -1;
  for (int b = 0; b < r.batch; ++b) {
    if (r.w_sample[b] != 0.0f) continue;
    if (std::abs(r.v_sample[b] - 0.5f) < 0.02f) hold = b;
    if (r.v_sample[b] == r.v_sample.maxCoeff()) faster = b;
  }
  ASSERT_GE(hold, 0);
  EXPECT_GT(e[faster], e[hold]);
}

TEST(EnergyCritic, NormalizedTermIsWhatTheCostAddsPerUnitEnergyScale) {
  PlannerParams p = params();
  EnergyCritic critic(p, PowerModel(cfg().power_model, cfg().motor), cfg().vehicle().drive, physics(), cfg().vehicle().own, p.energy_scale);
  PlanningContext ctx;
  critic.prepare(ctx);
  Candidates r = generateCandidates(p, {0, 0, 0}, {0.4, 0.0});
  r.cost.setZero();
  critic.score(r, r.cost);
  const Eigen::ArrayXf& term = critic.lastNormalizedTerm();
  ASSERT_EQ(term.size(), r.batch);
  for (int b = 0; b < r.batch; ++b) {
    ASSERT_TRUE(std::isfinite(term[b])) << b;
    EXPECT_NEAR(r.cost[b], p.energy_scale * term[b], 1e-4f * std::max(1.0f, std::abs(r.cost[b]))) << b;
  }
  // per_horizon: the term is the rollout's energy itself.
  p.energy_normalization = EnergyNormalization::kPerHorizon;
  EnergyCritic horizon(p, PowerModel(cfg().power_model, cfg().motor), cfg().vehicle().drive, physics(), cfg().vehicle().own, p.energy_scale);
  horizon.prepare(ctx);
  horizon.score(r, r.cost);
  for (int b = 0; b < r.batch; ++b) EXPECT_FLOAT_EQ(horizon.lastNormalizedTerm()[b], horizon.lastTerm()[b]) << b;
  // energy_scale 0 (E0): skipped, the costs untouched and no term to show.
  p.energy_scale = 0.0;
  EnergyCritic off(p, PowerModel(cfg().power_model, cfg().motor), cfg().vehicle().drive, physics(), cfg().vehicle().own, p.energy_scale);
  off.prepare(ctx);
  r.cost.setConstant(2.5f);
  off.score(r, r.cost);
  EXPECT_TRUE((r.cost == 2.5f).all());
  EXPECT_EQ(off.lastTerm().size(), 0);
  EXPECT_EQ(off.lastNormalizedTerm().size(), 0);
}

// A spin to the left latches: turning right in place is then forbidden until the SGV has moved or
// turned far enough, or (as dwa_local_planner's setPlan does) a new plan comes.
TEST(OscillationCritic, ALatchedDirectionIsForbiddenUntilReset) {
  PlannerParams p = params();
  OscillationCritic critic(p);
  Candidates r = generateCandidates(p, {0, 0, 0}, {0.0, 0.0});
  int left = -1, right = -1;
  for (int b = 0; b < r.batch; ++b) {
    if (r.v_sample[b] != 0.0f) continue;
    if (r.w_sample[b] > 0.3f && left < 0) left = b;
    if (r.w_sample[b] < -0.3f && right < 0) right = b;
  }
  ASSERT_GE(left, 0);
  ASSERT_GE(right, 0);
  PlanningContext ctx;
  critic.prepare(ctx);
  critic.debrief(left, r);  // chose to spin left
  const auto rightCost = [&] {
    r.cost.setZero();
    critic.prepare(ctx);
    critic.score(r, r.cost);
    return r.cost[right];
  };
  EXPECT_TRUE(std::isinf(rightCost()));
  critic.reset();
  EXPECT_EQ(rightCost(), 0.0f);
}

// Every registered name makes that critic, with the weight its parameter gives; the guards
// (obstacle, oscillation) run at weight 0, the others do not, and a disabled one never runs.
TEST(CriticRegistry, MakesEachCriticByNameWithItsWeight) {
  PlannerParams p = params();
  p.forward_velocity_scale = 0.7, p.twirling_scale = 0.3, p.occdist_scale = 0.02;
  const Footprint fp = Footprint::fromVehicle(cfg().vehicle("table2_sgv"), p.footprint_padding);
  std::unique_ptr<TorquePredictor> predictor = physics();
  const CriticInputs in{p, fp, cfg().vehicle("table2_sgv"), cfg(), predictor, cfg().vehicle("table2_sgv").own};
  const std::vector<std::pair<std::string, double>> weights = {
      {"oscillation", 1.0},
      {"obstacle", p.occdist_scale},
      {"path_distance", p.path_distance_bias},
      {"goal_distance", p.goal_distance_bias},
      {"path_align", p.alignment_bias_share * p.path_distance_bias},
      {"goal_align", p.alignment_bias_share * p.goal_distance_bias},
      {"velocity", p.forward_velocity_scale},
      {"twirling", p.twirling_scale},
      {"energy", p.energy_scale}};
  ASSERT_EQ(criticNames().size(), weights.size());
  for (std::size_t i = 0; i < weights.size(); ++i) {
    const auto& [name, weight] = weights[i];
    EXPECT_EQ(criticNames()[i], name);
    std::unique_ptr<Critic> c = makeCritic(name, in);
    ASSERT_TRUE(c);
    EXPECT_EQ(c->name(), name);
    EXPECT_DOUBLE_EQ(c->weight(), weight) << name;
    EXPECT_TRUE(c->enabled() && c->runs()) << name;
    const bool guard = name == "obstacle" || name == "oscillation";
    EXPECT_EQ(c->guard(), guard) << name;
    c->setWeight(0.0);
    EXPECT_EQ(c->runs(), guard) << name << " at weight 0";
    c->setWeight(1.0);
    c->setEnabled(false);
    EXPECT_FALSE(c->runs()) << name << " disabled";
  }
  EXPECT_EQ(predictor, nullptr) << "the energy critic took the predictor";
  try {
    makeCritic("energie", in);
    ADD_FAILURE() << "an unknown critic was made";
  } catch (const InvalidInput& err) {
    EXPECT_NE(std::string(err.what()).find("critics = 'energie': expected a critic name: one of oscillation, obstacle"),
              std::string::npos)
        << err.what();
  }
}

// config/planner.yaml and --param give the list as YAML's list or as one text of names; either way
// it is validated (unknown, repeated, no obstacle: an error naming the origin and the field).
TEST(CriticRegistry, TheCriticsListIsReadAsAListOrAsText) {
  const PlannerParams base = params();
  EXPECT_EQ(base.critics, criticNames());  // config/planner.yaml lists the default
  EXPECT_EQ(parseCriticList(" obstacle,path_distance  energy,"), (std::vector<std::string>{"obstacle", "path_distance", "energy"}));
  EXPECT_EQ(criticListText({"obstacle", "energy"}), "obstacle energy");
  const PlannerParams p = overridePlannerParams(base, {"critics=obstacle,goal_distance energy"}, "--param");
  EXPECT_EQ(p.critics, (std::vector<std::string>{"obstacle", "goal_distance", "energy"}));
  const auto error = [&](const std::string& assignment) {
    try {
      overridePlannerParams(base, {assignment}, "--param");
    } catch (const InvalidInput& err) {
      return std::string(err.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(error("critics=obstacle,nope").rfind("--param: critics = 'nope' (entry 1): expected a critic name: one of ", 0), 0u)
      << error("critics=obstacle,nope");
  EXPECT_NE(error("critics=obstacle obstacle").find("critics = 'obstacle' listed twice (entry 1)"), std::string::npos);
  EXPECT_NE(error("critics=energy").find("critics = [energy]: expected a list that includes obstacle"), std::string::npos);
}

}  // namespace
}  // namespace edwa
