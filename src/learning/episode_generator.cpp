#include "energy_dwa_local_planner/learning/episode_generator.hpp"

#include <chrono>
#include <cmath>
#include <iostream>
#include <random>
#include <stdexcept>

#include "energy_dwa_local_planner/common/invalid_input.hpp"

namespace edwa {
namespace {

std::uint64_t splitmix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

constexpr int kMaxFailures = 100;

}  // namespace

void GeneratorParams::validate() const {
  if (samples < 1) throw InvalidInput("samples", std::to_string(samples), "at least 1");
  requirePositive(min_duration_s, "min_duration_s");
  requireInRange(max_duration_s, min_duration_s, 3600.0, "max_duration_s");
  requireNonNegative(min_kept_s, "min_kept_s");
  profile.validate();
}

std::vector<EpisodeTrace> generateEpisodes(EpisodeSource& source, const LoadSampler& loads,
                                           const GeneratorParams& params,
                                           const std::function<void(std::size_t, std::size_t)>& progress,
                                           GeneratorStats* stats_out) {
  params.validate();
  const auto start = std::chrono::steady_clock::now();
  GeneratorStats stats;
  std::vector<EpisodeTrace> out;
  const double rate = source.rateHz();
  std::uint64_t stream = 0;
  while (stats.samples < params.samples) {
    std::mt19937_64 rng(splitmix(params.seed * 0x100000001b3ULL + splitmix(stream++)));
    const SampledLoad load = loads.draw(rng);
    const double duration = std::uniform_real_distribution<double>(params.min_duration_s, params.max_duration_s)(rng);
    std::size_t n = std::max<std::size_t>(2, static_cast<std::size_t>(std::lround(duration * rate)));
    n = std::min(n, params.samples - stats.samples);
    // n samples need n + 1 ticks: the last one closes the last control interval.
    const std::vector<BodyVelocity> commands = randomReferenceProfile((n + 1) / rate, rate, params.profile, rng);
    try {
      EpisodeTrace trace = source.run(load, commands);
      if (trace.slip_time_s >= 0.0) {
        ++stats.slip_cut_episodes;
        if (trace.ticks() < 2 || (trace.ticks() - 1) / rate < params.min_kept_s) {
          ++stats.dropped_short_episodes;
          continue;
        }
      }
      trace.id = static_cast<int>(out.size());
      stats.samples += trace.ticks() - 1;
      out.push_back(std::move(trace));
      ++stats.episodes;
    } catch (const std::runtime_error& err) {
      if (++stats.failed_episodes > kMaxFailures) throw;
      std::cerr << "generateEpisodes: episode stream " << (stream - 1) << " failed and is redrawn: " << err.what() << "\n";
      continue;
    }
    if (progress) progress(stats.episodes, stats.samples);
  }
  stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (stats_out) *stats_out = stats;
  return out;
}

}  // namespace edwa
