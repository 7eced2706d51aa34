// make_dataset: generates a learning dataset (DESIGN.md §6, paper Fig. 6) from the `model` source
// (eq. 6 + resistance + the adaptive sliding-mode controller) or the `sim` source (the ODE
// simulator), and writes it once per requested noise type as <out>_noise<T>.bin + .json.
// The clean episodes are generated once; each noise type adds its own noise to them.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/common/job_runner.hpp"
#include "energy_dwa_local_planner/common/noise_type.hpp"
#include "energy_dwa_local_planner/learning/dataset_builder.hpp"
#include "energy_dwa_local_planner/learning/dataset_file.hpp"
#include "energy_dwa_local_planner/learning/episode_generator.hpp"
#include "energy_dwa_local_planner/learning/model_source.hpp"
#include "energy_dwa_local_planner/learning/sim_source.hpp"
#include "energy_dwa_local_planner/sgv_config.hpp"
#include "energy_dwa_local_planner/sim/sim_params.hpp"

namespace {

void usage() {
  std::cout <<
      "usage: make_dataset --out PREFIX [options]\n"
      "Generates a dataset and writes PREFIX_noise<T>.bin (columns) and PREFIX_noise<T>.json (sidecar)\n"
      "for each noise type T.\n"
      "  --source model|sim     model: eq. 6 + resistance + ASMC controller (default); sim: ODE simulator\n"
      "  --samples N            samples at the controller rate (default 100000)\n"
      "  --noise LIST           comma-separated noise types: none,1,2,3,stress (default 1)\n"
      "  --seed S               random seed (default 1)\n"
      "  --min-duration S       shortest episode, s (default 10)\n"
      "  --max-duration S       longest episode, s (default 30)\n"
      "  --accel-half-window H  derivative filter: 2H velocities per acceleration (default 3)\n"
      "  --accel-degree D       derivative filter: polynomial degree (default 2)\n"
      "  --vehicle NAME         vehicle preset of the SGV config (default: its default_vehicle)\n"
      "  --sgv-config FILE      default: the package's config/sgv.yaml\n"
      "  --sim-config FILE      default: the package's config/sim.yaml\n"
      "  -j, --jobs N           episodes run at once, each in a child process (default: the hardware threads,\n"
      "                         here " + std::to_string(edwa::defaultJobCount()) + "); the same dataset whatever N\n"
      "  --quiet                no progress lines\n";
}

std::vector<std::string> split(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

double toNumber(const std::string& text, const std::string& flag) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0') throw edwa::InvalidInput(flag, "'" + text + "'", "a number");
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  std::string source_name = "model", out_prefix, noise_list = "1", vehicle_name;
  std::string sgv_path = edwa::defaultSgvConfigPath(), sim_path = edwa::defaultSimConfigPath();
  edwa::GeneratorParams gen;
  int half_window = 3, degree = 2;
  bool quiet = false;
  gen.jobs = edwa::defaultJobCount();
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string arg = argv[i];
      const auto value = [&]() -> std::string {
        if (i + 1 >= argc) throw edwa::InvalidInput(arg, "missing", "a value after " + arg);
        return argv[++i];
      };
      if (arg == "-h" || arg == "--help") { usage(); return 0; }
      else if (arg == "--source") source_name = value();
      else if (arg == "--samples") gen.samples = static_cast<std::size_t>(toNumber(value(), arg));
      else if (arg == "--noise") noise_list = value();
      else if (arg == "--seed") gen.seed = static_cast<std::uint64_t>(toNumber(value(), arg));
      else if (arg == "--min-duration") gen.min_duration_s = toNumber(value(), arg);
      else if (arg == "--max-duration") gen.max_duration_s = toNumber(value(), arg);
      else if (arg == "--accel-half-window") half_window = static_cast<int>(toNumber(value(), arg));
      else if (arg == "--accel-degree") degree = static_cast<int>(toNumber(value(), arg));
      else if (arg == "--vehicle") vehicle_name = value();
      else if (arg == "--sgv-config") sgv_path = value();
      else if (arg == "--sim-config") sim_path = value();
      else if (arg == "--out") out_prefix = value();
      else if (arg == "--quiet") quiet = true;
      else if (arg == "-j" || arg == "--jobs") gen.jobs = static_cast<int>(toNumber(value(), arg));
      else throw edwa::InvalidInput("argument", "'" + arg + "'", "an option of make_dataset --help");
    }
    if (out_prefix.empty()) throw edwa::InvalidInput("--out", "missing", "an output prefix, e.g. .build/data/sim");
    if (source_name != "model" && source_name != "sim")
      throw edwa::InvalidInput("--source", "'" + source_name + "'", "model or sim");
    std::vector<edwa::NoiseType> noises;
    for (const std::string& n : split(noise_list)) noises.push_back(edwa::parseNoiseType(n, "--noise"));
    if (noises.empty()) throw edwa::InvalidInput("--noise", "'" + noise_list + "'", "at least one noise type");

