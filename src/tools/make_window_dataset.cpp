// make_window_dataset: training data for the windowed model 1 (`mlp_window`, issue 17 item 2).
// Each episode draws a random load (LoadSampler, the datasets' distribution), drives it on the ODE
// simulator with the ASMC through the standard start manoeuvre (estimation/start_manoeuvre.hpp)
// under one of the noise types (cycled), and records, through an EstimationSession as
// estimator_bench and estimator_node run it, the window the estimator sees: the first
// --samples samples from the first moving sample, binned by MotionWindow (the estimator's own
// code). One row per episode: the window's inputs (<signal>[<bin>]) and the truth (m, r_x, r_y,
// i_z). The loads and the simulator seeds are not estimator_bench's (its loads come from its own
// generator with seed 2022, its simulator seeds are 1000 + i; here --seed and 1000000 + episode).
//
// Writes <out>.bin (float32, row-major, episodes × columns) and <out>.json (format
// edwa_window_dataset, version 1: columns, window, seeds, noise types, the .bin's SHA-256).
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <random>
#include <sstream>
#include <vector>

#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/common/json_writer.hpp"
#include "energy_dwa_local_planner/common/sha256.hpp"
#include "energy_dwa_local_planner/common/text_file.hpp"
#include "energy_dwa_local_planner/common/tool_main.hpp"
#include "energy_dwa_local_planner/estimation/estimation_session.hpp"
#include "energy_dwa_local_planner/estimation/motion_window.hpp"
#include "energy_dwa_local_planner/estimation/start_manoeuvre.hpp"
#include "energy_dwa_local_planner/learning/load_sampler.hpp"
#include "energy_dwa_local_planner/sim/sgv_simulator.hpp"

namespace edwa {
namespace {

// Fills a MotionWindow as the estimator would; converged once it is full.
class WindowRecorder final : public LoadEstimator {
 public:
  explicit WindowRecorder(const MlpWindowSpec& spec) : window_(spec) {}
  void reset() override { window_.reset(); }
  void add(const MotionSample& s) override { window_.add(s); }
  bool converged() const override { return window_.full(); }
  LoadEstimate estimate() const override { return {}; }
  int samples() const override { return window_.count(); }
  const char* method() const override { return "window_recorder"; }
  const MotionWindow& window() const { return window_; }

 private:
  MotionWindow window_;
};

double number(const std::string& text, const std::string& field) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size()) throw InvalidInput(field, "'" + text + "'", "a number");
  return v;
}

