// A seeded random mutator over the files the package reads (issue 16, Deliver 4): the shipped
// sgv.yaml, sim.yaml, planner.yaml, every world's scenario.yaml and map.yaml, and model 2's JSON.
// Each mutant (bytes flipped, cut, repeated; tokens and numbers replaced by hostile ones: 1e300,
// -1, .nan, 2.5, aliases, brackets) goes through the loader that reads that file; an accepted one
// is also used (a simulator stepped, a planner built and run one cycle, the map checked against
// the scenario). Expected: the input is accepted, or refused with InvalidInput; anything else is a
// failure (another exception here; a crash or a hang ends the binary). Deterministic: fixed seeds
// and counts, with a wall-time bound per target. Prints the cases tried and the failures found.
#include <chrono>
#include <cstdio>
#include <fstream>
#include <functional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "../support/open_floor.hpp"
#include "../support/temp_dir.hpp"
#include "../support/test_config.hpp"
#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/learning/mlp_model.hpp"
#include "energy_dwa_local_planner/planning/dwa_planner.hpp"
#include "energy_dwa_local_planner/planning/torque_predictor_factory.hpp"
#include "energy_dwa_local_planner/map/occupancy_map.hpp"
#include "energy_dwa_local_planner/map/scenario.hpp"
#include "energy_dwa_local_planner/sim/sgv_simulator.hpp"

