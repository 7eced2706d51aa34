#include "energy_dwa_local_planner/floor/speed_profile.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/dynamics/kinematics.hpp"
#include "energy_dwa_local_planner/planning/planner_params.hpp"

namespace edwa {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kSlack = 1e-9;  // grid speeds put accelerations exactly on the limits
}  // namespace

MotionLimits MotionLimits::from(const PlannerParams& planner, const MotorParams& motor) {
  MotionLimits m;
  m.max_vel_x_mps = planner.max_vel_x;
  m.max_vel_theta_rps = planner.max_vel_theta;
  m.acc_lim_x_mps2 = planner.acc_lim_x;
  m.acc_lim_theta_rps2 = planner.acc_lim_theta;
  m.torque_limit_nm = motor.torque_limit_nm;
  return m;
}

void MotionLimits::validate(const std::string& p) const {
  requirePositive(max_vel_x_mps, p + ".max_vel_x");
  requirePositive(max_vel_theta_rps, p + ".max_vel_theta");
  requirePositive(acc_lim_x_mps2, p + ".acc_lim_x");
  requirePositive(acc_lim_theta_rps2, p + ".acc_lim_theta");
  requirePositive(torque_limit_nm, p + ".torque_limit_nm");
}

double MotionLimits::driveSpeedLimit(double kappa) const {
  const double k = std::abs(kappa);
  return k * max_vel_x_mps > max_vel_theta_rps ? max_vel_theta_rps / k : max_vel_x_mps;
}

void ProfileParams::validate(const std::string& p) const {
  if (speed_levels < 4 || speed_levels > 2000)
    throw InvalidInput(p + ".speed_levels", std::to_string(speed_levels), "an integer in [4, 2000]");
}

const char* toString(ProfileObjective o) { return o == ProfileObjective::kEnergy ? "energy" : "time"; }

SpeedProfiler::SpeedProfiler(const KineticModel& model, const PowerModel& power, const MotionLimits& limits,
                             const ProfileParams& params)
    : model_(model), power_(power), limits_(limits), params_(params) {
  limits_.validate();
  params_.validate();
}

double SpeedProfiler::unit(const PathSample& s) const {
  return (s.isTurn() ? limits_.max_vel_theta_rps : limits_.max_vel_x_mps) / params_.speed_levels;
}

double SpeedProfiler::steadyPowerW(const BodyVelocity& u) const {
  const WheelPair tau = model_.inverse(u, {0.0, 0.0});
  if (std::max(std::abs(tau.right), std::abs(tau.left)) > limits_.torque_limit_nm) return kInf;
  return power_.motorPowerW(tau, wheelSpeeds(u, model_.drive())).sum();
}

SpeedProfiler::Step SpeedProfiler::step(const PathSample& s0, const PathSample& s1, double a, double b) const {
  Step out;
  const double dq = s1.dq;
  if (!(dq > 0.0) || !(a + b > 0.0) || a < 0.0 || b < 0.0) return out;
  const double qdd = (b * b - a * a) / (2.0 * dq);
  const double dt = 2.0 * dq / (a + b);
  const double dcv = (s1.drive_v - s0.drive_v) / dq, dcw = (s1.drive_w - s0.drive_w) / dq;
  // Times (fractions of dt) where the kinematic limits are checked: both ends and the Gauss
  // points, where the torques are checked and the power integrated (weights 5/18, 8/18, 5/18).
  static const double kAt[5] = {0.0, 0.5 - std::sqrt(0.15), 0.5, 0.5 + std::sqrt(0.15), 1.0};
  static const double kWeight[5] = {0.0, 5.0 / 18.0, 8.0 / 18.0, 5.0 / 18.0, 0.0};
  const MotionLimits& L = limits_;
  double energy = 0.0, worst = 0.0;
  for (int k = 0; k < 5; ++k) {
    const double t = kAt[k] * dt;
    const double qd = k == 4 ? b : a + qdd * t;
    const double q = k == 4 ? dq : a * t + 0.5 * qdd * t * t;
    const double cv = s0.drive_v + dcv * q, cw = s0.drive_w + dcw * q;
    const BodyVelocity u{cv * qd, cw * qd};
    const BodyAcceleration acc{dcv * qd * qd + cv * qdd, dcw * qd * qd + cw * qdd};
    if (u.v_mps > L.max_vel_x_mps * (1 + kSlack) || std::abs(u.omega_rps) > L.max_vel_theta_rps * (1 + kSlack) ||
        std::abs(acc.v_dot_mps2) > L.acc_lim_x_mps2 * (1 + kSlack) ||
        std::abs(acc.omega_dot_rps2) > L.acc_lim_theta_rps2 * (1 + kSlack))
      return out;
    if (kWeight[k] == 0.0) continue;  // the ends: kinematic limits only
    const WheelPair tau = model_.inverse(u, acc);  // eq. 6 + rolling resistance + drivetrain friction
    worst = std::max({worst, std::abs(tau.right), std::abs(tau.left)});
    if (worst > L.torque_limit_nm) return out;
    energy += kWeight[k] * power_.motorPowerW(tau, wheelSpeeds(u, model_.drive())).sum();
  }
  out.ok = true;
  out.energy_j = energy * dt;
  out.time_s = dt;
  out.max_torque_nm = worst;
  return out;
}