int run(int argc, char** argv) {
  int episodes = 1000, first = 0;
  std::uint64_t seed = 17;
  std::string out, noise_list = "1,2,3,stress";
  MlpWindowSpec spec;
  spec.samples = 135;
  spec.bins = 25;
  spec.derivative_half_window = 4;
  spec.derivative_order = 2;
  double timeout = 3.0, jitter = 0.0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw InvalidInput(a, "no value", "a value after " + a);
      return argv[++i];
    };
    if (a == "--episodes") episodes = static_cast<int>(number(value(), a));
    else if (a == "--first") first = static_cast<int>(number(value(), a));
    else if (a == "--seed") seed = static_cast<std::uint64_t>(number(value(), a));
    else if (a == "--noise") noise_list = value();
    else if (a == "--samples") spec.samples = static_cast<int>(number(value(), a));
    else if (a == "--bins") spec.bins = static_cast<int>(number(value(), a));
    else if (a == "--timeout") timeout = number(value(), a);
    else if (a == "--phase-jitter") jitter = number(value(), a);
    else if (a == "--out") out = value();
    else if (a == "-h" || a == "--help") {
      std::cout << "usage: make_window_dataset --out PREFIX [--episodes N] [--first K] [--seed S] [--noise LIST]\n"
                   "                           [--samples N] [--bins B] [--timeout S]\n"
                   "  --episodes  episodes (rows) to write (default 1000); --first: index of the first (default 0)\n"
                   "  --seed      seed of the load draws (default 17); simulator seed 1000000 + episode index\n"
                   "  --noise     noise types, cycled over the episodes (default 1,2,3,stress)\n"
                   "  --samples   window length in samples at the control rate (default 135 = 2.7 s at 50 Hz)\n"
                   "  --bins      bins the filtered samples are averaged in (default 25)\n"
                   "  --timeout   the estimation session's timeout, s of motion (default 3, estimator_bench's)\n"
                   "  --phase-jitter  the manoeuvre's time at the first moving sample, uniform in [0, this] s per\n"
                   "              episode (default 0: estimator_bench's timing; > 0: the manoeuvre started before\n"
                   "              the estimator saw motion, as a client commanding it does)\n";
      return 0;
    } else throw InvalidInput("argument", "'" + a + "'", "an option of make_window_dataset --help");
  }
  if (out.empty()) throw InvalidInput("--out", "missing", "an output prefix, e.g. .build/window/data");
  requireInRange(episodes, 1, 1e7, "--episodes");
  requireInRange(first, 0, 1e8, "--first");
  requirePositive(timeout, "--timeout");
  requireInRange(jitter, 0.0, 1.0, "--phase-jitter");
  std::vector<NoiseType> noises;
  {
    std::stringstream list(noise_list);
    for (std::string n; std::getline(list, n, ',');) noises.push_back(parseNoiseType(n, "--noise"));
  }
  if (noises.empty()) throw InvalidInput("--noise", "'" + noise_list + "'", "at least one noise type");

  const SgvConfig sgv = loadSgvConfig(defaultSgvConfigPath());
  const SimParams base = loadSimParams(defaultSimConfigPath());
  spec.period_s = 1.0 / base.control.rate_hz;
  const MotionWindow check(spec);  // validates the window
  const VehicleSpec& vehicle = sgv.vehicle("table4_sgv");
  const LoadSampler sampler(vehicle, sgv.load_presets.at("table5_container"), LoadSamplerParams{});
  SessionParams session_params;
  session_params.timeout_s = timeout;

  std::vector<std::string> columns;
  for (int s = 0; s < MotionWindow::kSignals; ++s)
    for (int b = 0; b < spec.bins; ++b) columns.push_back(std::string(MotionWindow::signalName(s)) + "[" + std::to_string(b) + "]");
  for (const char* c : {"m", "r_x", "r_y", "i_z", "noise", "motion_time_s", "turning_samples"}) columns.push_back(c);
  const std::size_t width = columns.size();
  std::vector<float> rows;
  rows.reserve(width * static_cast<std::size_t>(episodes));

  std::mt19937_64 rng(seed);
  for (int e = 0; e < first; ++e) sampler.draw(rng);  // the same loads whatever the split into parts
  const auto t0 = std::chrono::steady_clock::now();
  int incomplete = 0;
  for (int k = 0; k < episodes; ++k) {
    const int e = first + k;
    const SampledLoad load = sampler.draw(rng);
    SimParams p = base;
    p.lidar.enabled = false;
    p.sensors.noise = noises[static_cast<std::size_t>(e) % noises.size()];
    p.seed = 1000000 + static_cast<std::uint64_t>(e);
    SgvSimulator sim(sgv, p, vehicle, nullptr, {});
    sim.setLoads(load.boxes);
    auto recorder = std::make_unique<WindowRecorder>(spec);
    const WindowRecorder& rec = *recorder;
    EstimationSession session(session_params, std::move(recorder));
    session.start();
    const double period = 1.0 / p.control.rate_hz;
    // The manoeuvre's clock at the first moving sample: 0, or a draw of its own stream per episode.
    double phase = 0.0;
    if (jitter > 0) {
      std::mt19937_64 jitter_rng(seed * 1000003ULL + static_cast<std::uint64_t>(e));
      phase = std::uniform_real_distribution<double>(0.0, jitter)(jitter_rng);
    }
    double ts = -1.0;
    while (session.state() != EstimationSession::State::kDone && sim.time() < 20.0) {
      const double t = ts < 0 ? 0.0 : sim.time() - ts + phase;
      sim.commandVelocity(startManoeuvre(t));
      sim.run(period);
      session.add({sim.time(), sim.odometry().velocity, sim.wheels().effort_nm});
      if (ts < 0 && session.state() == EstimationSession::State::kCollecting) ts = sim.time();
    }
    if (!rec.window().full()) {
      ++incomplete;  // kept out: the estimator would have no estimate either
      continue;
    }
    const InertialParams& truth = sim.loadedVehicle().inertial;
    for (int s = 0; s < MotionWindow::kSignals; ++s)
      for (int b = 0; b < spec.bins; ++b) rows.push_back(static_cast<float>(rec.window().binned()(s, b)));
    for (double v : {truth.mass_kg, truth.com_x_m, truth.com_y_m, truth.inertia_com_kgm2,
                     static_cast<double>(static_cast<int>(p.sensors.noise)), session.motionTime(),
                     static_cast<double>(rec.window().turning(0.1))})
      rows.push_back(static_cast<float>(v));
    if ((k + 1) % 500 == 0) {
      const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::fprintf(stderr, "make_window_dataset: %d/%d episodes, %.1f s, %.1f episodes/s\n", k + 1, episodes, el, (k + 1) / el);
    }
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::size_t n = rows.size() / width;
  const std::string bin_path = out + ".bin", json_path = out + ".json";
  {
    std::ofstream f(bin_path, std::ios::binary);
    f.write(reinterpret_cast<const char*>(rows.data()), static_cast<std::streamsize>(rows.size() * sizeof(float)));
    if (!f) throw InvalidInput("--out", "'" + bin_path + "'", "a writable path");
  }
  const std::string digest = sha256Hex(rows.data(), rows.size() * sizeof(float));
  JsonWriter js;
  js.beginObject()
      .field("format", "edwa_window_dataset")
      .field("version", 1)
      .field("data_file", bin_path.substr(bin_path.find_last_of('/') + 1))
      .field("sha256", digest)
      .field("dtype", "float32")
      .field("layout", "row-major, rows x columns")
      .field("rows", n)
      .field("first_episode", first)
      .field("episodes_drawn", episodes)
      .field("incomplete_windows_dropped", incomplete)
      .field("load_seed", seed)
      .field("sim_seed", "1000000 + episode index")
      .field("loads", sampler.description())
      .field("manoeuvre", "startManoeuvre: 0.6 m/s (reference ramp 1 m/s^2), S-turn +-0.35 rad/s, period 2.5 s, from 1 s")
      .field("session_timeout_s", timeout)
      .field("phase_jitter_s", jitter)
      .field("seconds", wall)
      .key("noise")
      .beginArray();
  for (NoiseType t : noises) js.value(toString(t));
  js.endArray()
      .key("window")
      .beginObject()
      .field("samples", spec.samples)
      .field("bins", spec.bins)
      .field("period_s", spec.period_s)
      .field("derivative_half_window", spec.derivative_half_window)
      .field("derivative_order", spec.derivative_order)
      .endObject()
      .key("columns")
      .beginArray();
  for (const std::string& c : columns) js.value(c);
  js.endArray().endObject();
  writeTextFile(json_path, js.text(), "--out");
  std::fprintf(stderr, "make_window_dataset: %zu rows (%d incomplete windows dropped) in %.1f s (%.1f episodes/s): %s\n", n,
               incomplete, wall, episodes / wall, json_path.c_str());
  return 0;
}

}  // namespace
}  // namespace edwa

int main(int argc, char** argv) { return edwa::runTool("make_window_dataset", edwa::run, argc, argv); }