namespace edwa {
namespace {

std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

const char* const kTokens[] = {"1e300", "-1e300", "-1", "0", "1e20", "1e-300", ".nan", ".inf", "-.inf", "2.5", "1e9",
                               "&a ", "*a", "[", "]", "{", "}", ":", ",", "\n", "  ", "- ", "~", "\"", "'", "#",
                               "<<: *a", "!!binary", "0x7fffffff", "99999999999999999999", "true", "null", ""};

// One to four random edits of `seed`.
std::string mutate(const std::string& seed, std::mt19937_64& rng) {
  std::string s = seed;
  const auto pick = [&](std::size_t n) { return n == 0 ? std::size_t{0} : static_cast<std::size_t>(rng() % n); };
  const int edits = 1 + static_cast<int>(rng() % 4);
  for (int e = 0; e < edits && !s.empty(); ++e) {
    const std::size_t at = pick(s.size());
    switch (rng() % 6) {
      case 0: s[at] = static_cast<char>(rng() % 256); break;                              // a byte
      case 1: s.erase(at, 1 + pick(64)); break;                                           // a cut
      case 2: s.insert(at, s.substr(at, 1 + pick(200))); break;                           // a repeat
      case 3: s.insert(at, kTokens[pick(std::size(kTokens))]); break;                     // a token
      case 4: s.resize(at); break;                                                        // truncated
      default: {  // the next number replaced by a hostile one
        const std::size_t d = s.find_first_of("0123456789", at);
        if (d == std::string::npos) break;
        std::size_t b = d, end = d;
        while (b > 0 && std::string("0123456789.-").find(s[b - 1]) != std::string::npos) --b;
        while (end < s.size() && std::string("0123456789.eE+-").find(s[end]) != std::string::npos) ++end;
        s.replace(b, end - b, kTokens[pick(12)]);
      }
    }
  }
  return s;
}

struct Tally {
  int cases = 0, accepted = 0, rejected = 0, failures = 0;
};

// Runs `cases` mutants of `seed_path` through `load` (given the mutant's text and a path holding
// it, in `dir`), within `wall_s`.
Tally fuzz(const std::string& name, const std::string& seed_path, const std::string& dir, const std::string& file_name,
           std::uint64_t seed, int cases, double wall_s,
           const std::function<void(const std::string& text, const std::string& path)>& load) {
  const std::string original = readText(seed_path);
  EXPECT_FALSE(original.empty()) << seed_path;
  std::mt19937_64 rng(seed);
  Tally t;
  const std::string path = dir + "/" + file_name;
  const auto start = std::chrono::steady_clock::now();
  for (int k = 0; k < cases; ++k) {
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() > wall_s) break;
    const std::string text = mutate(original, rng);
    std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
    ++t.cases;
    try {
      load(text, path);
      ++t.accepted;
    } catch (const InvalidInput&) {
      ++t.rejected;
    } catch (const std::exception& err) {
      ++t.failures;
      const std::string keep = dir + "/failure_" + name + "_" + std::to_string(k);
      std::ofstream(keep, std::ios::binary) << text;
      ADD_FAILURE() << name << " case " << k << ": " << typeid(err).name() << ": " << err.what() << " (kept in " << keep << ")";
    }
  }
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("fuzz %-20s %4d cases in %5.1f s: %4d accepted, %4d rejected with InvalidInput, %d failures\n", name.c_str(),
              t.cases, took, t.accepted, t.rejected, t.failures);
  return t;
}

const SgvConfig& sgv() { return test::shippedConfig(); }
SimParams simParams() { return loadSimParams(test::sourcePath("config/sim.yaml")); }

// Steps a simulator of `cfg` and `p` for 0.1 s driving forward; divergence is a handled outcome.
void drive(const SgvConfig& cfg, const SimParams& p, const VehicleSpec& v) {
  SgvSimulator sim(cfg, p, v, nullptr, {});
  sim.reset(Pose2D{});
  sim.commandVelocity({0.5, 0.3});
  try {
    sim.run(0.1);
  } catch (const SimulationDiverged&) {
  }
}

constexpr int kCases = 400;
constexpr double kWallS = 20.0;

TEST(Fuzz, ConfigFilesAreAcceptedOrRefusedWithInvalidInput) {
  const test::TempDir folder("edwa_fuzz");
  const std::string& dir = folder.path();
  Tally all;
  const auto add = [&](const Tally& t) {
    all.cases += t.cases, all.accepted += t.accepted, all.rejected += t.rejected, all.failures += t.failures;
  };
  SimParams quick = simParams();
  quick.lidar.enabled = false;
  add(fuzz("sgv.yaml", test::sourcePath("config/sgv.yaml"), dir, "sgv.yaml", 1, kCases, kWallS,
           [&](const std::string&, const std::string& path) {
             const SgvConfig cfg = loadSgvConfig(path);
             for (const auto& [name, v] : cfg.vehicles) drive(cfg, quick, v);
             for (const auto& [name, box] : cfg.load_presets) composeLoads(cfg.vehicle(), {box});
           }));
  add(fuzz("sim.yaml", test::sourcePath("config/sim.yaml"), dir, "sim.yaml", 2, kCases, kWallS,
           [&](const std::string&, const std::string& path) {
             SimParams p = loadSimParams(path);
             drive(sgv(), p, sgv().vehicle());
           }));
  add(fuzz("planner.yaml", test::sourcePath("config/planner.yaml"), dir, "planner.yaml", 3, kCases, kWallS,
           [&](const std::string&, const std::string& path) {
             const PlannerParams p = loadPlannerParams(path);
             DwaPlanner planner(p, sgv().vehicle(), sgv(), makeTorquePredictor(p, sgv().vehicle(), sgv()));
             struct Floor : CostmapView, test::OpenFloor {
               using OpenFloor::OpenFloor;
               void update(double, double) override {}
               const ObstacleField& field() const override { return f; }
             } floor(8, 6);
             std::string why;
             if (planner.setPlan({{1.0, 3.0, 0.0}, {6.0, 3.0, 0.0}}, &why))
               planner.computeVelocity({1.0, 3.0, 0.0}, {0.2, 0.0}, floor);
           }));
  add(fuzz("model2.json", test::sourcePath("models/model2_extended.json"), dir, "model.json", 4, kCases, kWallS,
           [&](const std::string& text, const std::string&) { MlpModel::parse(text, "model.json"); }));
  std::printf("fuzz config files: %d cases, %d accepted, %d refused, %d failures\n", all.cases, all.accepted, all.rejected,
              all.failures);
  EXPECT_EQ(all.failures, 0);
}

TEST(Fuzz, WorldFilesAreAcceptedOrRefusedWithInvalidInput) {
  Tally all;
  for (const char* world : {"obstacle", "corridor", "warehouse", "lab"}) {
    const test::TempDir folder("edwa_fuzz");
    const std::string& dir = folder.path();
    const std::string src = test::sourcePath(std::string("worlds/") + world);
    std::ofstream(dir + "/map.png", std::ios::binary) << readText(src + "/map.png");
    const Scenario shipped = loadScenario(src + "/scenario.yaml", sgv());
    const OccupancyMap map = OccupancyMap::load(src + "/map.yaml");
    const Tally s = fuzz(std::string(world) + "/scenario", src + "/scenario.yaml", dir, "scenario.yaml", 10, kCases / 2,
                         kWallS / 2, [&](const std::string&, const std::string& path) {
                           const Scenario sc = loadScenario(path, sgv());
                           requireFreePoses(sc, map, sgv().vehicle(sc.vehicle));
                         });
    const Tally m = fuzz(std::string(world) + "/map", src + "/map.yaml", dir, "map.yaml", 11, kCases / 2, kWallS / 2,
                         [&](const std::string&, const std::string& path) {
                           const OccupancyMap loaded = OccupancyMap::load(path);
                           try {
                             requireFreePoses(shipped, loaded, sgv().vehicle(shipped.vehicle));
                           } catch (const InvalidInput&) {  // a shifted or rescaled map: refused, as it should
                           }
                         });
    for (const Tally& t : {s, m})
      all.cases += t.cases, all.accepted += t.accepted, all.rejected += t.rejected, all.failures += t.failures;
  }
  std::printf("fuzz world files: %d cases, %d accepted, %d refused, %d failures\n", all.cases, all.accepted, all.rejected,
              all.failures);
  EXPECT_EQ(all.failures, 0);
}

}  // namespace
}  // namespace edwa
