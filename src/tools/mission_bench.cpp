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
#include "energy_dwa_local_planner/common/tool_main.hpp"
#include "energy_dwa_local_planner/mission/mission_report.hpp"
#include "energy_dwa_local_planner/mission/mission_runner.hpp"

namespace edwa {
namespace {

void usage() {
  std::cout << "usage: mission_bench [--world warehouse|lab|PATH] [--repeat N] [--variants LIST] [--energy-scale D]\n"
               "                     [--param NAME=VALUE ...] [--out-dir DIR] [--seed S]\n"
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
               "A failed section is reported with its reason and the run goes on. Then:\n"
               "  scripts/mission_report.py --stem DIR/mission (warehouse) or --stem DIR/mission_lab (lab)\n";
}

int run(int argc, char** argv) {
  std::string world = "warehouse", out_dir = std::string(EDWA_SOURCE_DIR) + "/report", list;
  int repeat = 1;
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
    else if (a == "-h" || a == "--help") return usage(), 0;
    else throw InvalidInput("argument", "'" + a + "'", "one of the options of --help");
  }
  if (repeat < 1) throw InvalidInput("--repeat", std::to_string(repeat), ">= 1");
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
  const auto start = std::chrono::steady_clock::now();
  for (const MissionVariant& v : variants) {
    for (int rep = 0; rep < repeat; ++rep) {
      std::fprintf(stderr, "%s, repetition %d/%d\n", v.name.c_str(), rep + 1, repeat);
      const MissionResult m = runner.run(v, seed + rep, [](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); });
      report.add(m, rep == 0);
      std::printf("%-14s rep %d: %7.1f s %7.1f m %8.0f J, %d collision(s), %d failed section(s), %.1f s wall, planner %.2f ms median\n",
                  v.name.c_str(), rep + 1, m.totalTimeS(), m.totalDistanceM(), m.totalEnergyJ(), m.totalCollisions(),
                  m.failedSections(), m.wall_s, m.planner_cycle_median_ms);
      for (const SectionResult& s : m.sections)  // the reason, not only the count (it is in the JSON too)
        if (!s.success) std::printf("%-14s rep %d: section %s failed: %s\n", v.name.c_str(), rep + 1, s.name.c_str(), s.reason.c_str());
    }
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  report.close(wall);
  std::printf("all variants in %.1f s wall; wrote %s.json and %s_trace.csv\n", wall, stem.c_str(), stem.c_str());
  return 0;
}

}  // namespace
}  // namespace edwa

int main(int argc, char** argv) { return edwa::runTool("mission_bench", edwa::run, argc, argv); }
