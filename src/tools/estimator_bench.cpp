// estimator_bench: load estimation on the ODE simulator (issue 5, item 5), printing what it measures.
// For random load configurations plus those of the paper's Tables 2 and 3, under noise types 1-3,
// the SGV drives a standard start manoeuvre (accelerate to 0.6 m/s, then a gentle S-turn) and each
// method estimates from the first seconds of motion. Writes report/estimator.{json,md}.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <iostream>
#include <map>
#include <random>
#include <sstream>

#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/common/json_writer.hpp"
#include "energy_dwa_local_planner/common/text_file.hpp"
#include "energy_dwa_local_planner/common/tool_main.hpp"
#include "energy_dwa_local_planner/estimation/estimation_session.hpp"
#include "energy_dwa_local_planner/estimation/least_squares_estimator.hpp"
#include "energy_dwa_local_planner/estimation/mlp_load_estimator.hpp"
#include "energy_dwa_local_planner/estimation/mlp_window_estimator.hpp"
#include "energy_dwa_local_planner/estimation/start_manoeuvre.hpp"
#include "energy_dwa_local_planner/sim/sgv_simulator.hpp"

namespace edwa {
namespace {

struct Config {
  std::string name;
  std::string vehicle;
  std::vector<BoxLoad> loads;
};

// Random loads (issue 4's distribution): 1-5 containers, or one free mass of 5-100 kg, placed on
// the deck without overlap (containers stack where they land on each other), CoM_g within ±0.25 m.
std::vector<Config> randomConfigs(const SgvConfig& sgv, int count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const VehicleSpec& v = sgv.vehicle("table4_sgv");
  std::vector<Config> out;
  while (static_cast<int>(out.size()) < count) {
    std::vector<BoxLoad> loads;
    if (u01(rng) < 0.5) {
      const int n = 1 + static_cast<int>(u01(rng) * 5);
      for (int k = 0; k < n; ++k) {
        BoxLoad c = sgv.load("table5_container", -0.6 + 1.2 * u01(rng), -0.27 + 0.54 * u01(rng), 0.09);
        if (u01(rng) < 0.5) std::swap(c.length_m, c.width_m);
        for (const BoxLoad& o : loads)  // stack on any container it would overlap
          if (std::abs(o.x_m - c.x_m) < 0.5 * (o.length_m + c.length_m) && std::abs(o.y_m - c.y_m) < 0.5 * (o.width_m + c.width_m))
            c.z_m = std::max(c.z_m, o.z_m + 0.18);
        loads.push_back(c);
      }
    } else {
      BoxLoad b;
      b.mass_kg = 5.0 + 95.0 * u01(rng);
      b.length_m = 0.3 + 0.3 * u01(rng);
      b.width_m = 0.2 + 0.3 * u01(rng);
      b.height_m = 0.2 + 0.3 * u01(rng);
      b.x_m = (-0.825 + 0.5 * b.length_m) + (1.65 - b.length_m) * u01(rng);
      b.y_m = (-0.38 + 0.5 * b.width_m) + (0.76 - b.width_m) * u01(rng);
      b.z_m = 0.5 * b.height_m;
      loads.push_back(b);
    }
    try {
      const LoadedVehicle lv = composeLoads(v, loads);
      if (std::abs(lv.inertial.com_x_m) > 0.25 || std::abs(lv.inertial.com_y_m) > 0.25) continue;
    } catch (const InvalidInput&) {
      continue;
    }
    out.push_back({"random " + std::to_string(out.size()), "table4_sgv", loads});
  }
  return out;
}

// Table 2: the warehouse scenario's section loads (CoM_i at P). Table 3: the experiments'
// container groups (count, x cm, y cm; attempt 1 stands its 30 cm boxes sideways to fit).
std::vector<Config> paperConfigs(const SgvConfig& sgv) {
  std::vector<Config> out;
  const Scenario wh = loadScenario(scenarioPath("warehouse"), sgv);
  for (const Section& s : wh.sections) out.push_back({"table2 " + s.name, wh.vehicle, s.loads});
  struct Group { int n; double x, y; bool turned; };
  const std::vector<std::vector<Group>> attempts = {{{2, 5.5, 12, true}, {3, 34.5, 12, true}}, {{4, 30.5, -11.5, false}},
                                                    {{4, -27, 11.5, false}}, {{5, -15, -10, false}},
                                                    {{5, 5, 4, false}}, {{2, 12, -11, false}, {2, 50, -11, false}}};
  for (std::size_t a = 0; a < attempts.size(); ++a) {
    std::vector<BoxLoad> loads;
    for (const Group& g : attempts[a])
      for (int k = 0; k < g.n; ++k) {
        BoxLoad c = sgv.load("table5_container", g.x / 100.0, g.y / 100.0, 0.09 + 0.18 * k);
        if (g.turned) std::swap(c.length_m, c.width_m);
        loads.push_back(c);
      }
    out.push_back({"table3 attempt " + std::to_string(a + 1), "table4_sgv", loads});
  }
  return out;
}

struct Outcome {
  std::string config;
  std::string method;
  std::string noise;
  double true_m, true_rx, true_ry, est_m, est_rx, est_ry, std_rx, std_ry;
  bool rx_identified;
  double time_s;
  std::string quality;
};

// One simulated run; every method in `methods` estimates from the same samples (a session each).
std::vector<Outcome> runOne(const SgvConfig& sgv, const SimParams& base, const Config& c, NoiseType noise,
                            const SessionParams& session_params, const std::vector<std::string>& methods,
                            const LeastSquaresParams& ls, const MlpModel& model1, const MlpModel* window_model,
                            std::uint64_t seed) {
  SimParams p = base;
  p.lidar.enabled = false;
  p.sensors.noise = noise;
  p.seed = seed;
  const VehicleSpec& vehicle = sgv.vehicle(c.vehicle);
  SgvSimulator sim(sgv, p, vehicle, nullptr, {});
  sim.setLoads(c.loads);
  std::vector<std::unique_ptr<EstimationSession>> sessions;
  for (const std::string& m : methods) {
    std::unique_ptr<LoadEstimator> est;
    if (m == "least_squares") est = std::make_unique<LeastSquaresEstimator>(ls, vehicle, sgv.resistance);
    else if (m == "mlp_window") est = std::make_unique<MlpWindowEstimator>(MlpWindowParams{}, vehicle, *window_model);
    else est = std::make_unique<MlpLoadEstimator>(MlpEstimatorParams{}, vehicle, model1);
    sessions.push_back(std::make_unique<EstimationSession>(session_params, std::move(est)));
    sessions.back()->start();
  }
  const auto done = [&] {
    for (const auto& s : sessions)
      if (s->state() != EstimationSession::State::kDone) return false;
    return true;
  };
  const double period = 1.0 / p.control.rate_hz;
  double t0 = -1.0;
  while (!done() && sim.time() < 20.0) {
    const double t = t0 < 0 ? 0.0 : sim.time() - t0;
    sim.commandVelocity(startManoeuvre(t));
    sim.run(period);
    const MotionSample s{sim.time(), sim.odometry().velocity, sim.wheels().effort_nm};
    for (const auto& session : sessions)
      if (session->state() != EstimationSession::State::kDone) session->add(s);
    if (t0 < 0 && sessions.front()->state() == EstimationSession::State::kCollecting) t0 = sim.time();
  }
  const InertialParams& truth = sim.loadedVehicle().inertial;
  std::vector<Outcome> out;
  for (const auto& session : sessions) {
    const LoadEstimate& e = session->result();
    out.push_back({c.name, e.method, toString(noise), truth.mass_kg, truth.com_x_m, truth.com_y_m, e.inertial.mass_kg,
                   e.inertial.com_x_m, e.inertial.com_y_m, e.comXStd(), e.comYStd(), e.com_x_identified,
                   session->motionTime(), toString(e.quality)});
  }
  return out;
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const double pos = q * (v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(pos);
  return i + 1 < v.size() ? v[i] + (pos - i) * (v[i + 1] - v[i]) : v[i];
}

double smape(const std::vector<double>& est, const std::vector<double>& truth) {
  double s = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < est.size(); ++i) {
    const double d = 0.5 * (std::abs(est[i]) + std::abs(truth[i]));
    if (d > 0) s += std::abs(est[i] - truth[i]) / d, ++n;
  }
  return n ? 100.0 * s / n : NAN;
}

struct Summary {
  std::string method, noise, set;
  int n = 0;
  double rx_med_cm, rx_p95_cm, ry_med_cm, ry_p95_cm, m_med_kg, m_p95_kg, m_med_pct, m_p95_pct, smape_rx, smape_ry,
      sign_rx_pct, sign_ry_pct, time_med_s, time_p95_s, rx_identified_pct, within2sigma_pct;
};

Summary summarise(const std::vector<Outcome>& all, const std::string& method, const std::string& noise,
                  const std::function<bool(const Outcome&)>& in_set, const std::string& set) {
  Summary s;
  s.method = method, s.noise = noise, s.set = set;
  std::vector<double> erx, ery, em, emp, t, est_rx, true_rx, est_ry, true_ry;
  int sign_rx = 0, n_rx = 0, sign_ry = 0, n_ry = 0, ident = 0, within = 0;
  for (const Outcome& o : all) {
    if (o.method != method || o.noise != noise || !in_set(o)) continue;
    ++s.n;
    erx.push_back(100 * std::abs(o.est_rx - o.true_rx));
    ery.push_back(100 * std::abs(o.est_ry - o.true_ry));
    em.push_back(std::abs(o.est_m - o.true_m));
    emp.push_back(100 * std::abs(o.est_m - o.true_m) / o.true_m);
    t.push_back(o.time_s);
    est_rx.push_back(o.est_rx), true_rx.push_back(o.true_rx), est_ry.push_back(o.est_ry), true_ry.push_back(o.true_ry);
    if (std::abs(o.true_rx) > 0.02) ++n_rx, sign_rx += (o.est_rx > 0) == (o.true_rx > 0);
    if (std::abs(o.true_ry) > 0.02) ++n_ry, sign_ry += (o.est_ry > 0) == (o.true_ry > 0);
    ident += o.rx_identified;
    within += std::abs(o.est_ry - o.true_ry) <= 2 * o.std_ry && (!o.rx_identified || std::abs(o.est_rx - o.true_rx) <= 2 * o.std_rx);
  }
  s.rx_med_cm = quantile(erx, 0.5), s.rx_p95_cm = quantile(erx, 0.95);
  s.ry_med_cm = quantile(ery, 0.5), s.ry_p95_cm = quantile(ery, 0.95);
  s.m_med_kg = quantile(em, 0.5), s.m_p95_kg = quantile(em, 0.95);
  s.m_med_pct = quantile(emp, 0.5), s.m_p95_pct = quantile(emp, 0.95);
  s.smape_rx = smape(est_rx, true_rx), s.smape_ry = smape(est_ry, true_ry);
  s.sign_rx_pct = n_rx ? 100.0 * sign_rx / n_rx : NAN, s.sign_ry_pct = n_ry ? 100.0 * sign_ry / n_ry : NAN;
  s.time_med_s = quantile(t, 0.5), s.time_p95_s = quantile(t, 0.95);
  s.rx_identified_pct = s.n ? 100.0 * ident / s.n : NAN;
  s.within2sigma_pct = s.n ? 100.0 * within / s.n : NAN;
  return s;
}

int run(int argc, char** argv) {
  std::string out_dir = std::string(EDWA_SOURCE_DIR) + "/report";
  int configs = 200;
  double timeout = 3.0;
  std::vector<std::string> methods = {"least_squares", "mlp", "mlp_window"};
  std::string model1_path = defaultModelPath("model1_paper.json");
  std::string window_path = defaultModelPath("model1_window.json");
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--out-dir" && i + 1 < argc) out_dir = argv[++i];
    else if (a == "--configs" && i + 1 < argc) configs = std::atoi(argv[++i]);
    else if (a == "--timeout" && i + 1 < argc) timeout = std::atof(argv[++i]);
    else if (a == "--methods" && i + 1 < argc) {
      methods.clear();
      std::stringstream list(argv[++i]);
      for (std::string m; std::getline(list, m, ',');) {
        if (m != "least_squares" && m != "mlp" && m != "mlp_window")
          throw InvalidInput("--methods", "'" + m + "'", "least_squares, mlp and/or mlp_window");
        methods.push_back(m);
      }
      if (methods.empty()) throw InvalidInput("--methods", "''", "least_squares, mlp and/or mlp_window");
    } else if (a == "--model1" && i + 1 < argc) model1_path = argv[++i];
    else if (a == "--window-model" && i + 1 < argc) window_path = argv[++i];
    else if (a == "-h" || a == "--help") {
      std::cout << "usage: estimator_bench [--configs N] [--timeout S] [--methods LIST] [--model1 FILE] [--window-model FILE]\n"
                   "                       [--out-dir DIR]\n"
                   "  --configs  random load configurations (default 200), plus Tables 2 and 3\n"
                   "  --timeout  seconds of motion each estimate may use (default 3)\n"
                   "  --methods  comma-separated: least_squares, mlp, mlp_window (default all, on the same runs)\n"
                   "  --model1   model 1 file for mlp (default: the package's models/model1_paper.json)\n"
                   "  --window-model  windowed model 1 for mlp_window (default: models/model1_window.json)\n"
                   "  --out-dir  where estimator.json/.md go (default: the package's report/)\n";
      return 0;
    } else throw InvalidInput("argument", "'" + a + "'",
                              "--configs N, --timeout S, --methods LIST, --model1 FILE, --window-model FILE, --out-dir DIR or --help");
  }
  if (configs < 1) throw InvalidInput("--configs", std::to_string(configs), ">= 1");
  requirePositive(timeout, "--timeout");
  const SgvConfig sgv = loadSgvConfig(defaultSgvConfigPath());
  const SimParams sim = loadSimParams(defaultSimConfigPath());
  std::vector<Config> all = randomConfigs(sgv, configs, 2022);
  const std::vector<Config> paper = paperConfigs(sgv);
  all.insert(all.end(), paper.begin(), paper.end());
  SessionParams session;
  session.timeout_s = timeout;
  const LeastSquaresParams ls;
  const MlpModel model1 = MlpModel::load(model1_path);
  const bool with_window = std::find(methods.begin(), methods.end(), "mlp_window") != methods.end();
  const std::unique_ptr<MlpModel> window_model = with_window ? std::make_unique<MlpModel>(MlpModel::load(window_path)) : nullptr;

