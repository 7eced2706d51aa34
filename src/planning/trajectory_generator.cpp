#include "energy_dwa_local_planner/planning/trajectory_generator.hpp"

#include <algorithm>
#include <cmath>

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
  // V_s ∩ V_d: the dynamic window over one control period, within the limits.
  const double v_lo = std::max(p.min_vel_x, u0.v_mps - p.acc_lim_x * period);
  const double v_hi = std::max(v_lo, std::min(p.max_vel_x, u0.v_mps + p.acc_lim_x * period));
  const double w_lo = std::max(-p.max_vel_theta, u0.omega_rps - p.acc_lim_theta * period);
  const double w_hi = std::max(w_lo, std::min(p.max_vel_theta, u0.omega_rps + p.acc_lim_theta * period));
  double vs[200], ws[400];
  linspace(v_lo, v_hi, p.vx_samples, vs);
  linspace(w_lo, w_hi, p.vth_samples, ws);
  for (int i = 0; i < p.vx_samples; ++i)
    for (int j = 0; j < p.vth_samples; ++j) {
      const int k = i * p.vth_samples + j;
      double w = ws[j];
      if (w != 0.0 && std::abs(w) < p.min_vel_theta) w = std::copysign(p.min_vel_theta, w);
      out.v_sample[k] = static_cast<float>(vs[i]);
      out.w_sample[k] = static_cast<float>(w);
    }
  // Ramp: reach the sample after one control period (at most the limits' acceleration), then hold.
  out.ramp_steps = std::max(1, static_cast<int>(std::ceil(period / dt - 1e-9)));
  out.ramp_steps = std::min(out.ramp_steps, ns);
  out.ramp_fraction.resize(out.ramp_steps);  // no-op after the first cycle
  for (int k = 0; k < out.ramp_steps; ++k) out.ramp_fraction[k] = static_cast<float>(std::min(1.0, (k + 0.5) * dt / period));
  const float inv_period = static_cast<float>(1.0 / period);
  out.v_accel = (out.v_sample - static_cast<float>(u0.v_mps)) * inv_period;
  out.w_accel = (out.w_sample - static_cast<float>(u0.omega_rps)) * inv_period;

  out.x.col(0).setConstant(static_cast<float>(pose.x_m));
  out.y.col(0).setConstant(static_cast<float>(pose.y_m));
  out.yaw.col(0).setConstant(static_cast<float>(pose.yaw_rad));
  out.arc_length.setZero();
  const float fdt = static_cast<float>(dt);
  for (int k = 0; k < ns; ++k) {
    if (k < out.ramp_steps) {  // mean velocity over the step on the linear ramp
      const float f = out.ramp_fraction[k];
      out.v.col(k) = static_cast<float>(u0.v_mps) + f * (out.v_sample - static_cast<float>(u0.v_mps));
      out.w.col(k) = static_cast<float>(u0.omega_rps) + f * (out.w_sample - static_cast<float>(u0.omega_rps));
    } else {
      out.v.col(k) = out.v_sample;
      out.w.col(k) = out.w_sample;
    }
    // Exact circular arc over the step: Δx = v/ω (sin(θ+ωdt) − sin θ), Δy = −v/ω (cos(θ+ωdt) − cos θ);
    // written with the chord so that ω → 0 needs no special case: chord = v dt sinc(ω dt / 2).
    const auto th = out.yaw.col(k);
    const auto half = 0.5f * out.w.col(k) * fdt;
    const auto sinc = (half.abs() < 1e-4f).select(1.0f - half * half / 6.0f, half.sin() / half);
    const auto chord = out.v.col(k) * fdt * sinc;
    const auto mid = th + half;
    out.x.col(k + 1) = out.x.col(k) + chord * mid.cos();
    out.y.col(k + 1) = out.y.col(k) + chord * mid.sin();
    out.yaw.col(k + 1) = th + out.w.col(k) * fdt;
    out.arc_length += out.v.col(k).abs() * fdt;
  }
  out.cos_yaw = out.yaw.cos();
  out.sin_yaw = out.yaw.sin();
  out.cost.setZero();
}

}  // namespace edwa
