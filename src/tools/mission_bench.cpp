// mission_bench: the warehouse mission (Table 2) or the lab experiment (Table 3) headless on the
// simulator, for the general DWA and the energy-aware variants (issue 7). Writes
// <out>/mission[_lab].json (per variant and repetition, per section) and <out>/mission[_lab]_trace.csv
// (the first repetition of every variant at 10 Hz, for the figures); scripts/mission_report.py
// turns them into the tables and the PNG figures.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/common/job_runner.hpp"
#include "energy_dwa_local_planner/common/tool_main.hpp"
#include "energy_dwa_local_planner/mission/mission_report.hpp"
#include "energy_dwa_local_planner/mission/mission_runner.hpp"

namespace edwa {
namespace {

void usage() {
  std::cout << "usage: mission_bench [--world warehouse|lab|PATH] [--repeat N] [--variants LIST] [--energy-scale D]\n"
               "                     [--param NAME=VALUE ...] [--out-dir DIR] [--seed S] [-j N]\n"
               "  --world         scenario: warehouse (Table 2, sections a-f), lab (Table 3, attempts 1-6, each a loop\n"
               "                  station -> waypoint 1 -> waypoint 2 -> station with its own load set) or a scenario.yaml\n"
               "                  (default warehouse)\n"
               "  --repeat        repetitions of each variant, noise seeds S, S+1, ..., S+N-1 (default 1); every variant\n"
               "                  gets the same seeds, so the report pairs them\n"
               "  --variants      comma list of E0, E, E-nominal, E-oracle, E-mlp, E-mlp-nominal, E-mlp-oracle\n"
               "                  (default: all; the mlp ones use model 2, the others the inverse dynamics)\n"
               "  --energy-scale  delta of the energy-aware variants (default: config/planner.yaml's, else 1)\n"
               "  --param         NAME=VALUE: a planner parameter of config/planner.yaml set for every variant, e.g.\n"
               "                  --param path_distance_bias=16 (may repeat; checked as the file is; not energy_scale,\n"
               "                  energy_predictor or controller_frequency, which the variants and the mission set)\n"
               "  --out-dir       where the JSON and trace go (default: the package's report/)\n"
               "  --seed          the first noise seed S (default 1)\n"
               "  -j, --jobs      runs at once, each a child process (default: the hardware threads, here " +
                   std::to_string(defaultJobCount()) + "); the\n"
               "                  JSON and the trace are the same whatever N (the runs' wall times apart); progress\n"
               "                  lines are prefixed [variant rep k] when N > 1\n"
               "A failed section is reported with its reason and the run goes on. Then:\n"
               "  scripts/mission_report.py --stem DIR/mission (warehouse) or --stem DIR/mission_lab (lab)\n";
}

int run(int argc, char** argv) {
  std::string world = "warehouse", out_dir = std::string(EDWA_SOURCE_DIR) + "/report", list;
  int repeat = 1, jobs = defaultJobCount();
  double delta = -1.0;
  std::uint64_t seed = 1;
  std::vector<std::string> params;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto next = [&]() -> std::string {
      if (i + 1 >= argc) throw InvalidInput(a, "missing", "a value");
      return argv[++i];
    };
    if (a == "--world") world = next();
    else if (a == "--repeat") repeat = std::atoi(next().c_str());
    else if (a == "--variants") list = next();
    else if (a == "--energy-scale") delta = std::atof(next().c_str());
    else if (a == "--param") params.push_back(next());
    else if (a == "--out-dir") out_dir = next();
    else if (a == "--seed") seed = std::strtoull(next().c_str(), nullptr, 10);
    else if (a == "-j" || a == "--jobs") jobs = std::atoi(next().c_str());
    else if (a == "-h" || a == "--help") return usage(), 0;
    else throw InvalidInput("argument", "'" + a + "'", "one of the options of --help");
  }
  if (repeat < 1) throw InvalidInput("--repeat", std::to_string(repeat), ">= 1");
  if (jobs < 1) throw InvalidInput("-j", std::to_string(jobs), ">= 1");
  const SgvConfig sgv = loadSgvConfig(defaultSgvConfigPath());
  const SimParams sim = loadSimParams(defaultSimConfigPath());
  for (const std::string& a : params)
    for (const char* set_elsewhere : {"energy_scale", "energy_predictor", "controller_frequency"})
      if (a.rfind(std::string(set_elsewhere) + "=", 0) == 0)
        throw InvalidInput("--param", "'" + a + "'",
                           std::string("a parameter other than ") + set_elsewhere +
                               " (--energy-scale sets energy_scale, the variant the predictor, the mission 20 Hz)");
  const PlannerParams planner = overridePlannerParams(loadPlannerParams(defaultPlannerConfigPath()), params, "--param");
  const Scenario sc = loadScenario(scenarioPath(world), sgv);
  if (delta < 0) delta = planner.energy_scale > 0 ? planner.energy_scale : 1.0;
  requireFinite(delta, "--energy-scale");

