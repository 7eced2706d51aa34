// Random reference velocity profiles for the datasets (paper Fig. 6: "various reference
// velocities"): a chain of segments, each 1-5 s unless said otherwise —
//   step   a new random (v, ω) target, reached at the acceleration limits by the reference shaping
//   ramp   a linear change from the current target to a new one over the segment
//   sine   v and ω oscillating about random centres at 0.1-1 Hz
//   turn   an arc (0.1-0.8 m/s with 0.3-1 rad/s) or, one time in five, a turn in place
//   stop   (0, 0) for 0.5-2 s
// sampled at the controller rate and clipped to the SGV's limits. Reverse driving (v < 0) is
// drawn with probability `reverse_probability` per segment. A step or ramp goes straight (ω = 0)
// with probability `straight_probability`: SGVs drive straight most of the time, and the planner
// asks model 2 most often about straight ramps and holds, which random (v, ω) targets hardly ever
// give (with uniform ω, 33 samples in 400 000 were straight accelerations near 0.5 m/s²).
#pragma once

#include <random>
#include <string>
#include <vector>

#include "energy_dwa_local_planner/dynamics/body_motion.hpp"

namespace edwa {

struct ProfileParams {
  double max_v_mps = 1.0;        // |v| ≤ 1 m/s forward
  double max_reverse_mps = 0.5;  // and ≤ 0.5 m/s backward
  double max_omega_rps = 1.0;    // |ω| ≤ 1 rad/s
  double reverse_probability = 0.1;
  double straight_probability = 0.5;  // of a step or ramp segment having ω = 0
  void validate(const std::string& prefix = "profile") const;
};

// Commands at `rate_hz` covering `duration_s` (round(duration · rate) entries).
std::vector<BodyVelocity> randomReferenceProfile(double duration_s, double rate_hz, const ProfileParams& params,
                                                 std::mt19937_64& rng);
std::string describeProfiles(const ProfileParams& params);

}  // namespace edwa
