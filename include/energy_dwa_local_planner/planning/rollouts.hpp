// Rollouts: all candidate trajectories of one planning cycle as arrays (batch × steps), the way
// nav2's MPPI holds them, so every critic scores the whole batch in one call. Column k of the
// pose arrays is the pose after k steps (column 0 the start); v, w are the velocities during
// step k. Sized once; no allocation per cycle.
#pragma once

#include <algorithm>

#include <Eigen/Core>

namespace edwa {

struct Rollouts {
  int batch = 0;
  int steps = 0;
  float dt = 0.05f;
  float v0 = 0.0f, w0 = 0.0f;       // the velocity every trajectory starts from
  float period = 0.05f;             // s, one control period (the command is the profile there)
  Eigen::ArrayXf v_sample, w_sample;  // the sampled (held) velocity of each trajectory
  Eigen::ArrayXf ramp_s;              // s from the start velocity to the sample (≥ one period)
  Eigen::ArrayXf v_accel, w_accel;    // constant acceleration during the ramp
  Eigen::ArrayXXf x, y, yaw;          // batch × (steps + 1)
  Eigen::ArrayXXf cos_yaw, sin_yaw;   // of yaw, computed once for every critic
  Eigen::ArrayXXf v, w;               // batch × steps
  Eigen::ArrayXf arc_length;          // m travelled over the horizon
  Eigen::ArrayXf cost;                // total cost (+inf: rejected)

  void resize(int batch_size, int step_count) {
    batch = batch_size;
    steps = step_count;
    for (Eigen::ArrayXf* a : {&v_sample, &w_sample, &ramp_s, &v_accel, &w_accel, &arc_length, &cost}) a->resize(batch);
    for (Eigen::ArrayXXf* a : {&x, &y, &yaw, &cos_yaw, &sin_yaw}) a->resize(batch, steps + 1);
    v.resize(batch, steps);
    w.resize(batch, steps);
  }
  // The velocity trajectory b reaches after one control period: what the planner commands.
  float commandV(int b) const { return v0 + v_accel[b] * std::min(period, ramp_s[b]); }
  float commandW(int b) const { return w0 + w_accel[b] * std::min(period, ramp_s[b]); }
};

}  // namespace edwa
