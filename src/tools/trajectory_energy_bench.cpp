// trajectory_energy_bench: model 2 judged by what the planner needs (issue 17, item 3). The
// energy critic predicts the energy of whole candidate trajectories and the planner ranks them by
// it; this tool measures how well it does that against the simulator. It runs the headless mission
// (E-oracle: the planner knows the true load, so the predictor is judged, not the estimator) once
// per load case, samples every N-th planning cycle in which the planner followed a trajectory,
// and replays a set of that cycle's admissible candidates — the chosen one, the fastest, the
// slowest, the leftmost and rightmost turns and random others — in the simulator from the cycle's
// start velocity (mission/trajectory_replay.hpp: a fresh simulator with the same vehicle, load
// and noise, settled at that velocity). Beside each measured energy: the EnergyCritic's prediction
// with the `physics` predictor and with the `mlp` one (model 2). Writes <out>/trajectory_energy.json
// (every replayed candidate, and the metrics) and <out>/trajectory_energy.md.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/common/job_runner.hpp"
#include "energy_dwa_local_planner/common/json_writer.hpp"
#include "energy_dwa_local_planner/common/text_file.hpp"
#include "energy_dwa_local_planner/common/tool_main.hpp"
#include "energy_dwa_local_planner/mission/mission_runner.hpp"
#include "energy_dwa_local_planner/mission/ranking_agreement.hpp"
#include "energy_dwa_local_planner/mission/trajectory_replay.hpp"
#include "energy_dwa_local_planner/planning/dwa_planner.hpp"
#include "energy_dwa_local_planner/planning/torque_predictor_factory.hpp"
#include "energy_dwa_local_planner/sim/sgv_simulator.hpp"