SpeedProfile SpeedProfiler::solve(const std::vector<PathSample>& path, ProfileObjective objective) const {
  SpeedProfile out;
  const std::size_t n = path.size();
  const int N = params_.speed_levels, W = N + 1;
  if (n < 2) {
    out.feasible = true;
    out.qdot.assign(n, 0.0), out.t_s.assign(n, 0.0), out.energy_j.assign(n, 0.0);
    return out;
  }
  // Highest level per sample: the curvature's speed limit; rest at the ends and at stops.
  std::vector<int> top(n);
  for (std::size_t i = 0; i < n; ++i) {
    const PathSample& s = path[i];
    const double vmax = s.isTurn() ? limits_.max_vel_theta_rps : limits_.driveSpeedLimit(s.drive_w);
    top[i] = std::min(N, static_cast<int>(std::floor(vmax / unit(s) + 1e-9)));
  }
  top.front() = top.back() = 0;
  for (std::size_t i = 1; i < n; ++i)
    if (path[i].dq <= 0.0) top[i] = top[i - 1] = 0;
  for (std::size_t i = 1; i < n; ++i)
    if (path[i].dq > 0.0 && path[i].isTurn() != path[i - 1].isTurn())
      throw InvalidInput("floor path sample " + std::to_string(i), "a drive next to a turn on the spot",
                         "a stop sample (dq = 0) between them");

  std::vector<double> cost(n * W, kInf);
  std::vector<std::int16_t> from(n * W, -1);
  cost[0] = 0.0;
  // A step's cost depends on the two samples only through (drive_v, drive_w) at both and dq:
  // along straights and arcs of constant curvature consecutive steps are alike, and their
  // transitions are computed once (entries stamped with the step's generation).
  struct Cached {
    std::uint32_t generation = 0;
    Step step;
  };
  std::vector<Cached> cache(static_cast<std::size_t>(W) * W);
  std::uint32_t generation = 0;
  double signature[5] = {NAN, NAN, NAN, NAN, NAN};
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const PathSample &s0 = path[i], &s1 = path[i + 1];
    const double sig[5] = {s0.drive_v, s0.drive_w, s1.drive_v, s1.drive_w, s1.dq};
    if (!std::equal(sig, sig + 5, signature)) ++generation, std::copy(sig, sig + 5, signature);
    const double* c0 = &cost[i * W];
    double* c1 = &cost[(i + 1) * W];
    std::int16_t* f1 = &from[(i + 1) * W];
    if (s1.dq <= 0.0) {  // a stop: stand still
      c1[0] = c0[0], f1[0] = 0;
      continue;
    }
    const double u0 = unit(s0), u1 = unit(s1);
    const double acc = s1.isTurn() ? limits_.acc_lim_theta_rps2 : limits_.acc_lim_x_mps2;
    for (int ja = 0; ja <= top[i]; ++ja) {
      if (!std::isfinite(c0[ja])) continue;
      const double a = ja * u0;
      // Levels reachable within the path-speed acceleration limit (the full check is in step()).
      const double lo2 = a * a - 2.0 * acc * s1.dq, hi2 = a * a + 2.0 * acc * s1.dq;
      const int jlo = lo2 > 0.0 ? static_cast<int>(std::ceil(std::sqrt(lo2) / u1 - 1e-6)) : 0;
      const int jhi = std::min(top[i + 1], static_cast<int>(std::floor(std::sqrt(hi2) / u1 + 1e-6)));
      for (int jb = std::max(jlo, 0); jb <= jhi; ++jb) {
        if (ja == 0 && jb == 0) continue;
        Cached& e = cache[static_cast<std::size_t>(ja) * W + jb];
        if (e.generation != generation) e.step = step(s0, s1, a, jb * u1), e.generation = generation;
        const Step& st = e.step;
        if (!st.ok) continue;
        const double c = c0[ja] + (objective == ProfileObjective::kEnergy ? st.energy_j : st.time_s);
        if (c < c1[jb]) c1[jb] = c, f1[jb] = static_cast<std::int16_t>(ja);
      }
    }
  }
  if (!std::isfinite(cost[(n - 1) * W])) {
    // The first sample from which no admissible profile goes on, for the message.
    std::size_t stuck = n - 1;
    for (std::size_t i = 1; i < n; ++i) {
      bool any = false;
      for (int j = 0; j < W && !any; ++j) any = std::isfinite(cost[i * W + j]);
      if (!any) {
        stuck = i;
        break;
      }
    }
    out.reason = "no admissible speed profile past path sample " + std::to_string(stuck) + " of " + std::to_string(n) +
                 " (at (" + formatNumber(std::round(path[stuck].x_m * 100) / 100) + ", " +
                 formatNumber(std::round(path[stuck].y_m * 100) / 100) + "))";
    return out;
  }
  std::vector<int> level(n, 0);
  for (std::size_t i = n - 1; i > 0; --i) level[i - 1] = from[i * W + level[i]];
  out.qdot.resize(n), out.t_s.assign(n, 0.0), out.energy_j.assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) out.qdot[i] = level[i] * unit(path[i]);
  for (std::size_t i = 1; i < n; ++i) {
    out.t_s[i] = out.t_s[i - 1], out.energy_j[i] = out.energy_j[i - 1];
    if (path[i].dq <= 0.0) continue;
    const Step st = step(path[i - 1], path[i], out.qdot[i - 1], out.qdot[i]);
    out.t_s[i] += st.time_s, out.energy_j[i] += st.energy_j;
    out.max_torque_nm = std::max(out.max_torque_nm, st.max_torque_nm);
  }
  out.feasible = true;
  return out;
}

}  // namespace edwa
