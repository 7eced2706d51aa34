// generateEpisodes: draws load sets and reference profiles and runs them through a source until
// the dataset holds the requested number of samples (DESIGN.md §6, paper Fig. 6). Episode k uses
// its own random stream seeded from (seed, k), so any episode can be regenerated alone; episode
// durations are uniform in [min, max] s (the last one is cut to hit the sample count exactly).
// With jobs > 1 the episodes run `jobs` at once, each in a child process (common/job_runner.hpp),
// and are taken in stream order as the serial loop takes them: the same episodes whatever `jobs`.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "energy_dwa_local_planner/learning/episode_source.hpp"
#include "energy_dwa_local_planner/learning/load_sampler.hpp"
#include "energy_dwa_local_planner/learning/reference_profile.hpp"

namespace edwa {

struct GeneratorParams {
  std::size_t samples = 100000;
  double min_duration_s = 10.0;
  double max_duration_s = 30.0;
  double min_kept_s = 2.0;  // an episode the source cut shorter than this (wheel slip) is redrawn
  std::uint64_t seed = 1;
  ProfileParams profile;
  int jobs = 1;  // episodes run at once, each in a child process (1: in this process, one after another)
  void validate() const;
};

struct GeneratorStats {
  std::size_t episodes = 0;
  std::size_t samples = 0;
  std::size_t failed_episodes = 0;  // the source threw (e.g. the simulator diverged); redrawn
  std::size_t slip_cut_episodes = 0;  // ended early at a wheel slip (kept when long enough)
  std::size_t dropped_short_episodes = 0;  // cut below min_kept_s; redrawn
  double seconds = 0.0;
};

// progress(episodes done, samples done) is called after every episode.
std::vector<EpisodeTrace> generateEpisodes(EpisodeSource& source, const LoadSampler& loads,
                                           const GeneratorParams& params,
                                           const std::function<void(std::size_t, std::size_t)>& progress,
                                           GeneratorStats* stats = nullptr);

}  // namespace edwa
