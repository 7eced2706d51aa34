// Rollouts: all candidate trajectories of one planning cycle as arrays (batch × steps), the way
// nav2's MPPI holds them, so every critic scores the whole batch in one call. Column k of the
// pose arrays is the pose after k steps (column 0 the start); v, w are the velocities during
// step k. What the critics read; their costs go to a buffer of the planner's (DwaPlanner::costs()).
// Sized once; no allocation per cycle.
#pragma once

#include <algorithm>
#include <cmath>

#include <Eigen/Core>

namespace edwa {

struct Rollouts {
  int batch = 0;
  int steps = 0;
  float dt = 0.05f;
  float v0 = 0.0f, w0 = 0.0f;       // the velocity every trajectory starts from
  float period = 0.05f;             // s, one control period (the command is the profile there)
  Eigen::ArrayXf v_sample, w_sample;  // the sampled (held) velocity of each trajectory
  // v and ω each ramp from the start velocity to the sample at constant acceleration, on their
  // own (as the velocity controller's reference does), over at least one period; then they hold.
  Eigen::ArrayXf ramp_v_s, ramp_w_s;  // s each ramp lasts
  Eigen::ArrayXf v_accel, w_accel;    // the constant acceleration of each ramp
  Eigen::ArrayXXf x, y, yaw;          // batch × (steps + 1)
  Eigen::ArrayXXf cos_yaw, sin_yaw;   // of yaw, computed once for every critic
  Eigen::ArrayXXf v, w;               // batch × steps
  Eigen::ArrayXf arc_length;          // m travelled up to end_step
  // Where each trajectory ends: its braking point for the final goal, the first pose from which
  // braking straight on at the planner's stop deceleration ends inside the goal's tolerance (it
  // has arrived: the SGV brakes onto the goal from there), else the horizon (steps). Every critic
  // scores a trajectory up to its end.
  Eigen::ArrayXi end_step;
  // The last step whose pose the SGV will cover: the end, or for an arrival where its braking
  // distance runs out (collisions are checked up to there).
  Eigen::ArrayXi check_step;
  // Where each trajectory comes to rest as scored: its pose at the horizon, or for an arrival the
  // end of its braking (straight on). The path and goal critics measure there.
  Eigen::ArrayXf end_x, end_y;
  int arrived = 0;                    // trajectories that end at the goal

  void resize(int batch_size, int step_count) {
    batch = batch_size;
    steps = step_count;
    for (Eigen::ArrayXf* a : {&v_sample, &w_sample, &ramp_v_s, &ramp_w_s, &v_accel, &w_accel, &arc_length})
      a->resize(batch);
    for (Eigen::ArrayXXf* a : {&x, &y, &yaw, &cos_yaw, &sin_yaw}) a->resize(batch, steps + 1);
    end_step.setConstant(batch, steps);
    check_step.setConstant(batch, steps);
    end_x.resize(batch);
    end_y.resize(batch);
    v.resize(batch, steps);
    w.resize(batch, steps);
  }
  // The velocity trajectory b reaches after one control period: what the planner commands.
  float commandV(int b) const { return v0 + v_accel[b] * std::min(period, ramp_v_s[b]); }
  float commandW(int b) const { return w0 + w_accel[b] * std::min(period, ramp_w_s[b]); }
  // Ends trajectories where they arrive at a goal (x, y) with tolerance `tol_m`: the first step
  // from which braking straight on at `decel_mps2` stops within it; arc_length is cut there.
  void endAtGoal(float x_goal, float y_goal, float tol_m, float decel_mps2) {
    arrived = 0;
    const float two_a = 2.0f * decel_mps2;
    for (int b = 0; b < batch; ++b) {
      float arc = 0.0f;
      for (int k = 1; k <= steps; ++k) {
        const float vk = v(b, k - 1);
        arc += std::abs(vk) * dt;
        const float brake_m = vk * vk / two_a;  // where braking from here ends, straight on
        const float dx = x(b, k) + brake_m * cos_yaw(b, k) - x_goal, dy = y(b, k) + brake_m * sin_yaw(b, k) - y_goal;
        if (dx * dx + dy * dy <= tol_m * tol_m) {
          end_step[b] = k, ++arrived;
          end_x[b] = x_goal + dx, end_y[b] = y_goal + dy;
          const float brake_to = arc + vk * vk / two_a;
          arc_length[b] = arc;
          while (k < steps && arc < brake_to) arc += std::abs(v(b, k++)) * dt;
          check_step[b] = k;
          break;
        }
      }
    }
  }
};

}  // namespace edwa