    const edwa::SgvConfig sgv = edwa::loadSgvConfig(sgv_path);
    const edwa::SimParams sim = edwa::loadSimParams(sim_path);
    const edwa::VehicleSpec& vehicle = sgv.vehicle(vehicle_name);
    const edwa::LoadSampler loads(vehicle, sgv.load_presets.at("table5_container"), edwa::LoadSamplerParams{});
    const edwa::IntervalDerivative derivative(half_window, degree, 1.0 / sim.control.rate_hz);
    std::unique_ptr<edwa::EpisodeSource> source;
    if (source_name == "model") source = std::make_unique<edwa::ModelSource>(sgv, sim, vehicle);
    else source = std::make_unique<edwa::SimSource>(sgv, sim, vehicle);

    const auto t0 = std::chrono::steady_clock::now();
    auto last = t0;
    const auto progress = [&](std::size_t episodes, std::size_t samples) {
      const auto now = std::chrono::steady_clock::now();
      const bool done = samples >= gen.samples;
      if (quiet || (!done && std::chrono::duration<double>(now - last).count() < 2.0)) return;
      last = now;
      const double el = std::chrono::duration<double>(now - t0).count();
      const double rate = samples / std::max(el, 1e-9);
      std::fprintf(stderr, "make_dataset: %s source: %zu episodes, %zu/%zu samples (%.0f %%), %.1f s, %.0f samples/s, eta %.0f s\n",
                   source->name(), episodes, samples, gen.samples, 100.0 * samples / gen.samples, el, rate,
                   (gen.samples - samples) / std::max(rate, 1e-9));
    };
    edwa::GeneratorStats stats;
    const std::vector<edwa::EpisodeTrace> episodes = edwa::generateEpisodes(*source, loads, gen, progress, &stats);
    const double rate = stats.samples / std::max(stats.seconds, 1e-9);
    if (!quiet)
      std::fprintf(stderr, "make_dataset: generated %zu samples in %zu episodes in %.2f s: %.0f samples/s (%s source, -j %d); "
                   "%zu episodes ended at a wheel slip (%zu of them redrawn as too short)\n",
                   stats.samples, stats.episodes, stats.seconds, rate, source->name(), gen.jobs, stats.slip_cut_episodes,
                   stats.dropped_short_episodes);