namespace edwa {
namespace {

constexpr int kPredictors = 2;
const char* const kPredictorNames[kPredictors] = {"physics", "mlp"};

struct LoadCase {
  std::string name, description;
  bool scenario_loads = false;  // the scenario's own per-section loads
  std::vector<BoxLoad> loads;   // else this set on every section
};

// One replayed candidate.
struct Record {
  int cycle = 0;  // within its load case
  std::string section, kind;
  double t_s = 0, v0 = 0, w0 = 0, v_sample = 0, w_sample = 0, ramp_v_s = 0, ramp_w_s = 0, duration_s = 0;
  double mass_kg = 0, com_x_m = 0, com_y_m = 0;
  double measured_j = 0, predicted_j[kPredictors] = {0, 0};
  double v_rms = 0, w_rms = 0, start_v = 0, start_w = 0;
};

std::string serialise(const std::vector<Record>& records) {
  std::ostringstream out;
  out.precision(17);
  for (const Record& r : records)
    out << r.cycle << ' ' << r.section << ' ' << r.kind << ' ' << r.t_s << ' ' << r.v0 << ' ' << r.w0 << ' ' << r.v_sample
        << ' ' << r.w_sample << ' ' << r.ramp_v_s << ' ' << r.ramp_w_s << ' ' << r.duration_s << ' ' << r.mass_kg << ' ' << r.com_x_m << ' ' << r.com_y_m << ' '
        << r.measured_j << ' ' << r.predicted_j[0] << ' ' << r.predicted_j[1] << ' ' << r.v_rms << ' ' << r.w_rms << ' '
        << r.start_v << ' ' << r.start_w << '\n';
  return out.str();
}

std::vector<Record> deserialise(const std::string& text) {
  std::vector<Record> out;
  std::istringstream in(text);
  for (Record r; in >> r.cycle >> r.section >> r.kind >> r.t_s >> r.v0 >> r.w0 >> r.v_sample >> r.w_sample >> r.ramp_v_s >> r.ramp_w_s >> r.duration_s >>
                 r.mass_kg >> r.com_x_m >> r.com_y_m >> r.measured_j >> r.predicted_j[0] >> r.predicted_j[1] >> r.v_rms >>
                 r.w_rms >> r.start_v >> r.start_w;)
    out.push_back(r);
  return out;
}

// The cycle's candidates to replay: the chosen one, the extremes of speed and turn, then random
// admissible others, up to `count` distinct ones. Each with what it is.
std::vector<std::pair<int, std::string>> pickCandidates(const Rollouts& r, const Eigen::ArrayXf& cost, int chosen, int count,
                                                        std::mt19937_64& rng) {
  std::vector<int> admissible;
  for (int b = 0; b < r.batch; ++b)
    if (std::isfinite(cost[b])) admissible.push_back(b);
  std::vector<std::pair<int, std::string>> out;
  std::set<int> taken;
  const auto take = [&](int b, const char* kind) {
    if (b >= 0 && static_cast<int>(out.size()) < count && taken.insert(b).second) out.emplace_back(b, kind);
  };
  take(chosen, "chosen");
  if (admissible.empty()) return out;
  const auto extreme = [&](auto key) {
    return *std::max_element(admissible.begin(), admissible.end(), [&](int a, int b) { return key(a) < key(b); });
  };
  take(extreme([&](int b) { return r.v_sample[b]; }), "fastest");
  take(extreme([&](int b) { return -r.v_sample[b]; }), "slowest");
  take(extreme([&](int b) { return r.w_sample[b]; }), "left");
  take(extreme([&](int b) { return -r.w_sample[b]; }), "right");
  std::shuffle(admissible.begin(), admissible.end(), rng);
  for (int b : admissible) take(b, "random");
  return out;
}

double quantile(std::vector<double> x, double q) {
  if (x.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(x.begin(), x.end());
  return x[std::min(x.size() - 1, static_cast<std::size_t>(q * static_cast<double>(x.size())))];
}
double mean(const std::vector<double>& x) {
  if (x.empty()) return std::numeric_limits<double>::quiet_NaN();
  double s = 0;
  for (double v : x) s += v;
  return s / static_cast<double>(x.size());
}

struct Metrics {
  int candidates = 0, cycles = 0;
  double rel_median = 0, rel_p95 = 0, rel_bias_mean = 0, rel_bias_median = 0;  // (P − M) / M
  double abs_median_j = 0, abs_p95_j = 0, bias_mean_j = 0;
  double spearman_median = 0, spearman_mean = 0;  // per cycle
  PairOrder pairs_all, pairs_gap;                 // pooled over cycles; gap: |ΔM| > 2 % of the cycle's median M
  PairOrder pairs_close;                          // the close calls: 2 % < |ΔM| <= 10 % of the cycle's median M
  double perfect_share = 0;                       // cycles ranked exactly (ρ = 1)
  double diff_abs_median_j = 0, diff_abs_p95_j = 0;  // |(Pi − Pj) − (Mi − Mj)| over the pairs
  double diff_rel_median = 0;                         // that over |Mi − Mj|, pairs beyond the gap
  double measured_diff_median_j = 0;                  // |Mi − Mj|: the scale of the differences
};
constexpr double kGapShare = 0.02, kCloseShare = 0.10;

Metrics metricsOf(const std::vector<const Record*>& rs, int predictor) {
  Metrics m;
  m.candidates = static_cast<int>(rs.size());
  std::vector<double> rel, rel_abs, abs_err, signed_err, rho, diff_err, diff_rel, mdiff;
  std::map<int, std::vector<const Record*>> by_cycle;
  for (const Record* r : rs) {
    const double e = r->predicted_j[predictor] - r->measured_j;
    rel.push_back(e / r->measured_j), rel_abs.push_back(std::abs(e / r->measured_j));
    abs_err.push_back(std::abs(e)), signed_err.push_back(e);
    by_cycle[r->cycle].push_back(r);
  }
  for (const auto& [cycle, c] : by_cycle) {
    if (c.size() < 2) continue;
    ++m.cycles;
    std::vector<double> p, meas;
    for (const Record* r : c) p.push_back(r->predicted_j[predictor]), meas.push_back(r->measured_j);
    const double s = spearmanCorrelation(p, meas);
    if (std::isfinite(s)) rho.push_back(s);
    const double gap = kGapShare * quantile(meas, 0.5);
    const PairOrder all = pairOrderAgreement(p, meas, 0.0), big = pairOrderAgreement(p, meas, gap);
    m.pairs_all.pairs += all.pairs, m.pairs_all.right += all.right;
    m.pairs_gap.pairs += big.pairs, m.pairs_gap.right += big.right;
    const PairOrder wide = pairOrderAgreement(p, meas, kCloseShare * quantile(meas, 0.5));
    m.pairs_close.pairs += big.pairs - wide.pairs, m.pairs_close.right += big.right - wide.right;
    m.perfect_share += s >= 1.0 - 1e-12;
    for (std::size_t i = 0; i < c.size(); ++i)
      for (std::size_t j = i + 1; j < c.size(); ++j) {
        const double dm = meas[i] - meas[j], d = (p[i] - p[j]) - dm;
        diff_err.push_back(std::abs(d));
        mdiff.push_back(std::abs(dm));
        if (std::abs(dm) > gap) diff_rel.push_back(std::abs(d) / std::abs(dm));
      }
  }
  m.rel_median = quantile(rel_abs, 0.5), m.rel_p95 = quantile(rel_abs, 0.95);
  m.rel_bias_mean = mean(rel), m.rel_bias_median = quantile(rel, 0.5);
  m.abs_median_j = quantile(abs_err, 0.5), m.abs_p95_j = quantile(abs_err, 0.95), m.bias_mean_j = mean(signed_err);
  m.spearman_median = quantile(rho, 0.5), m.spearman_mean = mean(rho);
  if (m.cycles > 0) m.perfect_share /= m.cycles;
  m.diff_abs_median_j = quantile(diff_err, 0.5), m.diff_abs_p95_j = quantile(diff_err, 0.95);
  m.diff_rel_median = quantile(diff_rel, 0.5);
  m.measured_diff_median_j = quantile(mdiff, 0.5);
  return m;
}

void writeMetrics(JsonWriter& js, const Metrics& m) {
  js.beginObject()
      .field("candidates", m.candidates)
      .field("cycles", m.cycles)
      .field("rel_error_median", m.rel_median)
      .field("rel_error_p95", m.rel_p95)
      .field("rel_bias_mean", m.rel_bias_mean)
      .field("rel_bias_median", m.rel_bias_median)
      .field("abs_error_median_j", m.abs_median_j)
      .field("abs_error_p95_j", m.abs_p95_j)
      .field("bias_mean_j", m.bias_mean_j)
      .field("spearman_median", m.spearman_median)
      .field("spearman_mean", m.spearman_mean)
      .field("pairs", m.pairs_all.pairs)
      .field("pair_order_share", m.pairs_all.share())
      .field("pairs_beyond_gap", m.pairs_gap.pairs)
      .field("pair_order_share_beyond_gap", m.pairs_gap.share())
      .field("close_pairs", m.pairs_close.pairs)
      .field("pair_order_share_close", m.pairs_close.share())
      .field("cycles_ranked_exactly_share", m.perfect_share)
      .field("diff_error_median_j", m.diff_abs_median_j)
      .field("diff_error_p95_j", m.diff_abs_p95_j)
      .field("diff_rel_error_median_beyond_gap", m.diff_rel_median)
      .field("measured_diff_median_j", m.measured_diff_median_j)
      .endObject();
}

std::string gitCommit() {
  const std::string cmd = std::string("git -C '") + EDWA_SOURCE_DIR + "' rev-parse HEAD 2>/dev/null";
  std::string out;
  if (FILE* p = popen(cmd.c_str(), "r")) {
    char buf[128];
    while (std::fgets(buf, sizeof buf, p)) out += buf;
    pclose(p);
  }
  while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
  if (out.empty()) return "unknown";
  const std::string dirty_cmd = std::string("git -C '") + EDWA_SOURCE_DIR + "' status --porcelain --untracked-files=no 2>/dev/null";
  if (FILE* p = popen(dirty_cmd.c_str(), "r")) {
    char buf[8];
    if (std::fgets(buf, sizeof buf, p)) out += "-dirty";
    pclose(p);
  }
  return out;
}

void usage() {
  std::cout << "usage: trajectory_energy_bench [--world warehouse] [--every N] [--candidates K] [--loads LIST]\n"
               "                              [--seed S] [--settle S] [--out-dir DIR] [-j N]\n"
               "  --every       replay every N-th planning cycle that followed a trajectory (default 40)\n"
               "  --candidates  candidates replayed per cycle (default 8: chosen, fastest, slowest, leftmost, rightmost,\n"
               "                random admissible others)\n"
               "  --loads       comma list of unloaded, centred-60, offcentre-80, scenario (default: all four)\n"
               "  --seed        the missions' noise seed and the base of the replays' and the picks' (default 1)\n"
               "  --settle      s the start velocity is held before a replayed candidate (default 1.0)\n"
               "  --out-dir     where trajectory_energy.{json,md} go (default: the package's report/)\n"
               "  -j, --jobs    load cases at once, each a child process (default 1; the same report whatever N)\n";
}

int run(int argc, char** argv) {
  std::string world = "warehouse", out_dir = std::string(EDWA_SOURCE_DIR) + "/report", list = "unloaded,centred-60,offcentre-80,scenario";
  int every = 40, count = 8, jobs = 1;
  double settle = 1.0;
  std::uint64_t seed = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto next = [&]() -> std::string {
      if (i + 1 >= argc) throw InvalidInput(a, "missing", "a value");
      return argv[++i];
    };
    if (a == "--world") world = next();
    else if (a == "--every") every = std::atoi(next().c_str());
    else if (a == "--candidates") count = std::atoi(next().c_str());
    else if (a == "--loads") list = next();
    else if (a == "--seed") seed = std::strtoull(next().c_str(), nullptr, 10);
    else if (a == "--settle") settle = std::atof(next().c_str());
    else if (a == "--out-dir") out_dir = next();
    else if (a == "-j" || a == "--jobs") jobs = std::atoi(next().c_str());
    else if (a == "-h" || a == "--help") return usage(), 0;
    else throw InvalidInput("argument", "'" + a + "'", "one of the options of --help");
  }
  if (every < 1) throw InvalidInput("--every", std::to_string(every), ">= 1");
  if (count < 2) throw InvalidInput("--candidates", std::to_string(count), ">= 2 (a ranking needs two)");
  if (jobs < 1) throw InvalidInput("-j", std::to_string(jobs), ">= 1");
  if (!(settle >= 0.0 && settle <= 10.0)) throw InvalidInput("--settle", formatNumber(settle), "0 to 10 s");

  const SgvConfig sgv = loadSgvConfig(defaultSgvConfigPath());
  const SimParams sim = loadSimParams(defaultSimConfigPath());
  const PlannerParams planner = loadPlannerParams(defaultPlannerConfigPath());
  const Scenario sc = loadScenario(scenarioPath(world), sgv);
  const VehicleSpec& vehicle = sgv.vehicle(sc.vehicle);
  const MissionOptions options;
  const auto box = [](double mass, double x, double y) { return BoxLoad{mass, 0.4, 0.3, 0.25, x, y, 0.125}; };
  const std::vector<LoadCase> all_cases = {
      {"unloaded", "no load on any section", false, {}},
      {"centred-60", "60 kg box (0.40 x 0.30 x 0.25 m) at the centre of P on every section", false, {box(60, 0, 0)}},
      {"offcentre-80", "80 kg box at (0.35, 0.20) m, front left, on every section", false, {box(80, 0.35, 0.20)}},
      {"scenario", "the world's own loads, one off-centre box of 33-83 kg per section", true, {}}};
  std::vector<LoadCase> cases;
  {
    std::stringstream ss(list);
    for (std::string name; std::getline(ss, name, ',');) {
      const auto it = std::find_if(all_cases.begin(), all_cases.end(), [&](const LoadCase& c) { return c.name == name; });
      if (it == all_cases.end()) throw InvalidInput("--loads", "'" + name + "'", "unloaded, centred-60, offcentre-80 or scenario");
      cases.push_back(*it);
    }
  }
  const double delta = planner.energy_scale > 0 ? planner.energy_scale : 1.0;
  const MissionVariant variant{"E-oracle", delta, EnergyPredictor::kPhysics, LoadKnowledge::kOracle};
  SimParams replay_sim = sim;
  replay_sim.sensors.noise = options.noise;  // the mission's sensor noise

  const Job job = [&](std::size_t k, const JobContext& ctx) -> std::vector<std::string> {
    const LoadCase& lc = cases[k];
    Scenario s = sc;
    if (!lc.scenario_loads)
      for (Section& sec : s.sections) sec.loads = lc.loads;
    struct Cycle {
      Rollouts rollouts;
      Eigen::ArrayXf cost;  // the planner's per candidate (+inf: rejected)
      int chosen;
      std::vector<BoxLoad> loads;
      InertialParams inertial;
      std::string section;
      double t_s;
    };
    std::vector<Cycle> cycles;
    int following = 0;
    MissionOptions mo = options;
    mo.cycle_observer = [&](const CycleView& view) {
      if (view.result.status != PlannerStatus::kFollowing || view.result.chosen < 0) return;
      if (following++ % every != every / 2) return;
      cycles.push_back({view.planner.rollouts(), view.planner.costs(), view.result.chosen, view.sim.loads(), view.sim.loadedVehicle().inertial,
                        view.section.name, view.section_time_s});
    };
    const MissionRunner runner(sgv, sim, planner, s, mo);
    const MissionResult m = runner.run(variant, seed);
    char line[256];
    std::snprintf(line, sizeof line, "%s: mission %.0f J, %d failed section(s), %zu cycles sampled of %d followed",
                  lc.name.c_str(), m.totalEnergyJ(), m.failedSections(), cycles.size(), following);
    ctx.progress(line);
    PlannerParams pp = planner;
    pp.controller_frequency = options.controller_frequency_hz;
    CandidateEnergy predictors[kPredictors] = {
        {pp, sgv, vehicle, std::make_unique<PhysicsTorquePredictor>(vehicle, sgv.resistance)},
        {pp, sgv, vehicle, [&] {
           PlannerParams q = pp;
           q.energy_predictor = EnergyPredictor::kMlp;
           return makeTorquePredictor(q, vehicle, sgv);
         }()}};
    const TrajectoryReplay replay(sgv, replay_sim, vehicle);
    std::mt19937_64 rng(seed * 1000003 + k);
    std::vector<Record> records;
    for (std::size_t c = 0; c < cycles.size(); ++c) {
      const Cycle& cy = cycles[c];
      Eigen::ArrayXf predicted[kPredictors];
      for (int p = 0; p < kPredictors; ++p) {
        predictors[p].setLoad(cy.inertial);
        predicted[p] = predictors[p].energiesJ(cy.rollouts);
      }
      for (const auto& [b, kind] : pickCandidates(cy.rollouts, cy.cost, cy.chosen, count, rng)) {
        const VelocityProfile profile = VelocityProfile::fromRollout(cy.rollouts, b);
        ReplayOptions ro;
        ro.settle_hold_s = settle;
        ro.seed = seed * 7919 + records.size() + 100000 * k;
        const ReplayResult res = replay.replay(cy.loads, profile, ro);
        Record r;
        r.cycle = static_cast<int>(c), r.section = cy.section, r.kind = kind, r.t_s = cy.t_s;
        r.v0 = cy.rollouts.v0, r.w0 = cy.rollouts.w0, r.v_sample = cy.rollouts.v_sample[b], r.w_sample = cy.rollouts.w_sample[b];
        r.ramp_v_s = profile.ramp_v_s, r.ramp_w_s = profile.ramp_w_s, r.duration_s = res.duration_s;
        r.mass_kg = cy.inertial.mass_kg, r.com_x_m = cy.inertial.com_x_m, r.com_y_m = cy.inertial.com_y_m;
        r.measured_j = res.energy_j;
        for (int p = 0; p < kPredictors; ++p) r.predicted_j[p] = predicted[p][b];
        r.v_rms = res.v_rms_error_mps, r.w_rms = res.w_rms_error_rps;
        r.start_v = res.start_velocity.v_mps, r.start_w = res.start_velocity.omega_rps;
        records.push_back(r);
      }
      if ((c + 1) % 20 == 0 || c + 1 == cycles.size()) {
        std::snprintf(line, sizeof line, "%s: replayed %zu/%zu cycles (%zu candidates)", lc.name.c_str(), c + 1, cycles.size(),
                      records.size());
        ctx.progress(line);
      }
    }
    std::snprintf(line, sizeof line, "%.1f", m.totalEnergyJ());
    return {serialise(records), line, std::to_string(m.failedSections())};
  };

  const std::string machine = machineDescription();
  const auto start = std::chrono::steady_clock::now();
  std::vector<std::vector<Record>> per_case(cases.size());
  std::vector<std::string> mission_energy(cases.size()), mission_failed(cases.size());
  int failed = 0;
  JobRunnerOptions jo;
  jo.jobs = jobs;
  jo.label = [&](std::size_t k) { return "[" + cases[k].name + "] "; };
  runJobs(cases.size(), job, [&](std::size_t k, JobOutcome& r) {
    if (!r.ok) {
      ++failed;
      std::printf("%s: FAILED, not in the report: %s\n", cases[k].name.c_str(), r.error.c_str());
      return;
    }
    per_case[k] = deserialise(r.parts.at(0));
    mission_energy[k] = r.parts.at(1), mission_failed[k] = r.parts.at(2);
  }, jo);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  // Metrics per load case and over all of them.
  std::vector<std::pair<std::string, std::vector<const Record*>>> groups;
  for (std::size_t k = 0; k < cases.size(); ++k) {
    std::vector<const Record*> g;
    for (const Record& r : per_case[k]) g.push_back(&r);
    groups.emplace_back(cases[k].name, g);
  }
  // Cycle ids are per case: make them unique over all cases for the pooled group.
  std::vector<Record> pooled;
  for (std::size_t k = 0; k < cases.size(); ++k)
    for (Record r : per_case[k]) {
      r.cycle += static_cast<int>(100000 * k);
      pooled.push_back(r);
    }
  std::vector<const Record*> pooled_ptr;
  for (const Record& r : pooled) pooled_ptr.push_back(&r);
  groups.emplace_back("all", pooled_ptr);

  const std::string commit = gitCommit();
  char buf[512];
  JsonWriter js;
  js.beginObject()
      .field("tool", "trajectory_energy_bench")
      .field("world", sc.name)
      .field("commit", commit)
      .field("machine", machine)
      .field("wall_s", wall)
      .field("jobs", jobs)
      .field("seed", static_cast<std::uint64_t>(seed))
      .field("mission_variant", variant.name)
      .field("energy_scale", delta)
      .field("every", every)
      .field("candidates_per_cycle", count)
      .field("settle_hold_s", settle)
      .field("noise", toString(options.noise))
      .field("controller", replay_sim.control.type)
      .field("power_model", toString(sgv.power_model))
      .field("pair_gap_share", kGapShare)
      .key("load_cases")
      .beginArray();
  for (std::size_t k = 0; k < cases.size(); ++k)
    js.beginObject()
        .field("name", cases[k].name)
        .field("description", cases[k].description)
        .field("mission_energy_j", mission_energy[k].empty() ? std::numeric_limits<double>::quiet_NaN() : std::atof(mission_energy[k].c_str()))
        .field("mission_failed_sections", mission_failed[k].empty() ? -1 : std::atoi(mission_failed[k].c_str()))
        .field("replayed", static_cast<int>(per_case[k].size()))
        .endObject();
  js.endArray().key("metrics").beginObject();
  std::vector<std::array<Metrics, kPredictors>> table;
  for (const auto& [name, g] : groups) {
    js.key(name).beginObject();
    std::array<Metrics, kPredictors> row;
    for (int p = 0; p < kPredictors; ++p) {
      row[p] = metricsOf(g, p);
      js.key(kPredictorNames[p]);
      writeMetrics(js, row[p]);
    }
    table.push_back(row);
    js.endObject();
  }
  // Every replayed candidate, one row per line (the columns named once).
  js.endObject().key("record_columns").beginArray();
  for (const char* c : {"load_case", "cycle", "section", "kind", "t_s", "v0_mps", "w0_rps", "v_sample_mps", "w_sample_rps",
                        "ramp_v_s", "ramp_w_s", "duration_s", "mass_kg", "com_x_m", "com_y_m", "measured_j", "physics_j", "mlp_j",
                        "v_rms_error_mps", "w_rms_error_rps", "start_v_mps", "start_w_rps"})
    js.value(c);
  js.endArray().key("records").beginArray();
  for (std::size_t k = 0; k < cases.size(); ++k)
    for (const Record& r : per_case[k]) {
      std::snprintf(buf, sizeof buf,
                    "[%s, %d, %s, \"%s\", %.2f, %.4g, %.4g, %.4g, %.4g, %.4g, %.4g, %.3f, %.4g, %.4g, %.4g, %.6g, %.6g, %.6g, "
                    "%.3g, %.3g, %.4g, %.4g]",
                    jsonEscape(cases[k].name).c_str(), r.cycle, jsonEscape(r.section).c_str(), r.kind.c_str(), r.t_s, r.v0,
                    r.w0, r.v_sample, r.w_sample, r.ramp_v_s, r.ramp_w_s, r.duration_s, r.mass_kg, r.com_x_m, r.com_y_m, r.measured_j,
                    r.predicted_j[0], r.predicted_j[1], r.v_rms, r.w_rms, r.start_v, r.start_w);
      js.raw(buf);
    }
  js.endArray().endObject();

  std::ostringstream md;
  md << "# Trajectory energy: the energy critic's predictors against the simulator\n\n"
     << "Generated by `trajectory_energy_bench` (`make bench`, or `.build/ws/devel/lib/energy_dwa_local_planner/"
        "trajectory_energy_bench`), commit `"
     << commit << "`, " << machine << ", " << static_cast<int>(std::round(wall)) << " s wall (-j " << jobs << ").\n\n"
     << "What the planner needs from its energy model is the energy of whole candidate trajectories, and above all "
        "their order within a planning cycle. Here the " << sc.name << " mission runs headless (variant "
     << variant.name << ", δ = " << delta << ", sensor noise type " << toString(options.noise) << ", seed " << seed
     << ") once per load case; every " << every
     << "-th planning cycle that followed a trajectory is sampled, and up to " << count
     << " of its admissible candidates (the chosen one, the fastest, the slowest, the leftmost and rightmost turn, random "
        "others) are replayed in the simulator. The replay: a fresh simulator with the same vehicle, load set, controller ("
     << replay_sim.control.type
     << ") and noise, on flat open ground (the simulator cannot be copied mid-mission), brought from rest to the cycle's "
        "start velocity (v0, ω0) and held there "
     << settle
     << " s; then the candidate's v/ω profile (each ramp from (v0, ω0) to its sample, then held) is the controller's "
        "reference up to the candidate's end_step, and the battery energy metered over that window (both motors, idle "
        "included) is the measurement. Beside it, the EnergyCritic's E for that candidate (its 7-point quadrature, power "
        "model `"
     << toString(sgv.power_model)
     << "`) with the `physics` predictor (inverse dynamics with the true load) and with `mlp` (model 2, "
        "models/model2_extended.json, the true load as its input).\n\n";
  md << "Load cases:\n\n| case | loads | mission energy [J] | replayed candidates |\n|---|---|---:|---:|\n";
  for (std::size_t k = 0; k < cases.size(); ++k)
    md << "| " << cases[k].name << " | " << cases[k].description << " | " << mission_energy[k] << " | " << per_case[k].size()
       << " |\n";
  md << "\n## Energy error per candidate\n\nRelative error (P − M) / M of the predicted P against the measured M: median "
        "and 95th percentile of its size, and its mean (bias; > 0: over-predicts). Absolute error |P − M| in J.\n\n"
     << "| load case | predictor | candidates | rel. median | rel. p95 | bias (mean) | abs. median [J] | abs. p95 [J] |\n"
     << "|---|---|---:|---:|---:|---:|---:|---:|\n";
  for (std::size_t g = 0; g < groups.size(); ++g)
    for (int p = 0; p < kPredictors; ++p) {
      const Metrics& m = table[g][p];
      std::snprintf(buf, sizeof buf, "| %s | %s | %d | %.1f %% | %.1f %% | %+.1f %% | %.2f | %.2f |\n", groups[g].first.c_str(),
                    kPredictorNames[p], m.candidates, 100 * m.rel_median, 100 * m.rel_p95, 100 * m.rel_bias_mean,
                    m.abs_median_j, m.abs_p95_j);
      md << buf;
    }
  md << "\n## Ranking within a cycle\n\nPer sampled cycle, over its replayed candidates: Spearman's ρ of predicted against "
        "measured energy (median and mean over the cycles, and the share of cycles ranked exactly, ρ = 1); the share of "
        "candidate pairs the predictor orders as the simulator does, pooled over the cycles: all pairs, those whose "
        "measured energies differ by more than "
     << 100 * kGapShare << " % of the cycle's median, and the close calls among them, at most " << 100 * kCloseShare
     << " % apart (pairs counted in brackets).\n\n"
     << "| load case | predictor | cycles | ρ median | ρ mean | ranked exactly | pairs right | beyond " << 100 * kGapShare
     << " % | close calls (" << 100 * kGapShare << "–" << 100 * kCloseShare << " %) |\n"
     << "|---|---|---:|---:|---:|---:|---:|---:|---:|\n";
  for (std::size_t g = 0; g < groups.size(); ++g)
    for (int p = 0; p < kPredictors; ++p) {
      const Metrics& m = table[g][p];
      std::snprintf(buf, sizeof buf, "| %s | %s | %d | %.3f | %.3f | %.0f %% | %.1f %% (%d) | %.1f %% (%d) | %.1f %% (%d) |\n",
                    groups[g].first.c_str(), kPredictorNames[p], m.cycles, m.spearman_median, m.spearman_mean,
                    100 * m.perfect_share, 100 * m.pairs_all.share(), m.pairs_all.pairs, 100 * m.pairs_gap.share(),
                    m.pairs_gap.pairs, 100 * m.pairs_close.share(), m.pairs_close.pairs);
      md << buf;
    }
  md << "\n## Energy differences between candidates\n\nWhat δ weighs against the other critics is the difference "
        "between two candidates' energies: the error |(Pi − Pj) − (Mi − Mj)| over every pair of a cycle (median, p95), "
        "its median relative to |Mi − Mj| for the pairs beyond the "
     << 100 * kGapShare << " % gap, and the median measured |Mi − Mj| for scale.\n\n"
     << "| load case | predictor | ΔE error median [J] | ΔE error p95 [J] | ΔE rel. error (median) | measured ΔE median [J] |\n"
     << "|---|---|---:|---:|---:|---:|\n";
  for (std::size_t g = 0; g < groups.size(); ++g)
    for (int p = 0; p < kPredictors; ++p) {
      const Metrics& m = table[g][p];
      std::snprintf(buf, sizeof buf, "| %s | %s | %.2f | %.2f | %.0f %% | %.2f |\n", groups[g].first.c_str(),
                    kPredictorNames[p], m.diff_abs_median_j, m.diff_abs_p95_j, 100 * m.diff_rel_median,
                    m.measured_diff_median_j);
      md << buf;
    }
  // Where the errors are: by the kind of candidate, over every load case.
  md << "\n## Energy error by kind of candidate (all load cases)\n\nThe replay's tracking error is the RMS of the ground "
        "truth against the profile over the window (the controller lags a sharp change of ω).\n\n"
     << "| kind | candidates | physics rel. median | physics rel. p95 | physics bias | mlp rel. median | mlp rel. p95 | mlp bias | "
        "tracking v RMS [m/s] | tracking ω RMS [rad/s] |\n|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const char* kind : {"chosen", "fastest", "slowest", "left", "right", "random"}) {
    std::vector<const Record*> g;
    std::vector<double> tv, tw;
    for (const Record& r : pooled)
      if (r.kind == kind) g.push_back(&r), tv.push_back(r.v_rms), tw.push_back(r.w_rms);
    if (g.empty()) continue;
    const Metrics a = metricsOf(g, 0), b = metricsOf(g, 1);
    std::snprintf(buf, sizeof buf, "| %s | %zu | %.1f %% | %.1f %% | %+.1f %% | %.1f %% | %.1f %% | %+.1f %% | %.3f | %.3f |\n", kind,
                  g.size(), 100 * a.rel_median, 100 * a.rel_p95, 100 * a.rel_bias_mean, 100 * b.rel_median, 100 * b.rel_p95,
                  100 * b.rel_bias_mean, quantile(tv, 0.5), quantile(tw, 0.5));
    md << buf;
  }
  md << "\nEvery replayed candidate (start velocity, sample, window, load, measured and predicted energies, the replay's "
        "tracking error) is in trajectory_energy.json under `records`.\n";
  writeTextFile(out_dir + "/trajectory_energy.json", js.text(), "--out-dir");
  writeTextFile(out_dir + "/trajectory_energy.md", md.str(), "--out-dir");
  for (std::size_t g = 0; g < groups.size(); ++g)
    for (int p = 0; p < kPredictors; ++p) {
      const Metrics& m = table[g][p];
      std::printf("%-13s %-8s %4d cand: rel err median %5.1f %% p95 %5.1f %% bias %+5.1f %%; Spearman median %.3f mean %.3f; "
                  "pairs right %.1f %% (beyond gap %.1f %%, close calls %.1f %%)\n",
                  groups[g].first.c_str(), kPredictorNames[p], m.candidates, 100 * m.rel_median, 100 * m.rel_p95,
                  100 * m.rel_bias_mean, m.spearman_median, m.spearman_mean, 100 * m.pairs_all.share(),
                  100 * m.pairs_gap.share(), 100 * m.pairs_close.share());
    }
  std::printf("wrote %s/trajectory_energy.{json,md} (%.0f s wall)\n", out_dir.c_str(), wall);
  return failed > 0 ? 1 : 0;
}

}  // namespace
}  // namespace edwa

int main(int argc, char** argv) { return edwa::runTool("trajectory_energy_bench", edwa::run, argc, argv); }