  std::vector<Outcome> outcomes;
  const auto start = std::chrono::steady_clock::now();
  for (NoiseType noise : {NoiseType::kType1, NoiseType::kType2, NoiseType::kType3, NoiseType::kStress}) {
    std::fprintf(stderr, "noise %s: ", toString(noise).c_str());
    for (std::size_t i = 0; i < all.size(); ++i) {
      for (Outcome& o : runOne(sgv, sim, all[i], noise, session, methods, ls, model1, window_model.get(), 1000 + i)) outcomes.push_back(o);
      if (i % 20 == 0) std::fprintf(stderr, ".");
    }
    std::fprintf(stderr, "\n");
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  std::vector<Summary> sums;
  for (const std::string& method : methods)
    for (const char* noise : {"1", "2", "3", "stress"}) {
      sums.push_back(summarise(outcomes, method, noise, [](const Outcome&) { return true; }, "all"));
      sums.push_back(summarise(outcomes, method, noise, [](const Outcome& o) { return o.config.rfind("table", 0) == 0; }, "paper"));
    }
  std::ostringstream md;
  md.setf(std::ios::fixed);
  md.precision(2);
  md << "# Load estimation benchmark (`estimator_bench`)\n\n"
     << configs << " random load configurations plus the paper's Tables 2 and 3 (" << paper.size()
     << "), each under noise types 1, 2, 3 and stress (DESIGN.md §6), on the ODE simulator with the ASMC. Standard "
        "start manoeuvre: 0.6 m/s (reference ramp 1 m/s²), a gentle S-turn (±0.35 rad/s, 2.5 s period) from 1 s. "
        "Each estimate uses at most " << timeout << " s of motion. " << outcomes.size() << " runs in " << wall << " s.\n\n"
     << "| method | noise | set | n | r_x err median / p95 cm | r_y err median / p95 cm | mass err median / p95 kg (%) | "
        "SMAPE r_x / r_y % | sign right r_x / r_y % | r_x identified % | within 2σ % | time median / p95 s |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const Summary& s : sums)
    md << "| " << s.method << " | " << s.noise << " | " << s.set << " | " << s.n << " | " << s.rx_med_cm << " / " << s.rx_p95_cm
       << " | " << s.ry_med_cm << " / " << s.ry_p95_cm << " | " << s.m_med_kg << " / " << s.m_p95_kg << " (" << s.m_med_pct
       << " / " << s.m_p95_pct << ") | " << s.smape_rx << " / " << s.smape_ry << " | " << s.sign_rx_pct << " / "
       << s.sign_ry_pct << " | " << s.rx_identified_pct << " | " << s.within2sigma_pct << " | " << s.time_med_s << " / "
       << s.time_p95_s << " |\n";
  md << "\nPaper (MLP, model 1): SMAPE r_x / r_y 13 / 14.2 % in simulation (Table 2), 19.5-26 / 18.3-23.6 % in "
        "experiments (Table 3). Goals for `least_squares` at noise type 1: CoM error ≤ 1 cm median, ≤ 2 cm p95, "
        "mass within 2 %, from ≤ 3 s of motion, sign always right when |r| > 2 cm.\n\n"
     << "`mlp` is model 1 (`" << model1.name() << "`, " << model1.inputCount() << " inputs)"
     << " averaged over the moving samples of the window, as the paper does; model 1 does not estimate the mass, so "
        "its mass column is the unloaded vehicle's mass against the truth (what the planner would get), not an estimate.\n\n";
  if (window_model)
    md << "`mlp_window` is the windowed model 1 (`" << window_model->name() << "`, " << window_model->inputCount()
       << " inputs: v, ω, v̇, ω̇, τ_r, τ_l averaged in " << window_model->window().bins << " bins over the first "
       << window_model->window().samples << " samples of motion) evaluated once on that window; it outputs the mass too. "
          "It was trained on ODE-simulator runs of this manoeuvre with other loads (LoadSampler) and other seeds "
          "(scripts/make_window_model.py, models/README.md).\n\n";
  md << "Per paper configuration (noise type 1):\n\n| configuration | method | true m kg | r_x cm | r_y cm | est m kg | r_x cm | r_y cm |\n|---|---|---|---|---|---|---|---|\n";
  for (const Outcome& o : outcomes)
    if (o.noise == "1" && o.config.rfind("table", 0) == 0)
      md << "| " << o.config << " | " << o.method << " | " << o.true_m << " | " << 100 * o.true_rx << " | " << 100 * o.true_ry << " | " << o.est_m
         << " | " << 100 * o.est_rx << " | " << 100 * o.est_ry << " |\n";
  JsonWriter js;
  js.beginObject()
      .field("configs", all.size())
      .field("timeout_s", timeout)
      .field("wall_s", wall)
      .key("summary")
      .beginArray();
  for (const Summary& s : sums)
    js.beginObject()
        .field("method", s.method)
        .field("noise", s.noise)
        .field("set", s.set)
        .field("n", s.n)
        .field("rx_err_median_cm", s.rx_med_cm)
        .field("rx_err_p95_cm", s.rx_p95_cm)
        .field("ry_err_median_cm", s.ry_med_cm)
        .field("ry_err_p95_cm", s.ry_p95_cm)
        .field("mass_err_median_kg", s.m_med_kg)
        .field("mass_err_p95_kg", s.m_p95_kg)
        .field("mass_err_median_pct", s.m_med_pct)
        .field("mass_err_p95_pct", s.m_p95_pct)
        .field("smape_rx_pct", s.smape_rx)
        .field("smape_ry_pct", s.smape_ry)
        .field("sign_rx_pct", s.sign_rx_pct)
        .field("sign_ry_pct", s.sign_ry_pct)
        .field("rx_identified_pct", s.rx_identified_pct)
        .field("within_2sigma_pct", s.within2sigma_pct)
        .field("time_median_s", s.time_med_s)
        .field("time_p95_s", s.time_p95_s)
        .endObject();
  js.endArray().endObject();
  std::cout << md.str();
  writeTextFile(out_dir + "/estimator.md", md.str(), "--out-dir");
  writeTextFile(out_dir + "/estimator.json", js.text(), "--out-dir");
  std::fprintf(stderr, "wrote %s/estimator.{json,md}\n", out_dir.c_str());
  return 0;
}

}  // namespace
}  // namespace edwa

int main(int argc, char** argv) { return edwa::runTool("estimator_bench", edwa::run, argc, argv); }