    double m_lo = 1e9, m_hi = -1e9, rx_lo = 1e9, rx_hi = -1e9, ry_lo = 1e9, ry_hi = -1e9;
    std::size_t kinds[3] = {0, 0, 0};
    for (const edwa::EpisodeTrace& e : episodes) {
      const edwa::InertialParams& p = e.load.loaded.inertial;
      m_lo = std::min(m_lo, p.mass_kg), m_hi = std::max(m_hi, p.mass_kg);
      rx_lo = std::min(rx_lo, p.com_x_m), rx_hi = std::max(rx_hi, p.com_x_m);
      ry_lo = std::min(ry_lo, p.com_y_m), ry_hi = std::max(ry_hi, p.com_y_m);
      ++kinds[e.load.kind == "containers" ? 0 : (e.load.kind == "free" ? 1 : 2)];
    }
    for (const edwa::NoiseType noise : noises) {
      const auto w0 = std::chrono::steady_clock::now();
      edwa::NoiseLevels lv;
      const edwa::Dataset data = edwa::buildDataset(episodes, noise, gen.seed, derivative, &lv);
      const std::string prefix = out_prefix + "_noise" + edwa::toString(noise);
      const auto extra = [&](edwa::JsonWriter& j) {
        j.key("source").beginObject().field("name", source->name()).field("description", source->description()).endObject();
        j.field("seed", gen.seed);
        j.field("sample_rate_hz", source->rateHz());
        j.key("noise").beginObject();
        j.field("type", edwa::toString(noise)).field("definition", edwa::noiseDefinition(noise));
        j.field("velocity_fraction", lv.fractions.velocity).field("torque_fraction", lv.fractions.torque);
        j.field("noised_signals", "v, omega (velocity fraction); tau_r, tau_l (torque fraction); accelerations are "
                                  "derived from the noisy v, omega; r_x, r_y, m, i_z are ground truth");
        j.key("signal_std").beginObject().field("v", lv.v_std).field("omega", lv.omega_std)
            .field("tau_r", lv.tau_r_std).field("tau_l", lv.tau_l_std).endObject();
        j.key("sigma").beginObject().field("v", lv.v_sigma).field("omega", lv.omega_sigma)
            .field("tau_r", lv.tau_r_sigma).field("tau_l", lv.tau_l_sigma).endObject();
        j.endObject();
        j.key("derivative_filter").beginObject().field("description", derivative.description())
            .field("half_window", derivative.halfWindow()).field("degree", derivative.degree())
            .field("dt_s", derivative.dt()).endObject();
        j.key("episodes_info").beginObject().field("min_duration_s", gen.min_duration_s)
            .field("max_duration_s", gen.max_duration_s)
            .field("sample_alignment", "sample k: v, omega read by the controller at tick t_k; tau the torque it "
                                       "applied over [t_k, t_k + dt); accelerations at t_k + dt/2")
            .endObject();
        j.key("loads").beginObject().field("description", loads.description())
            .field("containers_episodes", static_cast<std::uint64_t>(kinds[0]))
            .field("free_mass_episodes", static_cast<std::uint64_t>(kinds[1]))
            .field("unloaded_episodes", static_cast<std::uint64_t>(kinds[2]))
            .field("mass_kg_range", std::to_string(m_lo).substr(0, 6) + " .. " + std::to_string(m_hi).substr(0, 6))
            .field("r_x_m_range", std::to_string(rx_lo).substr(0, 6) + " .. " + std::to_string(rx_hi).substr(0, 6))
            .field("r_y_m_range", std::to_string(ry_lo).substr(0, 6) + " .. " + std::to_string(ry_hi).substr(0, 6))
            .endObject();
        j.key("profiles").beginObject().field("description", edwa::describeProfiles(gen.profile)).endObject();
        j.key("config").beginObject().field("sgv", sgv_path).field("sim", sim_path)
            .field("vehicle", vehicle.name).endObject();
        j.key("generation").beginObject().field("seconds", stats.seconds)
            .field("samples_per_second", rate).field("failed_episodes", static_cast<std::uint64_t>(stats.failed_episodes))
            .field("wheel_slip_cut_episodes", static_cast<std::uint64_t>(stats.slip_cut_episodes))
            .field("wheel_slip_dropped_episodes", static_cast<std::uint64_t>(stats.dropped_short_episodes))
            .field("wheel_slip_note", "sim source: an episode ends at the first wheel slip (samples before it are "
                                      "kept; episodes left shorter than 2 s are redrawn), see sim_source.hpp")
            .field("jobs", gen.jobs).field("tool", "make_dataset").endObject();
      };
      const edwa::DatasetFiles files = edwa::writeDataset(prefix, data, extra);
      if (!quiet)
        std::fprintf(stderr, "make_dataset: noise %s: wrote %s (%.1f MB, sha256 %.12s…) and %s in %.2f s\n",
                     edwa::toString(noise).c_str(), files.bin_path.c_str(), files.bytes / 1e6, files.sha256.c_str(),
                     files.json_path.c_str(),
                     std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count());
    }
  } catch (const std::exception& err) {
    std::cerr << "make_dataset: " << err.what() << "\n";
    return 1;
  }
  return 0;
}
