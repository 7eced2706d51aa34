#include "energy_dwa_local_planner/planning/cycle_profile.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "energy_dwa_local_planner/common/invalid_input.hpp"

namespace edwa {

void CycleProfile::configure(const std::vector<std::string>& names) {
  if (static_cast<int>(names.size()) > StageTimes::kMaxStages)
    throw InvalidInput("cycle stages", std::to_string(names.size()), "at most " + std::to_string(StageTimes::kMaxStages));
  names_ = names;
  stages_.assign(names_.size(), Histogram{});
}

void CycleProfile::reset() { std::fill(stages_.begin(), stages_.end(), Histogram{}); }

void CycleProfile::add(const StageTimes& t) {
  const std::size_t n = std::min<std::size_t>(stages_.size(), static_cast<std::size_t>(StageTimes::kMaxStages));
  for (std::size_t i = 0; i < n; ++i) {
    const double ms = t.ms[i];
    if (!(ms >= 0.0)) continue;  // did not run (or NaN)
    Histogram& h = stages_[i];
    // Bin k holds [10^(k/80) µs, 10^((k+1)/80) µs); below 1 µs in bin 0, beyond 1 s in the last.
    const double us = std::max(ms * 1e3, 1.0);
    const int k = std::min(kBins - 1, static_cast<int>(std::floor(std::log10(us) * kBinsPerDecade)));
    ++h.bins[static_cast<std::size_t>(k)];
    ++h.count;
    h.sum_ms += ms;
    h.max_ms = std::max(h.max_ms, ms);
  }
}

double CycleProfile::quantile(const Histogram& h, double q) const {
  if (h.count == 0) return 0.0;
  const double rank = q * static_cast<double>(h.count - 1);  // as the sorted sample's index
  std::uint64_t below = 0;
  for (int k = 0; k < kBins; ++k) {
    const std::uint64_t in = h.bins[static_cast<std::size_t>(k)];
    if (in > 0 && static_cast<double>(below + in) > rank) {
      // Within the bin, spread evenly on the log scale.
      const double f = (rank - static_cast<double>(below) + 0.5) / static_cast<double>(in);
      const double us = std::pow(10.0, (k + std::clamp(f, 0.0, 1.0)) / kBinsPerDecade);
      return std::min(us * 1e-3, h.max_ms);
    }
    below += in;
  }
  return h.max_ms;
}

std::vector<CycleProfile::Stage> CycleProfile::summary() const {
  std::vector<Stage> out;
  out.reserve(stages_.size());
  for (std::size_t i = 0; i < stages_.size(); ++i) {
    const Histogram& h = stages_[i];
    Stage s;
    s.name = names_[i];
    s.cycles = h.count;
    if (h.count > 0) {
      s.mean_ms = h.sum_ms / static_cast<double>(h.count);
      s.median_ms = quantile(h, 0.5);
      s.p99_ms = quantile(h, 0.99);
      s.max_ms = h.max_ms;
    }
    out.push_back(std::move(s));
  }
  return out;
}

void CycleProfile::format(char* out, std::size_t size) const {
  if (size == 0) return;
  out[0] = '\0';
  std::size_t used = 0;
  for (std::size_t i = 0; i < stages_.size() && used + 1 < size; ++i) {
    const Histogram& h = stages_[i];
    if (h.count == 0) continue;
    const int n = std::snprintf(out + used, size - used, "%s%s %.3f/%.3f", used ? ", " : "", names_[i].c_str(),
                                quantile(h, 0.5), quantile(h, 0.99));
    if (n < 0) break;
    used = std::min(size - 1, used + static_cast<std::size_t>(n));
  }
}

void HostCycleTimer::configure(const std::string& cycle, const std::vector<std::string>& before,
                               const std::vector<std::string>& planner, const std::vector<std::string>& after) {
  std::vector<std::string> names{cycle};
  names.insert(names.end(), before.begin(), before.end());
  names.insert(names.end(), planner.begin(), planner.end());
  names.insert(names.end(), after.begin(), after.end());
  profile_.configure(names);
  n_before_ = static_cast<int>(before.size());
  n_planner_ = static_cast<int>(planner.size());
  stages_.count = static_cast<int>(names.size());
  stages_.clear();
  last_log_ = std::chrono::steady_clock::now();
}

void HostCycleTimer::begin() {
  stages_.clear();
  clock_.start();
  start_ = std::chrono::steady_clock::now();
}

void HostCycleTimer::plannerDone(const StageTimes& planner) {
  for (int j = 0; j < n_planner_ && j < planner.count && 1 + n_before_ + j < StageTimes::kMaxStages; ++j)
    stages_.ms[static_cast<std::size_t>(1 + n_before_ + j)] = planner.ms[static_cast<std::size_t>(j)];
  clock_.start();
}

void HostCycleTimer::end() {
  if (stages_.count == 0) return;  // not configured
  stages_.ms[0] = std::chrono::duration<float, std::milli>(std::chrono::steady_clock::now() - start_).count();
  profile_.add(stages_);
}

bool HostCycleTimer::logDue(double period_s) {
  const auto now = std::chrono::steady_clock::now();
  if (std::chrono::duration<double>(now - last_log_).count() < period_s) return false;
  last_log_ = now;
  return true;
}

}  // namespace edwa