  std::vector<MissionVariant> all = {
      {"E0", 0.0, EnergyPredictor::kPhysics, LoadKnowledge::kNominal},
      {"E", delta, EnergyPredictor::kPhysics, LoadKnowledge::kEstimated},
      {"E-nominal", delta, EnergyPredictor::kPhysics, LoadKnowledge::kNominal},
      {"E-oracle", delta, EnergyPredictor::kPhysics, LoadKnowledge::kOracle},
      {"E-mlp", delta, EnergyPredictor::kMlp, LoadKnowledge::kEstimated},
      {"E-mlp-nominal", delta, EnergyPredictor::kMlp, LoadKnowledge::kNominal},
      {"E-mlp-oracle", delta, EnergyPredictor::kMlp, LoadKnowledge::kOracle}};
  std::vector<MissionVariant> variants;
  if (list.empty()) {
    variants = all;
  } else {
    std::stringstream ss(list);
    for (std::string name; std::getline(ss, name, ',');) {
      const auto it = std::find_if(all.begin(), all.end(), [&](const MissionVariant& v) { return v.name == name; });
      if (it == all.end()) throw InvalidInput("--variants", "'" + name + "'", "E0, E, E-nominal, E-oracle, E-mlp, E-mlp-nominal or E-mlp-oracle");
      variants.push_back(*it);
    }
  }

  const MissionRunner runner(sgv, sim, planner, sc, MissionOptions{});
  const std::string stem = out_dir + "/mission" + (sc.name == "warehouse" ? "" : "_" + sc.name);
  MissionReportWriter report(stem, sc, delta, repeat, toString(sgv.power_model), params);
  // One job per variant and repetition, in the serial order; each runs in a child process and
  // sends back its JSON record, its trace (the first repetition's) and its summary lines.
  const std::string machine = machineDescription();  // its load average before the runs
  const auto start = std::chrono::steady_clock::now();
  const std::size_t runs = variants.size() * static_cast<std::size_t>(repeat);
  const auto variantOf = [&](std::size_t k) -> const MissionVariant& { return variants[k / static_cast<std::size_t>(repeat)]; };
  const auto repOf = [&](std::size_t k) { return static_cast<int>(k % static_cast<std::size_t>(repeat)); };
  const Job job = [&](std::size_t k, const JobContext& ctx) -> std::vector<std::string> {
    const MissionVariant& v = variantOf(k);
    const int rep = repOf(k);
    char line[512];
    std::snprintf(line, sizeof line, "%s, repetition %d/%d", v.name.c_str(), rep + 1, repeat);
    ctx.progress(line);
    const MissionResult m = runner.run(v, seed + rep, [&ctx](const std::string& l) { ctx.progress(l); });
    std::snprintf(line, sizeof line,
                  "%-14s rep %d: %7.1f s %7.1f m %8.0f J, %d collision(s), %d failed section(s), %.1f s wall, planner %.2f ms median\n",
                  v.name.c_str(), rep + 1, m.totalTimeS(), m.totalDistanceM(), m.totalEnergyJ(), m.totalCollisions(),
                  m.failedSections(), m.wall_s, m.planner_cycle_median_ms);
    std::string summary = line;
    for (const SectionResult& s : m.sections)  // the reason, not only the count (it is in the JSON too)
      if (!s.success) summary += v.name + " rep " + std::to_string(rep + 1) + ": section " + s.name + " failed: " + s.reason + "\n";
    return {MissionReportWriter::renderRun(m), rep == 0 ? MissionReportWriter::renderTrace(m, sc) : std::string(), summary};
  };
  JobRunnerOptions options;
  options.jobs = jobs;
  if (jobs > 1)
    options.label = [&](std::size_t k) { return "[" + variantOf(k).name + " rep " + std::to_string(repOf(k) + 1) + "] "; };
  int failed = 0;
  runJobs(runs, job, [&](std::size_t k, JobOutcome& r) {
    if (!r.ok) {  // a run that crashed: said, and not in the report (whose pairing by seed then shows the gap)
      ++failed;
      std::printf("%-14s rep %d: FAILED, not in the report: %s\n", variantOf(k).name.c_str(), repOf(k) + 1, r.error.c_str());
      return;
    }
    report.addRendered(r.parts.at(0), r.parts.at(1));
    std::fputs(r.parts.at(2).c_str(), stdout);
    std::fflush(stdout);
  }, options);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  report.close(wall, machine, jobs);
  std::printf("all variants in %.1f s wall (-j %d; %s); wrote %s.json and %s_trace.csv\n", wall, jobs, machine.c_str(),
              stem.c_str(), stem.c_str());
  if (failed > 0) std::printf("%d of %zu run(s) failed (above) and are not in the report\n", failed, runs);
  return failed > 0 ? 1 : 0;
}

}  // namespace
}  // namespace edwa

int main(int argc, char** argv) { return edwa::runTool("mission_bench", edwa::run, argc, argv); }
