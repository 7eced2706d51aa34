#include "energy_dwa_local_planner/planning/trajectory_generator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace edwa {

TrajectoryGenerator::TrajectoryGenerator(const PlannerParams& params) { reconfigure(params); }

void TrajectoryGenerator::reconfigure(const PlannerParams& params) {
  params.validate();
  params_ = params;
}

namespace {

// n samples over [lo, hi]; the one nearest 0 becomes exactly 0 when 0 is inside.
void linspace(double lo, double hi, int n, double* out) {
  for (int i = 0; i < n; ++i) out[i] = n == 1 ? 0.5 * (lo + hi) : lo + (hi - lo) * i / (n - 1);
  if (lo <= 0.0 && hi >= 0.0) {
    int best = 0;
    for (int i = 1; i < n; ++i)
      if (std::abs(out[i]) < std::abs(out[best])) best = i;
    out[best] = 0.0;
  }
}

}  // namespace

void TrajectoryGenerator::generate(const Pose2D& pose, const BodyVelocity& u0, Rollouts& out) const {
  const PlannerParams& p = params_;
  const int nb = p.batchSize(), ns = p.steps();
  if (out.batch != nb || out.steps != ns) out.resize(nb, ns);  // only when reconfigured
  const double period = 1.0 / p.controller_frequency;
  const double dt = p.stepDt();
  out.dt = static_cast<float>(dt);
  out.period = static_cast<float>(period);
  out.v0 = static_cast<float>(u0.v_mps);
  out.w0 = static_cast<float>(u0.omega_rps);
  // V_s ∩ V_d: what the acceleration limits reach within one period (use_dwa) or the horizon.
  const double reach = p.use_dwa ? period : p.sim_time;
  // No sample lies outside the limits: from a velocity past them (the SGV overshooting, or pushed)
  // the part of the window within them, else the limit itself, the nearest to what it reaches.
  const double v_max = p.maxSpeed();
  const double v_lo = std::max(p.min_vel_x, std::min(v_max, u0.v_mps - p.acc_lim_x * reach));
  const double v_hi = std::max(v_lo, std::min(v_max, u0.v_mps + p.acc_lim_x * reach));
  const double w_lo = std::clamp(u0.omega_rps - p.acc_lim_theta * reach, -p.max_vel_theta, p.max_vel_theta);
  const double w_hi = std::clamp(u0.omega_rps + p.acc_lim_theta * reach, w_lo, p.max_vel_theta);
  double vs[200], ws[400];
  linspace(v_lo, v_hi, p.vx_samples, vs);
  linspace(w_lo, w_hi, p.vth_samples, ws);
  for (int i = 0; i < p.vx_samples; ++i)
    for (int j = 0; j < p.vth_samples; ++j) {
      const int k = i * p.vth_samples + j;
      out.v_sample[k] = static_cast<float>(vs[i]);
      out.w_sample[k] = static_cast<float>(ws[j]);
    }
  // Ramps: v and ω each reach their sample at their own acceleration limit (the controller's
  // reference approaches each on its own), not sooner than one period; then the sample is held.
  const float v0 = out.v0, w0 = out.w0;
  const auto dv = out.v_sample - v0, dw = out.w_sample - w0;
  out.ramp_v_s = (dv.abs() / static_cast<float>(p.acc_lim_x)).max(out.period);
  out.ramp_w_s = (dw.abs() / static_cast<float>(p.acc_lim_theta)).max(out.period);
  out.v_accel = dv / out.ramp_v_s;
  out.w_accel = dw / out.ramp_w_s;

  out.x.col(0).setConstant(static_cast<float>(pose.x_m));
  out.y.col(0).setConstant(static_cast<float>(pose.y_m));
  out.yaw.col(0).setConstant(static_cast<float>(pose.yaw_rad));
  out.arc_length.setZero();
  const float fdt = static_cast<float>(dt);
  // Mean velocity over step k of u(t) = u0 + a min(t, T): with G(t) = ∫0^t min(s, T) ds
  // (t²/2 before T, T t − T²/2 after), the mean is u0 + a (G(t1) − G(t0)) / dt.
  // G(t) = m (t − m/2) with m = min(t, T) covers both cases without a branch. Every expression in
  // this loop is branch-free, so Eigen vectorises it (sin and cos included).
  const auto& ramp_v = out.ramp_v_s;
  const auto& ramp_w = out.ramp_w_s;
  for (int k = 0; k < ns; ++k) {
    const float t0 = k * fdt, t1 = (k + 1) * fdt;
    // mean of min(t, T) over the step, for each ramp
    const auto mv0 = ramp_v.min(t0), mv1 = ramp_v.min(t1), mw0 = ramp_w.min(t0), mw1 = ramp_w.min(t1);
    out.v.col(k) = v0 + out.v_accel * ((mv1 * (t1 - 0.5f * mv1) - mv0 * (t0 - 0.5f * mv0)) / fdt);
    out.w.col(k) = w0 + out.w_accel * ((mw1 * (t1 - 0.5f * mw1) - mw0 * (t0 - 0.5f * mw0)) / fdt);
    // Exact circular arc over the step: Δx = v/ω (sin(θ+ωdt) − sin θ), Δy = −v/ω (cos(θ+ωdt) − cos θ);
    // written with the chord so that ω → 0 needs no special case: chord = v dt sinc(ω dt / 2), with
    // sinc(x) = sin(x)/x by its series to x⁸: below 3e-8 relative for |x| ≤ 1 (|ω dt| ≤ 2 rad per
    // step, far beyond any yaw rate the limits allow), exact in float for the usual |x| < 0.1.
    const auto th = out.yaw.col(k);
    const auto half = 0.5f * out.w.col(k) * fdt;
    const auto x2 = half * half;
    const auto sinc = 1.0f - x2 * (1.0f / 6 - x2 * (1.0f / 120 - x2 * (1.0f / 5040 - x2 * (1.0f / 362880))));
    const auto chord = out.v.col(k) * fdt * sinc;
    const auto mid = th + half;
    out.x.col(k + 1) = out.x.col(k) + chord * mid.cos();
    out.y.col(k + 1) = out.y.col(k) + chord * mid.sin();
    out.yaw.col(k + 1) = th + out.w.col(k) * fdt;
    out.arc_length += out.v.col(k).abs() * fdt;
  }
  out.cos_yaw = out.yaw.cos();
  out.sin_yaw = out.yaw.sin();
  out.end_step.setConstant(ns);
  out.check_step.setConstant(ns);
  out.end_x = out.x.col(ns);
  out.end_y = out.y.col(ns);
  out.arrived = 0;
}

void TrajectoryGenerator::startingCost(const Rollouts& out, Eigen::Ref<Eigen::ArrayXf> cost) const {
  const PlannerParams& p = params_;
  // dwa_local_planner's minimum velocities (base_local_planner's SimpleTrajectoryGenerator): a
  // sample slower than min_vel_trans that also turns slower than min_vel_theta is not a
  // candidate. With both minima 0 (the defaults) nothing is excluded.
  constexpr float kEps = 1e-4f;
  const float min_v = static_cast<float>(p.min_vel_trans), min_w = static_cast<float>(p.min_vel_theta);
  cost = ((out.v_sample.abs() + kEps < min_v) && (out.w_sample.abs() + kEps < min_w))
             .select(std::numeric_limits<float>::infinity(), Eigen::ArrayXf::Zero(out.batch));
}

}  // namespace edwa
