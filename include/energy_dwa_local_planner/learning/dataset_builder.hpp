// Turns clean episode traces into a dataset under one noise type (DESIGN.md §6,
// common/noise_type.hpp):
//  - σ of each measured signal = its noise fraction × that signal's standard deviation over the
//    whole (clean) dataset: velocities v, ω → noiseFractions().velocity, torques τ_r, τ_l →
//    noiseFractions().torque; zero-mean Gaussian, independent per sample and signal;
//  - accelerations v̇, ω̇ come from the noisy velocities through the IntervalDerivative filter,
//    never noised directly; the *_true columns hold the clean signals and the same filter on
//    the clean velocities;
//  - r_x, r_y, m, I_z are the load's ground truth (not measured, not noised).
// Sample k of an episode is tick k = 0 … n−1 of its trace (the last tick only closes interval
// n−1). The noise stream is seeded from (seed, noise type), so a file is reproducible.
#pragma once

#include <cstdint>
#include <vector>

#include "energy_dwa_local_planner/common/noise_type.hpp"
#include "energy_dwa_local_planner/learning/dataset.hpp"
#include "energy_dwa_local_planner/learning/derivative_filter.hpp"
#include "energy_dwa_local_planner/learning/episode_source.hpp"

namespace edwa {

struct NoiseLevels {
  NoiseType type = NoiseType::kNone;
  NoiseFractions fractions;
  // Standard deviation of the clean signal over the dataset and the σ applied, per signal.
  double v_std = 0, omega_std = 0, tau_r_std = 0, tau_l_std = 0;
  double v_sigma = 0, omega_sigma = 0, tau_r_sigma = 0, tau_l_sigma = 0;
};

Dataset buildDataset(const std::vector<EpisodeTrace>& episodes, NoiseType noise, std::uint64_t seed,
                     const IntervalDerivative& derivative, NoiseLevels* levels = nullptr);

}  // namespace edwa
