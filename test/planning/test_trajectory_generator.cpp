// The rollouts: the dynamic window sampled, arcs integrated, v and ω ramping each at its limit.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "../support/planner_fixtures.hpp"
#include "energy_dwa_local_planner/dynamics/kinematics.hpp"
#include "energy_dwa_local_planner/planning/trajectory_generator.hpp"

namespace edwa {
namespace {

using namespace test;  // support/planner_fixtures.hpp: cfg, params, physics, Floor, straightPlan

TEST(TrajectoryGenerator, SamplesTheDynamicWindowAndIntegratesArcsExactly) {
  PlannerParams p = params();
  p.use_dwa = true;  // dwa_local_planner's one-period window
  p.vx_samples = 5;
  p.vth_samples = 7;
  const TrajectoryGenerator gen(p);
  Rollouts r;
  gen.generate({1.0, 2.0, 0.3}, {0.5, 0.1}, r);
  ASSERT_EQ(r.batch, 35);
  const double period = 1.0 / p.controller_frequency;
  EXPECT_NEAR(r.v_sample.minCoeff(), 0.5 - p.acc_lim_x * period, 1e-6);  // V_d
  EXPECT_NEAR(r.v_sample.maxCoeff(), 0.5 + p.acc_lim_x * period, 1e-6);
  EXPECT_NEAR(r.w_sample.maxCoeff(), 0.1 + p.acc_lim_theta * period, 1e-6);
  EXPECT_NEAR(r.w_sample.minCoeff(), 0.1 - p.acc_lim_theta * period, 1e-6);
  EXPECT_EQ((r.w_sample == 0.0f).count(), 5);  // ω = 0 is in the window: sampled for every v
  // A held sample after the one-period ramp follows its circle exactly.
  for (int b = 0; b < r.batch; ++b) {
    double x = 1.0, y = 2.0, th = 0.3;
    for (int k = 0; k < r.steps; ++k) {
      const double v = r.v(b, k), w = r.w(b, k), dt = r.dt;
      if (std::abs(w) > 1e-9) {
        x += v / w * (std::sin(th + w * dt) - std::sin(th));
        y -= v / w * (std::cos(th + w * dt) - std::cos(th));
      } else {
        x += v * dt * std::cos(th), y += v * dt * std::sin(th);
      }
      th += w * dt;
    }
    EXPECT_NEAR(r.x(b, r.steps), x, 2e-4);
    EXPECT_NEAR(r.y(b, r.steps), y, 2e-4);
    EXPECT_NEAR(r.yaw(b, r.steps), th, 1e-5);
  }
  // Near the limits the window is clipped (V_s).
  gen.generate({0, 0, 0}, {0.0, 0.0}, r);
  EXPECT_GE(r.v_sample.minCoeff(), 0.0f);
}

TEST(TrajectoryGenerator, WithoutDwaRampsAcrossTheHorizonAndCommandsOnePeriodAhead) {
  PlannerParams p = params();
  p.use_dwa = false;
  const TrajectoryGenerator gen(p);
  Rollouts r;
  gen.generate({0, 0, 0}, {0.0, 0.0}, r);
  const double period = 1.0 / p.controller_frequency, horizon = r.steps * r.dt;
  EXPECT_FLOAT_EQ(r.v_sample.maxCoeff(), p.max_vel_x);  // reachable within sim_time
  int full = -1;
  for (int b = 0; b < r.batch; ++b)
    if (r.w_sample[b] == 0.0f && r.v_sample[b] == r.v_sample.maxCoeff()) full = b;
  ASSERT_GE(full, 0);
  const double t_ramp = p.max_vel_x / p.acc_lim_x;  // 0 → max at the limit
  EXPECT_NEAR(r.ramp_v_s[full], t_ramp, 1e-6);
  EXPECT_NEAR(r.commandV(full), p.acc_lim_x * period, 1e-6);  // the profile one period ahead
  EXPECT_NEAR(r.arc_length[full], 0.5 * p.acc_lim_x * t_ramp * t_ramp + p.max_vel_x * (horizon - t_ramp), 1e-4);
  EXPECT_NEAR(r.x(full, r.steps), r.arc_length[full], 1e-4);
  // No ramp is quicker than one period or steeper than the limits.
  EXPECT_GE(r.ramp_v_s.minCoeff(), period - 1e-6);
  EXPECT_GE(r.ramp_w_s.minCoeff(), period - 1e-6);
  EXPECT_LE(r.v_accel.abs().maxCoeff(), p.acc_lim_x + 1e-4);
  EXPECT_LE(r.w_accel.abs().maxCoeff(), p.acc_lim_theta + 1e-4);
  // With the dynamic window every ramp lasts exactly one period and the command is the sample.
  p.use_dwa = true;
  TrajectoryGenerator(p).generate({0, 0, 0}, {0.3, 0.1}, r);
  EXPECT_NEAR(r.ramp_v_s.maxCoeff(), period, 1e-6);
  EXPECT_NEAR(r.ramp_w_s.maxCoeff(), period, 1e-6);
  for (int b = 0; b < r.batch; b += 37) EXPECT_NEAR(r.commandV(b), r.v_sample[b], 1e-6);
}

// The velocity controller's reference approaches v and ω each at its own limit, so the rollouts
// do too: a turn while accelerating from rest does not slow the acceleration down to the time the
// turn rate needs (a coupled ramp would).
TEST(TrajectoryGenerator, VAndOmegaRampEachAtItsOwnLimit) {
  PlannerParams p = params();
  p.use_dwa = false;
  Rollouts r;
  TrajectoryGenerator(p).generate({0, 0, 0}, {0.0, 0.0}, r);
  const double period = 1.0 / p.controller_frequency;
  int b = -1;
  for (int k = 0; k < r.batch; ++k)
    if (r.v_sample[k] == r.v_sample.maxCoeff() && r.w_sample[k] == r.w_sample.maxCoeff()) b = k;
  ASSERT_GE(b, 0);
  EXPECT_NEAR(r.ramp_v_s[b], p.max_vel_x / p.acc_lim_x, 1e-6);
  EXPECT_NEAR(r.ramp_w_s[b], std::max(period, r.w_sample[b] / p.acc_lim_theta), 1e-6);
  EXPECT_NEAR(r.commandV(b), p.acc_lim_x * period, 1e-6);     // full acceleration
  EXPECT_NEAR(r.commandW(b), p.acc_lim_theta * period, 1e-6);  // and full yaw acceleration
  // The velocity profile of every step is the mean of the two independent ramps over the step.
  for (int k = 0; k < r.steps; k += 5) {
    const double t0 = k * r.dt, t1 = t0 + r.dt;
    const auto mean = [&](double a, double T) {  // mean of a·min(t, T) over [t0, t1]
      const auto G = [&](double t) { const double m = std::min(t, T); return a * m * (t - 0.5 * m); };
      return (G(t1) - G(t0)) / r.dt;
    };
    EXPECT_NEAR(r.v(b, k), mean(r.v_accel[b], r.ramp_v_s[b]), 1e-5);
    EXPECT_NEAR(r.w(b, k), mean(r.w_accel[b], r.ramp_w_s[b]), 1e-5);
  }
}

}  // namespace
}  // namespace edwa
