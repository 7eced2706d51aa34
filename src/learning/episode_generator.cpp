#include "energy_dwa_local_planner/learning/episode_generator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <iostream>
#include <random>
#include <stdexcept>

#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/common/job_runner.hpp"

namespace edwa {
namespace {

std::uint64_t splitmix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

constexpr int kMaxFailures = 100;

// Episode `stream`'s draws: its load set, its length and its commands, cut to `remaining` samples.
struct Planned {
  std::uint64_t stream = 0;
  SampledLoad load;
  std::size_t full_n = 0, n = 0;  // samples before and after the cut
  std::vector<BodyVelocity> commands;
};

Planned plan(std::uint64_t stream, const LoadSampler& loads, const GeneratorParams& params, double rate,
             std::size_t remaining) {
  Planned p;
  p.stream = stream;
  std::mt19937_64 rng(splitmix(params.seed * 0x100000001b3ULL + splitmix(stream)));
  p.load = loads.draw(rng);
  const double duration = std::uniform_real_distribution<double>(params.min_duration_s, params.max_duration_s)(rng);
  p.full_n = std::max<std::size_t>(2, static_cast<std::size_t>(std::lround(duration * rate)));
  p.n = std::min(p.full_n, remaining);
  // n samples need n + 1 ticks: the last one closes the last control interval.
  p.commands = randomReferenceProfile((p.n + 1) / rate, rate, params.profile, rng);
  return p;
}

// Takes a trace the source made (or its failure) as the serial loop does: kept, dropped as cut
// too short, or counted as failed (thrown on past kMaxFailures).
void take(EpisodeTrace trace, const std::string& failure, const Planned& p, const GeneratorParams& params, double rate,
          GeneratorStats& stats, std::vector<EpisodeTrace>& out,
          const std::function<void(std::size_t, std::size_t)>& progress) {
  if (!failure.empty()) {
    if (++stats.failed_episodes > kMaxFailures) throw std::runtime_error(failure);
    std::cerr << "generateEpisodes: episode stream " << p.stream << " failed and is redrawn: " << failure << "\n";
    return;
  }
  if (trace.slip_time_s >= 0.0) {
    ++stats.slip_cut_episodes;
    if (trace.ticks() < 2 || (trace.ticks() - 1) / rate < params.min_kept_s) {
      ++stats.dropped_short_episodes;
      return;
    }
  }
  trace.id = static_cast<int>(out.size());
  stats.samples += trace.ticks() - 1;
  out.push_back(std::move(trace));
  ++stats.episodes;
  if (progress) progress(stats.episodes, stats.samples);
}

// A trace's signals through the pipe of runJobs: the tick count, the five columns, slip_time_s.
std::string encode(const EpisodeTrace& t) {
  const std::uint64_t n = t.ticks();
  std::string out(sizeof n + (5 * n + 1) * sizeof(double), '\0');
  char* at = &out[0];
  std::memcpy(at, &n, sizeof n), at += sizeof n;
  for (const std::vector<double>* col : {&t.t_s, &t.v_mps, &t.omega_rps, &t.tau_r_nm, &t.tau_l_nm}) {
    if (col->size() != n) throw std::runtime_error("generateEpisodes: a trace's columns differ in length");
    std::memcpy(at, col->data(), n * sizeof(double)), at += n * sizeof(double);
  }
  std::memcpy(at, &t.slip_time_s, sizeof(double));
  return out;
}

EpisodeTrace decode(const std::string& bytes, const SampledLoad& load) {
  EpisodeTrace t;
  t.load = load;
  std::uint64_t n = 0;
  if (bytes.size() < sizeof n) throw std::runtime_error("generateEpisodes: a truncated trace from a child process");
  std::memcpy(&n, bytes.data(), sizeof n);
  if (bytes.size() != sizeof n + (5 * n + 1) * sizeof(double))
    throw std::runtime_error("generateEpisodes: a trace of the wrong size from a child process");
  const char* at = bytes.data() + sizeof n;
  for (std::vector<double>* col : {&t.t_s, &t.v_mps, &t.omega_rps, &t.tau_r_nm, &t.tau_l_nm}) {
    col->resize(n);
    std::memcpy(col->data(), at, n * sizeof(double)), at += n * sizeof(double);
  }
  std::memcpy(&t.slip_time_s, at, sizeof(double));
  return t;
}

}  // namespace

void GeneratorParams::validate() const {
  if (samples < 1) throw InvalidInput("samples", std::to_string(samples), "at least 1");
  requirePositive(min_duration_s, "min_duration_s");
  requireInRange(max_duration_s, min_duration_s, 3600.0, "max_duration_s");
  requireNonNegative(min_kept_s, "min_kept_s");
  if (jobs < 1) throw InvalidInput("jobs", std::to_string(jobs), "at least 1");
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
  if (params.jobs == 1) {
    while (stats.samples < params.samples) {
      const Planned p = plan(stream++, loads, params, rate, params.samples - stats.samples);
      EpisodeTrace trace;
      std::string failure;
      try {
        trace = source.run(p.load, p.commands);
      } catch (const std::runtime_error& err) {
        failure = err.what();
      }
      take(std::move(trace), failure, p, params, rate, stats, out, progress);
    }
  }
  while (stats.samples < params.samples) {
    // A round: the next streams, planned as if each were kept whole (the serial loop cuts only
    // the last one), run in child processes, then taken in order while the plan holds; from a
    // stream whose cut the plan got wrong (one before it was dropped or cut short) the round is
    // discarded and the next one starts there.
    std::vector<Planned> round;
    for (std::size_t assumed = stats.samples;
         round.size() < 4 * static_cast<std::size_t>(params.jobs) && assumed < params.samples;) {
      round.push_back(plan(stream + round.size(), loads, params, rate, params.samples - assumed));
      assumed += round.back().n;
    }
    std::size_t used = 0;
    bool stop = false;
    const Job job = [&](std::size_t k, const JobContext&) -> std::vector<std::string> {
      try {
        return {"", encode(source.run(round[k].load, round[k].commands))};
      } catch (const std::runtime_error& err) {
        return {err.what()};  // the serial loop's redrawn failure (any other exception ends the child: fatal)
      }
    };
    JobRunnerOptions options;
    options.jobs = params.jobs;
    runJobs(round.size(), job, [&](std::size_t k, JobOutcome& r) {
      const Planned& p = round[k];
      if (stop || stats.samples >= params.samples || p.n != std::min(p.full_n, params.samples - stats.samples)) {
        stop = true;
        return;
      }
      if (!r.ok)
        throw std::runtime_error("generateEpisodes: episode stream " + std::to_string(p.stream) + ": its process " + r.error);
      const bool failed = r.parts.size() == 1;
      take(failed ? EpisodeTrace{} : decode(r.parts.at(1), p.load), failed ? r.parts[0] : "", p, params, rate, stats, out,
           progress);
      ++used;
    }, options);
    stream += used;
  }
  stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (stats_out) *stats_out = stats;
  return out;
}

}  // namespace edwa
