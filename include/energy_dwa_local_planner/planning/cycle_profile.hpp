// Where one control cycle's time goes. DwaPlanner times its own stages (local plan and distance
// grids, trajectory generation, each critic, selection) into StageTimes every cycle; a host (the
// move_base plugin, planner_node, MissionRunner) adds its own stages around it (robot pose and
// odometry, the costmap copy, publishing) and accumulates them in a CycleProfile over a whole run:
// per stage the count, mean and quantiles from a log-spaced histogram (80 bins per decade from
// 1 µs, so a quantile is within 3 % of the true one). Both are sized at configuration; adding a
// cycle neither allocates nor throws.
#pragma once

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

namespace edwa {

// One cycle's stage durations (ms); a stage that did not run this cycle is negative.
struct StageTimes {
  static constexpr int kMaxStages = 24;
  std::array<float, kMaxStages> ms{};
  int count = 0;  // stages defined (names from the owner's stageNames())
  void clear() { ms.fill(-1.0f); }
};

// Marks the time since the previous mark against a stage (a steady clock, so the marks of one
// cycle add up to its wall time).
class StageClock {
 public:
  void start() { last_ = std::chrono::steady_clock::now(); }
  void mark(StageTimes& into, int stage) {
    const auto now = std::chrono::steady_clock::now();
    into.ms[stage] = std::chrono::duration<float, std::milli>(now - last_).count();
    last_ = now;
  }
  // The same, added to what the stage already has this cycle (a stage timed in several pieces).
  void accumulate(StageTimes& into, int stage) {
    const auto now = std::chrono::steady_clock::now();
    into.ms[stage] = std::max(0.0f, into.ms[stage]) + std::chrono::duration<float, std::milli>(now - last_).count();
    last_ = now;
  }
  // The time since start() or the last mark without marking (ms).
  float elapsedMs() const {
    return std::chrono::duration<float, std::milli>(std::chrono::steady_clock::now() - last_).count();
  }

 private:
  std::chrono::steady_clock::time_point last_{};
};

class CycleProfile {
 public:
  // Stage names in the order of their indices; throws InvalidInput beyond StageTimes::kMaxStages.
  void configure(const std::vector<std::string>& names);
  const std::vector<std::string>& names() const { return names_; }
  // Adds every stage of `t` that ran (≥ 0). Never allocates.
  void add(const StageTimes& t);
  void reset();

  struct Stage {
    std::string name;
    std::uint64_t cycles = 0;  // cycles in which it ran
    double mean_ms = 0, median_ms = 0, p99_ms = 0, max_ms = 0;
  };
  std::vector<Stage> summary() const;
  // Cycles in which stage `i` ran (0 for an unknown stage).
  std::uint64_t cycles(std::size_t i) const { return i < stages_.size() ? stages_[i].count : 0; }
  // "name median/p99, ..." in ms, into a caller's buffer (no allocation): for the hosts' log lines.
  void format(char* out, std::size_t size) const;

 private:
  static constexpr int kBinsPerDecade = 80;
  static constexpr int kDecades = 6;  // 1 µs .. 1 s; longer ones land in the last bin
  static constexpr int kBins = kBinsPerDecade * kDecades;
  struct Histogram {
    std::array<std::uint32_t, kBins> bins{};
    std::uint64_t count = 0;
    double sum_ms = 0, max_ms = 0;
  };
  double quantile(const Histogram& h, double q) const;

  std::vector<std::string> names_;
  std::vector<Histogram> stages_;
};

// A host's whole cycle (the plugin's computeVelocityCommands, planner_node's timer): stage 0 is
// the cycle, then the host's stages before the planner, the planner's, the host's after it.
class HostCycleTimer {
 public:
  void configure(const std::string& cycle, const std::vector<std::string>& before,
                 const std::vector<std::string>& planner, const std::vector<std::string>& after);
  void begin();
  void markBefore(int i) { clock_.mark(stages_, 1 + i); }
  // The planner's stages of this cycle; the host's clock restarts after them.
  void plannerDone(const StageTimes& planner);
  void markAfter(int i) { clock_.mark(stages_, 1 + n_before_ + n_planner_ + i); }
  void end();  // the cycle's total, into the profile
  const CycleProfile& profile() const { return profile_; }
  // True once every `period_s` of wall time (the host logs its summary then).
  bool logDue(double period_s);

 private:
  CycleProfile profile_;
  StageTimes stages_;
  StageClock clock_;
  std::chrono::steady_clock::time_point start_{}, last_log_{};
  int n_before_ = 0, n_planner_ = 0;
};

}  // namespace edwa
