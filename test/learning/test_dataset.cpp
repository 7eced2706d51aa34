// Dataset generation: hashing, the derivative filter, load and profile sampling, the `model` and
// `sim` sources, the noise definition of DESIGN.md §6 and the file format.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <numeric>
#include <random>
#include <stdexcept>
#include <tuple>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "../support/test_config.hpp"
#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/common/sha256.hpp"
#include "energy_dwa_local_planner/dynamics/kinetic_model.hpp"
#include "energy_dwa_local_planner/learning/dataset_builder.hpp"
#include "energy_dwa_local_planner/learning/dataset_file.hpp"
#include "energy_dwa_local_planner/learning/episode_generator.hpp"
#include "energy_dwa_local_planner/learning/model_source.hpp"
#include "energy_dwa_local_planner/learning/reference_shaper.hpp"
#include "energy_dwa_local_planner/learning/sim_source.hpp"
#include "energy_dwa_local_planner/sim/sim_params.hpp"

namespace edwa {
namespace {

const SgvConfig& cfg() { return test::shippedConfig(); }
const SimParams& simParams() {
  static const SimParams p = loadSimParams(test::sourcePath("config/sim.yaml"));
  return p;
}
LoadSampler sampler() { return LoadSampler(cfg().vehicle(), cfg().load_presets.at("table5_container"), {}); }

double stdOf(const std::vector<double>& x) {
  const double mean = std::accumulate(x.begin(), x.end(), 0.0) / x.size();
  double s = 0.0;
  for (double v : x) s += (v - mean) * (v - mean);
  return std::sqrt(s / x.size());
}

TEST(Sha256, MatchesTheStandardTestVectors) {
  EXPECT_EQ(sha256Hex("", 0), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256Hex("abc", 3), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  const std::string two = "abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq";  // two blocks
  EXPECT_EQ(sha256Hex(two.data(), two.size()), "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  Sha256 pieces;  // the same bytes fed in odd pieces
  for (std::size_t i = 0; i < two.size(); i += 7) pieces.update(two.data() + i, std::min<std::size_t>(7, two.size() - i));
  EXPECT_EQ(pieces.hexDigest(), sha256Hex(two.data(), two.size()));
}

TEST(IntervalDerivative, IsExactForQuadraticsAtTheIntervalMidpointsIncludingTheEnds) {
  const double dt = 0.02;
  for (int h : {1, 2, 4}) {
    const IntervalDerivative d(h, std::min(2, 2 * h - 1), dt);  // 2 samples fit a line, exact here too
    std::vector<double> v(40);
    for (std::size_t k = 0; k < v.size(); ++k) {
      const double t = k * dt;
      v[k] = 0.3 + 1.5 * t - 2.0 * t * t;
    }
    const std::vector<double> a = d.apply(v);
    ASSERT_EQ(a.size(), v.size() - 1);
    for (std::size_t k = 0; k < a.size(); ++k) {
      const double t_mid = (k + 0.5) * dt;
      EXPECT_NEAR(a[k], 1.5 - 4.0 * t_mid, 1e-9) << "h " << h << " k " << k;
    }
  }
  const IntervalDerivative plain(1, 1, dt);
  EXPECT_NEAR(plain.apply({1.0, 1.3})[0], 15.0, 1e-12);  // (v1 − v0)/dt
}

TEST(IntervalDerivative, WiderWindowsPassLessNoise) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<double> noise(20000);
  for (double& x : noise) x = n(rng);
  double previous = 1e9;
  for (int h : {1, 2, 4, 8}) {
    const double s = stdOf(IntervalDerivative(h, std::min(2, 2 * h - 1), 0.02).apply(noise));
    EXPECT_LT(s, previous) << "h " << h;
    previous = s;
  }
  EXPECT_NEAR(stdOf(IntervalDerivative(1, 1, 0.02).apply(noise)), std::sqrt(2.0) / 0.02, 3.0);
}

TEST(LoadSampler, LoadsLieOnTheDeckWithCoMWithinAQuarterMetre) {
  const LoadSampler s = sampler();
  std::mt19937_64 rng(11);
  int containers = 0, free = 0;
  double m_min = 1e9, m_max = 0, rx_max = 0;
  for (int i = 0; i < 300; ++i) {
    const SampledLoad l = s.draw(rng);
    ASSERT_NO_THROW(composeLoads(cfg().vehicle(), l.boxes));
    EXPECT_LE(std::abs(l.loaded.inertial.com_x_m), 0.25);
    EXPECT_LE(std::abs(l.loaded.inertial.com_y_m), 0.25);
    EXPECT_LE(l.loaded.load_mass_kg, 100.0 + 1e-9);
    if (l.kind == "containers") {
      ++containers;
      EXPECT_GE(l.boxes.size(), 1u);
      EXPECT_LE(l.boxes.size(), 5u);
      for (const BoxLoad& b : l.boxes) EXPECT_DOUBLE_EQ(b.mass_kg, 18.5);
    } else {
      ++free;
    }
    m_min = std::min(m_min, l.loaded.load_mass_kg), m_max = std::max(m_max, l.loaded.load_mass_kg);
    rx_max = std::max(rx_max, std::abs(l.loaded.inertial.com_x_m));
  }
  EXPECT_GT(containers, 100);
  EXPECT_GT(free, 100);
  EXPECT_LT(m_min, 10.0);
  EXPECT_GT(m_max, 85.0);
  EXPECT_GT(rx_max, 0.15);  // the CoM range is used, not only the middle
}

TEST(ReferenceProfile, StaysWithinTheVelocityLimitsAndCoversThem) {
  std::mt19937_64 rng(5);
  const ProfileParams p;
  double v_max = -1, v_min = 1, w_max = 0;
  int stops = 0, straight = 0, total = 0;
  for (int e = 0; e < 50; ++e) {
    const std::vector<BodyVelocity> prof = randomReferenceProfile(20.0, 50.0, p, rng);
    ASSERT_EQ(prof.size(), 1000u);
    for (const BodyVelocity& u : prof) {
      ASSERT_LE(u.v_mps, 1.0);
      ASSERT_GE(u.v_mps, -0.5);
      ASSERT_LE(std::abs(u.omega_rps), 1.0);
      v_max = std::max(v_max, u.v_mps), v_min = std::min(v_min, u.v_mps), w_max = std::max(w_max, std::abs(u.omega_rps));
      stops += u.v_mps == 0.0 && u.omega_rps == 0.0;
      straight += u.v_mps != 0.0 && u.omega_rps == 0.0;
      ++total;
    }
  }
  EXPECT_GT(v_max, 0.9);
  EXPECT_LT(v_min, -0.2);
  EXPECT_GT(w_max, 0.9);
  EXPECT_GT(stops, 500);
  // Straight driving (the SGV's most common motion): half the steps and ramps, 45 % of segments.
  std::printf("straight driving in %.1f %% of the commands\n", 100.0 * straight / total);
  EXPECT_GT(straight, total / 10);
  ProfileParams never = p;
  never.straight_probability = 0.0;
  int straight_never = 0;
  for (int e = 0; e < 10; ++e)
    for (const BodyVelocity& u : randomReferenceProfile(20.0, 50.0, never, rng))
      straight_never += u.v_mps != 0.0 && u.omega_rps == 0.0;
  EXPECT_LT(straight_never, total / 50);
}

// The model source is eq. 6 itself: the recorded torques are what KineticModel::inverse needs for
// the recorded motion (v at the interval's midpoint, the interval's mean acceleration).
TEST(ModelSource, RecordedTorquesAreTheInverseDynamicsOfTheRecordedMotion) {
  ModelSource source(cfg(), simParams(), cfg().vehicle());
  std::mt19937_64 rng(21);
  const SampledLoad load = sampler().draw(rng);
  const std::vector<BodyVelocity> cmd = randomReferenceProfile(15.0, 50.0, ProfileParams{}, rng);
  const EpisodeTrace e = source.run(load, cmd);
  ASSERT_EQ(e.ticks(), cmd.size());
  const KineticModel model(load.loaded.inertial, cfg().vehicle().drive,
                           Resistance::fromStaticLoads(cfg().resistance, cfg().vehicle(), load.loaded.inertial));
  const double dt = 0.02;
  double err2 = 0.0, tau2 = 0.0, track2 = 0.0;
  // The controller follows the commands as shaped at the acceleration limits (a step is a ramp).
  ReferenceShaper shaper{simParams().control.accel_limit_mps2, simParams().control.angular_accel_limit_rps2, {}, {}};
  for (std::size_t k = 0; k + 1 < e.ticks(); ++k) {
    shaper.step(cmd[k], dt);
    EXPECT_LE(std::abs(e.tau_r_nm[k]), 20.0);
    EXPECT_LE(std::abs(e.tau_l_nm[k]), 20.0);
    const BodyVelocity mid{0.5 * (e.v_mps[k] + e.v_mps[k + 1]), 0.5 * (e.omega_rps[k] + e.omega_rps[k + 1])};
    const BodyAcceleration a{(e.v_mps[k + 1] - e.v_mps[k]) / dt, (e.omega_rps[k + 1] - e.omega_rps[k]) / dt};
    const WheelPair tau = model.inverse(mid, a);
    err2 += std::pow(tau.right - e.tau_r_nm[k], 2) + std::pow(tau.left - e.tau_l_nm[k], 2);
    tau2 += std::pow(e.tau_r_nm[k], 2) + std::pow(e.tau_l_nm[k], 2);
    track2 += std::pow(e.v_mps[k + 1] - shaper.reference.v_mps, 2);
  }
  const double n = 2.0 * (e.ticks() - 1);
  std::cout << "torque rms " << std::sqrt(tau2 / n) << " N*m, inverse-dynamics mismatch rms "
            << std::sqrt(err2 / n) << " N*m, v tracking rms " << std::sqrt(track2 / (n / 2)) << " m/s\n";
  EXPECT_LT(std::sqrt(err2 / n), 0.02 * std::sqrt(tau2 / n) + 0.01);
  EXPECT_LT(std::sqrt(track2 / (n / 2)), 0.05);  // the controller follows the shaped commands
}

TEST(SimSource, RecordsEncoderVelocitiesAndAppliedTorquesThatFollowTheCommands) {
  SimSource source(cfg(), simParams(), cfg().vehicle());
  std::mt19937_64 rng(8);
  const SampledLoad load = sampler().draw(rng);
  std::vector<BodyVelocity> cmd(300, BodyVelocity{0.6, 0.3});
  const EpisodeTrace e = source.run(load, cmd);
  ASSERT_EQ(e.ticks(), 300u);
  EXPECT_NEAR(e.v_mps.back(), 0.6, 0.03);
  EXPECT_NEAR(e.omega_rps.back(), 0.3, 0.03);
  EXPECT_NEAR(e.v_mps.front(), 0.0, 0.01);  // starts at rest after settling
  for (std::size_t k = 0; k < e.ticks(); ++k) ASSERT_LE(std::abs(e.tau_r_nm[k]), 20.0);
  // The same load and commands again: the simulator is deterministic.
  const EpisodeTrace again = source.run(load, cmd);
  EXPECT_EQ(again.v_mps, e.v_mps);
  EXPECT_EQ(again.tau_l_nm, e.tau_l_nm);
}

// 74 kg of containers that leave the left wheel 216 N: turning right hard from rest asks it for
// more than μ·N·r ≈ 17 N·m, the wheel breaks loose, and the episode must end before that tick.
// (With the drive's traction control on, config/sim.yaml's default, the wheel does not break
// loose; it is switched off here to exercise the slip check.)
TEST(SimSource, EndsTheEpisodeAtAWheelSlip) {
  SimParams sp = simParams();
  sp.control.asmc.traction_mu = 0.0;
  SimSource source(cfg(), sp, cfg().vehicle());
  SampledLoad load;
  const BoxLoad c = cfg().load_presets.at("table5_container");
  for (const auto& [x, y, turned] : {std::tuple{0.27, -0.17, false}, std::tuple{-0.31, 0.03, true},
                                     std::tuple{-0.67, -0.13, false}, std::tuple{0.63, 0.02, false}}) {
    BoxLoad b = c;
    if (turned) std::swap(b.length_m, b.width_m);
    b.x_m = x, b.y_m = y, b.z_m = 0.5 * b.height_m;
    load.boxes.push_back(b);
  }
  load.loaded = composeLoads(cfg().vehicle(), load.boxes);
  const std::vector<BodyVelocity> cmd(500, BodyVelocity{0.395, -0.969});
  const EpisodeTrace e = source.run(load, cmd);
  std::cout << "slip at " << e.slip_time_s << " s after " << e.ticks() << " ticks\n";
  EXPECT_GE(e.slip_time_s, 0.0);
  EXPECT_LT(e.ticks(), cmd.size());
  EXPECT_GT(e.ticks(), 5u);
  // No ±20 N·m chatter in what was kept. Tick 0 holds the torque the simulator's reset computes
  // before the first command arrives (the controller at rest), so the step from rest to the
  // commanded turn is between ticks 0 and 1; the chatter check starts after it.
  EXPECT_LT(std::abs(e.tau_l_nm[0]), 1.0);
  for (std::size_t k = 2; k < e.ticks(); ++k)
    EXPECT_LT(std::abs(e.tau_l_nm[k] - e.tau_l_nm[k - 1]), 5.0) << "tick " << k << ": " << e.tau_l_nm[k - 1] << " -> " << e.tau_l_nm[k];
}

std::vector<EpisodeTrace> modelEpisodes(std::size_t samples, std::uint64_t seed) {
  ModelSource source(cfg(), simParams(), cfg().vehicle());
  GeneratorParams g;
  g.samples = samples;
  g.seed = seed;
  return generateEpisodes(source, sampler(), g, {});
}

TEST(DatasetBuilder, NoiseHasTheDefinedSigmaAndAccelerationsComeFromTheNoisyVelocities) {
  const std::vector<EpisodeTrace> eps = modelEpisodes(20000, 4);
  const IntervalDerivative filter(4, 2, 0.02);
  NoiseLevels lv1, lv3;
  const Dataset d1 = buildDataset(eps, NoiseType::kType1, 4, filter, &lv1);
  const Dataset d3 = buildDataset(eps, NoiseType::kType3, 4, filter, &lv3);
  ASSERT_EQ(d1.size(), 20000u);
  const auto residualStd = [](const Dataset& d, const char* noisy, const char* clean) {
    std::vector<double> r;
    const auto& a = d.column(noisy).values;
    const auto& b = d.column(clean).values;
    for (std::size_t i = 0; i < a.size(); ++i) r.push_back(double(a[i]) - double(b[i]));
    return stdOf(r);
  };
  const auto columnStd = [](const Dataset& d, const char* name) {
    const auto& a = d.column(name).values;
    return stdOf(std::vector<double>(a.begin(), a.end()));
  };
  // Type 1: 1 % of each velocity's std, 5 % of each torque's std; type 3: 1.2 × those.
  EXPECT_NEAR(residualStd(d1, "v", "v_true"), 0.01 * columnStd(d1, "v_true"), 0.0006 * columnStd(d1, "v_true"));
  EXPECT_NEAR(residualStd(d1, "omega", "omega_true"), 0.01 * columnStd(d1, "omega_true"),
              0.0006 * columnStd(d1, "omega_true"));
  EXPECT_NEAR(residualStd(d1, "tau_r", "tau_r_true"), 0.05 * columnStd(d1, "tau_r_true"),
              0.003 * columnStd(d1, "tau_r_true"));
  EXPECT_NEAR(residualStd(d3, "tau_l", "tau_l_true"), 0.06 * columnStd(d3, "tau_l_true"),
              0.0035 * columnStd(d3, "tau_l_true"));
  EXPECT_NEAR(lv3.v_sigma / lv1.v_sigma, 1.2, 1e-12);
  EXPECT_NEAR(lv1.v_sigma, 0.01 * lv1.v_std, 1e-15);
  // Ground truth is not noised.
  EXPECT_EQ(d1.column("r_x").values, d3.column("r_x").values);
  // Noisy accelerations are much noisier than the velocities suggest, and still centred on the truth.
  const double acc_noise = residualStd(d1, "v_dot", "v_dot_true");
  EXPECT_GT(acc_noise, 0.0);
  EXPECT_LT(acc_noise, 0.2 * columnStd(d1, "v_dot_true"));
  // Without noise the measured columns equal the clean ones exactly.
  const Dataset d0 = buildDataset(eps, NoiseType::kNone, 4, filter);
  EXPECT_EQ(d0.column("v").values, d0.column("v_true").values);
  EXPECT_EQ(d0.column("v_dot").values, d0.column("v_dot_true").values);
}

TEST(DatasetFile, RoundTripsWithTheHashAndTheNoiseDefinitionInTheSidecar) {
  const std::vector<EpisodeTrace> eps = modelEpisodes(3000, 9);
  const IntervalDerivative filter(4, 2, 0.02);
  const Dataset d = buildDataset(eps, NoiseType::kType2, 9, filter);
  const std::string prefix = ::testing::TempDir() + "edwa_dataset_roundtrip";
  const DatasetFiles files = writeDataset(prefix, d, [](JsonWriter& j) {
    j.key("noise").beginObject().field("type", "2").field("definition", noiseDefinition(NoiseType::kType2)).endObject();
  });
  const Dataset back = readDataset(files.json_path);
  ASSERT_EQ(back.size(), d.size());
  EXPECT_EQ(back.episode, d.episode);
  for (const DatasetColumn& c : d.columns) EXPECT_EQ(back.column(c.name).values, c.values) << c.name;
  const YAML::Node side = YAML::LoadFile(files.json_path);
  EXPECT_EQ(side["sha256"].as<std::string>(), files.sha256);
  EXPECT_EQ(side["noise"]["definition"].as<std::string>(), noiseDefinition(NoiseType::kType2));
  EXPECT_EQ(side["samples"].as<std::size_t>(), 3000u);
  EXPECT_EQ(side["columns"][3]["name"].as<std::string>(), "v_dot");
  EXPECT_EQ(side["columns"][3]["unit"].as<std::string>(), "m/s^2");
  // A flipped byte in the data is caught by the hash.
  {
    std::FILE* f = std::fopen(files.bin_path.c_str(), "r+b");
    ASSERT_NE(f, nullptr);
    std::fseek(f, 100, SEEK_SET);
    std::fputc(0x5a, f);
    std::fclose(f);
  }
  EXPECT_THROW(readDataset(files.json_path), InvalidInput);
}

TEST(EpisodeGenerator, SameSeedGivesTheSameDatasetAndAnotherSeedAnother) {
  const IntervalDerivative filter(4, 2, 0.02);
  const auto hashOf = [&](std::uint64_t seed) {
    const Dataset d = buildDataset(modelEpisodes(2000, seed), NoiseType::kType1, seed, filter);
    Sha256 h;
    for (const DatasetColumn& c : d.columns) h.update(c.values.data(), c.values.size() * sizeof(float));
    return h.hexDigest();
  };
  EXPECT_EQ(hashOf(5), hashOf(5));
  EXPECT_NE(hashOf(5), hashOf(6));
}

TEST(EpisodeGenerator, ModelSourceSpeedIsReported) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<EpisodeTrace> eps = modelEpisodes(50000, 2);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // Printed, not asserted: a wall-clock figure on a shared machine is no test (make_dataset prints
  // its samples/s on every run). What is asserted is that the samples came.
  std::cout << "model source: 50000 samples in " << s << " s = " << 50000 / s << " samples/s (one core; "
            << "the target is 1 M in < 60 s = 16 667 samples/s; not asserted)\n";
  std::size_t samples = 0;
  for (const EpisodeTrace& e : eps) samples += e.ticks();
  EXPECT_GE(samples, 50000u);
}

// A source that fails, slips early (an episode dropped), slips late (kept cut) or runs whole by
// its load: every path of the generator's bookkeeping, so that jobs > 1 must get each one right.
class ScriptedSource : public EpisodeSource {
 public:
  EpisodeTrace run(const SampledLoad& load, const std::vector<BodyVelocity>& commands) override {
    // By the load and the length: 1 in 12 fails, 1 in 12 slips at once, 2 in 12 halfway.
    const std::size_t kind = (static_cast<std::size_t>(load.loaded.inertial.mass_kg * 1000.0) + commands.size()) % 12;
    if (kind == 0) throw std::runtime_error("diverged");
    EpisodeTrace t;
    t.load = load;
    const std::size_t n = kind == 1 ? 3 : (kind == 2 || kind == 3 ? commands.size() / 2 : commands.size());
    for (std::size_t k = 0; k < n; ++k) {
      t.t_s.push_back(k / rateHz());
      t.v_mps.push_back(commands[k].v_mps);
      t.omega_rps.push_back(commands[k].omega_rps);
      t.tau_r_nm.push_back(load.loaded.inertial.mass_kg);
      t.tau_l_nm.push_back(static_cast<double>(k));
    }
    if (n < commands.size()) t.slip_time_s = n / rateHz();
    return t;
  }
  const char* name() const override { return "scripted"; }
  std::string description() const override { return "test"; }
  double rateHz() const override { return 50.0; }
};

void expectSameEpisodes(EpisodeSource& source, GeneratorParams g) {
  g.jobs = 1;
  GeneratorStats s1, s3;
  std::vector<std::size_t> progress1, progress3;
  const std::vector<EpisodeTrace> one =
      generateEpisodes(source, sampler(), g, [&](std::size_t, std::size_t n) { progress1.push_back(n); }, &s1);
  g.jobs = 3;
  const std::vector<EpisodeTrace> three =
      generateEpisodes(source, sampler(), g, [&](std::size_t, std::size_t n) { progress3.push_back(n); }, &s3);
  ASSERT_EQ(one.size(), three.size());
  for (std::size_t i = 0; i < one.size(); ++i) {
    EXPECT_EQ(one[i].id, three[i].id);
    EXPECT_EQ(one[i].load.loaded.inertial.mass_kg, three[i].load.loaded.inertial.mass_kg) << i;
    EXPECT_EQ(one[i].load.boxes.size(), three[i].load.boxes.size()) << i;
    EXPECT_EQ(one[i].t_s, three[i].t_s) << i;
    EXPECT_EQ(one[i].v_mps, three[i].v_mps) << i;
    EXPECT_EQ(one[i].omega_rps, three[i].omega_rps) << i;
    EXPECT_EQ(one[i].tau_r_nm, three[i].tau_r_nm) << i;
    EXPECT_EQ(one[i].tau_l_nm, three[i].tau_l_nm) << i;
    EXPECT_EQ(one[i].slip_time_s, three[i].slip_time_s) << i;
  }
  EXPECT_EQ(s1.samples, g.samples);
  EXPECT_EQ(s3.samples, g.samples);
  EXPECT_EQ(s1.episodes, s3.episodes);
  EXPECT_EQ(s1.failed_episodes, s3.failed_episodes);
  EXPECT_EQ(s1.slip_cut_episodes, s3.slip_cut_episodes);
  EXPECT_EQ(s1.dropped_short_episodes, s3.dropped_short_episodes);
  EXPECT_EQ(progress1, progress3);
}

TEST(EpisodeGenerator, ChildProcessesGiveTheEpisodesOneProcessGives) {
  GeneratorParams g;
  g.samples = 9000, g.seed = 3, g.min_duration_s = 2.0, g.max_duration_s = 8.0;
  ScriptedSource scripted;
  {
    SCOPED_TRACE("scripted source: failures, drops and cuts");
    expectSameEpisodes(scripted, g);
    GeneratorStats s;
    g.jobs = 1;
    generateEpisodes(scripted, sampler(), g, {}, &s);
    EXPECT_GT(s.failed_episodes, 0u);  // (the test covers those paths)
    EXPECT_GT(s.dropped_short_episodes, 0u);
    EXPECT_GT(s.slip_cut_episodes, s.dropped_short_episodes);
  }
  ModelSource model(cfg(), simParams(), cfg().vehicle());
  {
    SCOPED_TRACE("model source");
    expectSameEpisodes(model, g);
  }
  SimSource sim(cfg(), simParams(), cfg().vehicle());
  g.samples = 1500;
  {
    SCOPED_TRACE("sim source");
    expectSameEpisodes(sim, g);
  }
}

}  // namespace
}  // namespace edwa
