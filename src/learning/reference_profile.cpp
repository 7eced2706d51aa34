#include "energy_dwa_local_planner/learning/reference_profile.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "energy_dwa_local_planner/common/invalid_input.hpp"

namespace edwa {
namespace {

double uniform(std::mt19937_64& rng, double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }

enum class Segment { kStep, kRamp, kSine, kTurn, kStop };

Segment drawSegment(std::mt19937_64& rng) {
  const double u = uniform(rng, 0.0, 1.0);
  if (u < 0.25) return Segment::kStep;
  if (u < 0.45) return Segment::kRamp;
  if (u < 0.65) return Segment::kSine;
  if (u < 0.85) return Segment::kTurn;
  return Segment::kStop;
}

double drawSpeed(std::mt19937_64& rng, const ProfileParams& p) {
  return uniform(rng, 0.0, 1.0) < p.reverse_probability ? -uniform(rng, 0.0, p.max_reverse_mps)
                                                        : uniform(rng, 0.0, p.max_v_mps);
}

}  // namespace

void ProfileParams::validate(const std::string& prefix) const {
  requirePositive(max_v_mps, prefix + ".max_v_mps");
  requireNonNegative(max_reverse_mps, prefix + ".max_reverse_mps");
  requirePositive(max_omega_rps, prefix + ".max_omega_rps");
  requireInRange(reverse_probability, 0.0, 1.0, prefix + ".reverse_probability");
  requireInRange(straight_probability, 0.0, 1.0, prefix + ".straight_probability");
}

std::vector<BodyVelocity> randomReferenceProfile(double duration_s, double rate_hz, const ProfileParams& p,
                                                 std::mt19937_64& rng) {
  requirePositive(duration_s, "profile duration_s");
  requirePositive(rate_hz, "profile rate_hz");
  p.validate();
  const std::size_t n = static_cast<std::size_t>(std::lround(duration_s * rate_hz));
  const double dt = 1.0 / rate_hz;
  std::vector<BodyVelocity> out;
  out.reserve(n);
  BodyVelocity current;
  while (out.size() < n) {
    const Segment kind = drawSegment(rng);
    const double length_s = kind == Segment::kStop ? uniform(rng, 0.5, 2.0) : uniform(rng, 1.0, 5.0);
    const std::size_t steps = std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(length_s * rate_hz)));
    const BodyVelocity start = current;
    BodyVelocity target{drawSpeed(rng, p), uniform(rng, -p.max_omega_rps, p.max_omega_rps)};
    double v0 = 0, av = 0, fv = 0, phv = 0, w0 = 0, aw = 0, fw = 0, phw = 0;
    if (kind == Segment::kSine) {
      v0 = uniform(rng, 0.0, 0.7 * p.max_v_mps);
      av = uniform(rng, 0.0, std::min(v0 + p.max_reverse_mps, p.max_v_mps - v0));
      w0 = uniform(rng, -0.5, 0.5) * p.max_omega_rps;
      aw = uniform(rng, 0.0, p.max_omega_rps - std::abs(w0));
      fv = uniform(rng, 0.1, 1.0), fw = uniform(rng, 0.1, 1.0);
      phv = uniform(rng, 0.0, 2 * M_PI), phw = uniform(rng, 0.0, 2 * M_PI);
    } else if (kind == Segment::kTurn) {
      const bool in_place = uniform(rng, 0.0, 1.0) < 0.2;
      target.v_mps = in_place ? 0.0 : uniform(rng, 0.1, 0.8) * p.max_v_mps;
      target.omega_rps = (uniform(rng, 0.0, 1.0) < 0.5 ? -1.0 : 1.0) * uniform(rng, 0.3, 1.0) * p.max_omega_rps;
    } else if (kind == Segment::kStop) {
      target = {};
    } else if (uniform(rng, 0.0, 1.0) < p.straight_probability) {  // a straight step or ramp
      target.omega_rps = 0.0;
    }
    for (std::size_t i = 0; i < steps && out.size() < n; ++i) {
      const double t = i * dt;
      BodyVelocity cmd = target;
      if (kind == Segment::kRamp) {
        const double f = static_cast<double>(i + 1) / static_cast<double>(steps);
        cmd = {start.v_mps + f * (target.v_mps - start.v_mps), start.omega_rps + f * (target.omega_rps - start.omega_rps)};
      } else if (kind == Segment::kSine) {
        cmd = {v0 + av * std::sin(2 * M_PI * fv * t + phv), w0 + aw * std::sin(2 * M_PI * fw * t + phw)};
      }
      cmd.v_mps = std::clamp(cmd.v_mps, -p.max_reverse_mps, p.max_v_mps);
      cmd.omega_rps = std::clamp(cmd.omega_rps, -p.max_omega_rps, p.max_omega_rps);
      out.push_back(cmd);
      current = cmd;
    }
  }
  return out;
}

std::string describeProfiles(const ProfileParams& p) {
  char buf[800];
  std::snprintf(buf, sizeof(buf),
                "chains of segments (step 25 %%, ramp 20 %%, sine 20 %%, turn 20 %%, stop 15 %%), 1-5 s each (stops "
                "0.5-2 s): steps to random targets, linear ramps, sines at 0.1-1 Hz, arcs at 0.1-0.8 x max v with "
                "0.3-1 x max omega or turns in place, stops; a step or ramp is straight (omega 0) with probability "
                "%.2g. v in [-%.3g, %.3g] m/s (reverse with probability %.2g per segment), omega in [-%.3g, %.3g] "
                "rad/s; the controller's reference follows these commands at the acceleration limits.",
                p.straight_probability, p.max_reverse_mps, p.max_v_mps, p.reverse_probability, p.max_omega_rps,
                p.max_omega_rps);
  return buf;
}

}  // namespace edwa
