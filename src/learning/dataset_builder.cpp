#include "energy_dwa_local_planner/learning/dataset_builder.hpp"

#include <cmath>
#include <random>

#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/learning/feature_catalog.hpp"

namespace edwa {
namespace {

// Standard deviation of the first `ticks − 1` entries (the samples) of each episode's column.
double datasetStd(const std::vector<EpisodeTrace>& episodes, std::vector<double> EpisodeTrace::*column) {
  double sum = 0.0, sum2 = 0.0;
  std::size_t n = 0;
  for (const EpisodeTrace& e : episodes) {
    const std::vector<double>& c = e.*column;
    for (std::size_t k = 0; k + 1 < c.size(); ++k) sum += c[k], sum2 += c[k] * c[k], ++n;
  }
  if (n < 2) return 0.0;
  const double mean = sum / n;
  return std::sqrt(std::max(0.0, sum2 / n - mean * mean));
}

std::uint64_t splitmix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

DatasetColumn makeColumn(const std::string& name, const std::string& description, std::size_t reserve) {
  const std::string base = name.size() > 5 && name.substr(name.size() - 5) == "_true" ? name.substr(0, name.size() - 5) : name;
  const FeatureInfo* f = findFeature(base);
  DatasetColumn c{name, name == "t" ? "s" : (f ? f->unit : ""), description, {}};
  c.values.reserve(reserve);
  return c;
}

}  // namespace

const DatasetColumn* Dataset::find(const std::string& name) const {
  for (const DatasetColumn& c : columns)
    if (c.name == name) return &c;
  return nullptr;
}

const DatasetColumn& Dataset::column(const std::string& name) const {
  const DatasetColumn* c = find(name);
  if (!c) throw InvalidInput("dataset column", "'" + name + "'", "one of the dataset's columns");
  return *c;
}

Dataset buildDataset(const std::vector<EpisodeTrace>& episodes, NoiseType noise, std::uint64_t seed,
                     const IntervalDerivative& derivative, NoiseLevels* levels_out) {
  NoiseLevels lv;
  lv.type = noise;
  lv.fractions = noiseFractions(noise);
  lv.v_std = datasetStd(episodes, &EpisodeTrace::v_mps);
  lv.omega_std = datasetStd(episodes, &EpisodeTrace::omega_rps);
  lv.tau_r_std = datasetStd(episodes, &EpisodeTrace::tau_r_nm);
  lv.tau_l_std = datasetStd(episodes, &EpisodeTrace::tau_l_nm);
  lv.v_sigma = lv.fractions.velocity * lv.v_std;
  lv.omega_sigma = lv.fractions.velocity * lv.omega_std;
  lv.tau_r_sigma = lv.fractions.torque * lv.tau_r_std;
  lv.tau_l_sigma = lv.fractions.torque * lv.tau_l_std;
  if (levels_out) *levels_out = lv;

  std::size_t total = 0;
  for (const EpisodeTrace& e : episodes) total += e.ticks() > 0 ? e.ticks() - 1 : 0;
  Dataset d;
  d.episode.reserve(total);
  const char* noisy_note = "measured: clean signal plus the noise of the sidecar's noise section";
  d.columns = {makeColumn("t", "time since the episode's first sample", total),
               makeColumn("v", noisy_note, total),
               makeColumn("omega", noisy_note, total),
               makeColumn("v_dot", "derived from the noisy v by the sidecar's derivative filter", total),
               makeColumn("omega_dot", "derived from the noisy omega by the sidecar's derivative filter", total),
               makeColumn("tau_r", noisy_note, total),
               makeColumn("tau_l", noisy_note, total),
               makeColumn("r_x", "ground truth of the episode's load set (eqs 1-2)", total),
               makeColumn("r_y", "ground truth of the episode's load set (eqs 1-2)", total),
               makeColumn("m", "ground truth of the episode's load set (eq. 1)", total),
               makeColumn("i_z", "ground truth about CoM_g (eqs 3-5)", total),
               makeColumn("v_true", "clean v", total),
               makeColumn("omega_true", "clean omega", total),
               makeColumn("v_dot_true", "the derivative filter on the clean v", total),
               makeColumn("omega_dot_true", "the derivative filter on the clean omega", total),
               makeColumn("tau_r_true", "clean tau_r", total),
               makeColumn("tau_l_true", "clean tau_l", total)};
  std::vector<float>* col[17];
  for (int i = 0; i < 17; ++i) col[i] = &d.columns[static_cast<std::size_t>(i)].values;

  std::mt19937_64 rng(splitmix(seed ^ splitmix(0x6e6f697365ULL + static_cast<std::uint64_t>(noise))));
  std::normal_distribution<double> unit(0.0, 1.0);
  std::vector<double> v, w, dv, dw, dv_true, dw_true;
  for (const EpisodeTrace& e : episodes) {
    const std::size_t ticks = e.ticks();
    if (ticks < 2) continue;
    const std::size_t n = ticks - 1;
    v.resize(ticks), w.resize(ticks), dv.resize(n), dw.resize(n), dv_true.resize(n), dw_true.resize(n);
    for (std::size_t k = 0; k < ticks; ++k) {
      v[k] = e.v_mps[k] + (lv.v_sigma > 0 ? lv.v_sigma * unit(rng) : 0.0);
      w[k] = e.omega_rps[k] + (lv.omega_sigma > 0 ? lv.omega_sigma * unit(rng) : 0.0);
    }
    derivative.apply(v.data(), ticks, dv.data());
    derivative.apply(w.data(), ticks, dw.data());
    derivative.apply(e.v_mps.data(), ticks, dv_true.data());
    derivative.apply(e.omega_rps.data(), ticks, dw_true.data());
    const InertialParams& p = e.load.loaded.inertial;
    for (std::size_t k = 0; k < n; ++k) {
      const double tr = e.tau_r_nm[k] + (lv.tau_r_sigma > 0 ? lv.tau_r_sigma * unit(rng) : 0.0);
      const double tl = e.tau_l_nm[k] + (lv.tau_l_sigma > 0 ? lv.tau_l_sigma * unit(rng) : 0.0);
      const double row[17] = {e.t_s[k], v[k], w[k], dv[k], dw[k], tr, tl, p.com_x_m, p.com_y_m, p.mass_kg,
                              p.inertia_com_kgm2, e.v_mps[k], e.omega_rps[k], dv_true[k], dw_true[k],
                              e.tau_r_nm[k], e.tau_l_nm[k]};
      for (int i = 0; i < 17; ++i) col[i]->push_back(static_cast<float>(row[i]));
      d.episode.push_back(e.id);
    }
  }
  return d;
}

}  // namespace edwa
