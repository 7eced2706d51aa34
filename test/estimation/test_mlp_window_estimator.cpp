// MlpWindowEstimator (issue 17 item 2, method mlp_window): model 1 on a fixed window of samples.
// The window's inputs (MotionWindow) on signals whose bin means and derivatives are known; the
// estimator against the model evaluated by hand on those inputs; its errors; the shipped model on
// the ODE simulator with loads it was not trained on, and its dataset's hash.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <functional>
#include <algorithm>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "../learning/mlp_test_models.hpp"
#include "../support/dataset_probe.hpp"
#include "../support/test_config.hpp"
#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/common/sha256.hpp"
#include "energy_dwa_local_planner/dynamics/load_composition.hpp"
#include "energy_dwa_local_planner/estimation/estimation_session.hpp"
#include "energy_dwa_local_planner/estimation/mlp_window_estimator.hpp"
#include "energy_dwa_local_planner/estimation/motion_window.hpp"
#include "energy_dwa_local_planner/estimation/start_manoeuvre.hpp"
#include "energy_dwa_local_planner/sim/sgv_simulator.hpp"

namespace edwa {
namespace {

const SgvConfig& cfg() { return test::shippedConfig(); }
const VehicleSpec& sgv() { return cfg().vehicle("table4_sgv"); }

// 18 samples, half window 2: samples 3..14 usable, 3 bins of 4.
test::TestModelSpec windowSpec(const std::string& period = "0.02") {
  test::TestModelSpec spec;
  spec.task = "com";
  spec.inputs.clear();
  for (const char* f : {"v", "omega", "v_dot", "omega_dot", "tau_r", "tau_l"})
    for (int b = 0; b < 3; ++b) spec.inputs.push_back(std::string(f) + "[" + std::to_string(b) + "]");
  spec.outputs = {"r_x", "r_y", "m"};
  spec.hidden = {8};
  spec.window = R"({"samples": 18, "bins": 3, "period_s": )" + period +
                R"(, "derivative_half_window": 2, "derivative_order": 2, "residual_std": [0.01, 0.002, 1.5]})";
  return spec;
}

// Linear signals: v = 0.5 t, omega = 0.1 + 0.2 t, tau_r = 3 + t, tau_l = -2 t (t = 0.02 k).
MotionSample ramp(int k) {
  const double t = 0.02 * k;
  return {t, {0.5 * t, 0.1 + 0.2 * t}, {3 + t, -2 * t}};
}

TEST(MotionWindow, BinsTheFilteredSamplesOfTheWindow) {
  const MlpModel model = MlpModel::parse(test::modelJson(windowSpec()), "window.json");
  MotionWindow w(model.window());
  for (int k = 0; k < 17; ++k) EXPECT_FALSE(w.add(ramp(k)));
  EXPECT_FALSE(w.full());
  EXPECT_TRUE(w.add(ramp(17)));
  EXPECT_TRUE(w.full());
  EXPECT_TRUE(w.add(ramp(18))) << "later samples are ignored";
  EXPECT_EQ(w.count(), 18);
  for (int b = 0; b < 3; ++b) {
    const double t = 0.02 * (3 + 4 * b + 1.5);  // the bin's mean time: samples 3+4b .. 6+4b
    EXPECT_NEAR(w.binned()(MotionWindow::kV, b), 0.5 * t, 1e-12);
    EXPECT_NEAR(w.binned()(MotionWindow::kOmega, b), 0.1 + 0.2 * t, 1e-12);
    EXPECT_NEAR(w.binned()(MotionWindow::kVDot, b), 0.5, 1e-9);  // exact on a linear signal
    EXPECT_NEAR(w.binned()(MotionWindow::kOmegaDot, b), 0.2, 1e-9);
    EXPECT_NEAR(w.binned()(MotionWindow::kTauR, b), 3 + t, 1e-12);
    EXPECT_NEAR(w.binned()(MotionWindow::kTauL, b), -2 * t, 1e-12);
  }
  EXPECT_EQ(w.turning(0.1), 17) << "omega > 0.1 rad/s from the second sample";
  w.reset();
  EXPECT_EQ(w.count(), 0);
  EXPECT_EQ(MotionWindow::signalIndex("tau_l"), MotionWindow::kTauL);
  EXPECT_EQ(MotionWindow::signalIndex("m"), -1);
}

TEST(MlpWindowEstimator, EvaluatesTheModelOnceOnTheFullWindow) {
  const MlpModel model = MlpModel::parse(test::modelJson(windowSpec()), "window.json");
  MlpWindowEstimator est(MlpWindowParams{}, sgv(), model);
  EXPECT_STREQ(est.method(), "mlp_window");
  for (int k = 0; k < 17; ++k) est.add(ramp(k));
  EXPECT_FALSE(est.converged());
  LoadEstimate early = est.estimate();
  EXPECT_EQ(early.outcome, EstimateOutcome::kTooLittleData);
  EXPECT_EQ(early.quality, EstimateQuality::kBad);
  EXPECT_NE(early.status.find("17 of 18"), std::string::npos) << early.status;
  est.add(ramp(17));
  ASSERT_TRUE(est.converged());
  // The model by hand, in double precision, on the window's inputs.
  MotionWindow w(model.window());
  for (int k = 0; k < 18; ++k) w.add(ramp(k));
  Eigen::MatrixXd x(model.inputCount(), 1);
  for (int i = 0; i < model.inputCount(); ++i)
    x(i, 0) = w.binned()(MotionWindow::signalIndex(model.inputs()[i].signal), model.inputs()[i].bin);
  const Eigen::MatrixXd y = test::referenceOutputs(model, x);
  const LoadEstimate e = est.estimate();
  EXPECT_EQ(e.outcome, EstimateOutcome::kEstimated);
  EXPECT_EQ(e.quality, EstimateQuality::kWeak);
  const double half_l = 0.5 * sgv().body_length_m, half_w = 0.5 * sgv().body_width_m;
  EXPECT_NEAR(e.inertial.com_x_m, std::clamp(y(0, 0), -half_l, half_l), 1e-5 * (1 + std::abs(y(0, 0))));
  EXPECT_NEAR(e.inertial.com_y_m, std::clamp(y(1, 0), -half_w, half_w), 1e-5 * (1 + std::abs(y(1, 0))));
  EXPECT_NEAR(e.inertial.mass_kg, std::max(y(2, 0), sgv().own.mass_kg), 1e-5 * (1 + std::abs(y(2, 0))));
  EXPECT_NEAR(e.comXStd(), 0.01, 1e-7);
  EXPECT_NEAR(e.comYStd(), 0.002, 1e-7);
  EXPECT_NEAR(e.massStd(), 1.5, 1e-6);
  EXPECT_EQ(e.samples, 18);
  EXPECT_NEAR(e.window_s, 18 * 0.02, 1e-12);
  est.add(ramp(18));  // ignored once evaluated
  EXPECT_DOUBLE_EQ(est.estimate().inertial.com_x_m, e.inertial.com_x_m);
  est.reset();
  EXPECT_FALSE(est.converged());
  EXPECT_EQ(est.samples(), 0);
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InvalidInput& err) {
    return err.what();
  }
  return "";
}

// An estimate started after the motion had begun (a load change handled late) sees another
// manoeuvre than the model was trained on: no estimate, and the status says why.
TEST(MlpWindowEstimator, GivesNoEstimateWhenTheMotionsStartWasMissed) {
  const MlpModel model = MlpModel::parse(test::modelJson(windowSpec()), "window.json");
  MlpWindowEstimator est(MlpWindowParams{}, sgv(), model);
  MotionSample moving = ramp(0);
  moving.velocity.v_mps = 0.386;
  est.add(moving);
  EXPECT_TRUE(est.converged());  // the session ends now, not after a useless window
  const LoadEstimate e = est.estimate();
  EXPECT_EQ(e.outcome, EstimateOutcome::kTooLittleData);
  EXPECT_EQ(e.quality, EstimateQuality::kBad);
  EXPECT_NE(e.status.find("start was missed (first sample at |v| 0.386 m/s, above max_start_speed_mps 0.100)"),
            std::string::npos) << e.status;
  est.reset();  // a new session from standstill estimates again
  for (int k = 0; k < 18; ++k) est.add(ramp(k));
  EXPECT_EQ(est.estimate().outcome, EstimateOutcome::kEstimated);
  MlpWindowParams bad;
  bad.max_start_speed_mps = 0.0;
  EXPECT_NE(errorOf([&] { MlpWindowEstimator(bad, sgv(), model); }).find("max_start_speed_mps"), std::string::npos);
}


TEST(MlpWindowEstimator, RefusesModelsItCannotFeedWithTheFieldNamed) {
  const MlpModel other_period = MlpModel::parse(test::modelJson(windowSpec("0.01")), "window100hz.json");
  std::string m = errorOf([&] { MlpWindowEstimator(MlpWindowParams{}, sgv(), other_period); });
  EXPECT_NE(m.find("sample_period_s"), std::string::npos) << m;
  EXPECT_NE(m.find("0.01"), std::string::npos) << m;

  test::TestModelSpec per_sample;
  per_sample.task = "com";
  per_sample.inputs = {"v", "omega", "tau_r", "tau_l"};
  per_sample.outputs = {"r_x", "r_y"};
  const MlpModel flat = MlpModel::parse(test::modelJson(per_sample), "model1.json");
  m = errorOf([&] { MlpWindowEstimator(MlpWindowParams{}, sgv(), flat); });
  EXPECT_NE(m.find("model1.json: window"), std::string::npos) << m;
  EXPECT_NE(m.find("method mlp"), std::string::npos) << m;

  test::TestModelSpec with_mass = windowSpec();
  with_mass.inputs.push_back("m[0]");
  const MlpModel mass_in = MlpModel::parse(test::modelJson(with_mass), "mass.json");
  m = errorOf([&] { MlpWindowEstimator(MlpWindowParams{}, sgv(), mass_in); });
  EXPECT_NE(m.find("'m[0]'"), std::string::npos) << m;

  test::TestModelSpec torque = windowSpec();
  torque.task = "torque";
  const MlpModel torque_model = MlpModel::parse(test::modelJson(torque), "torque.json");
  m = errorOf([&] { MlpWindowEstimator(MlpWindowParams{}, sgv(), torque_model); });
  EXPECT_NE(m.find("task"), std::string::npos) << m;

  MlpWindowParams bad;
  bad.sample_period_s = 0;
  m = errorOf([&] { MlpWindowEstimator(bad, sgv(), MlpModel::parse(test::modelJson(windowSpec()), "w.json")); });
  EXPECT_NE(m.find("sample_period_s"), std::string::npos) << m;
  m = errorOf([&] { MlpWindowEstimator(MlpWindowParams{"/nonexistent/window.json"}, sgv()); });
  EXPECT_NE(m.find("/nonexistent/window.json"), std::string::npos) << m;
}

// The shipped model on the ODE simulator with the ASMC, noise type 1, the standard start manoeuvre
// through an EstimationSession (timeout 3 s) as estimator_bench runs it: three of the paper's
// Table 3 container groups (not LoadSampler draws) and seeds the training did not use; with the
// manoeuvre's clock starting at the first moving sample (as in estimator_bench) and 0.1 s before
// it (as when a client starts the manoeuvre: the S-turn comes earlier in the window). Bounds:
// 1.5 cm, 0.5 cm, 2 kg, against estimator_bench's p95 for mlp_window at noise 1 of 0.83 cm,
// 0.17 cm, 0.58 kg (least squares: 1.67 cm, 0.30 cm, 1.56 kg; the per-sample mlp: 19 cm r_x).
TEST(MlpWindowEstimator, TheShippedModelFindsTable3LoadsOnTheSimulator) {
  const SgvConfig& sgv_cfg = cfg();
  SimParams p = loadSimParams(defaultSimConfigPath());
  p.lidar.enabled = false;
  p.sensors.noise = NoiseType::kType1;
  struct Group { int n; double x_cm, y_cm; };
  const std::vector<Group> groups = {{4, 30.5, -11.5}, {4, -27, 11.5}, {5, -15, -10}};
  const MlpModel model = MlpModel::load(test::sourcePath("models/model1_window.json"));
  for (const double phase : {0.0, 0.1})
  for (std::size_t g = 0; g < groups.size(); ++g) {
    std::vector<BoxLoad> loads;
    for (int k = 0; k < groups[g].n; ++k)
      loads.push_back(sgv_cfg.load("table5_container", groups[g].x_cm / 100, groups[g].y_cm / 100, 0.09 + 0.18 * k));
    p.seed = 77 + g;
    SgvSimulator sim(sgv_cfg, p, sgv(), nullptr, {});
    sim.setLoads(loads);
    SessionParams sp;
    sp.timeout_s = 3.0;
    EstimationSession session(sp, std::make_unique<MlpWindowEstimator>(MlpWindowParams{}, sgv(), model));
    session.start();
    double t0 = -1;
    while (session.state() != EstimationSession::State::kDone && sim.time() < 20.0) {
      sim.commandVelocity(startManoeuvre(t0 < 0 ? 0.0 : sim.time() - t0 + phase));
      sim.run(0.02);
      session.add({sim.time(), sim.odometry().velocity, sim.wheels().effort_nm});
      if (t0 < 0 && session.state() == EstimationSession::State::kCollecting) t0 = sim.time();
    }
    const InertialParams& truth = sim.loadedVehicle().inertial;
    const LoadEstimate& e = session.result();
    std::printf("phase %.2f s, %d containers at (%.1f, %.1f) cm: true m %.1f kg, r %.2f, %.2f cm; mlp_window m %.1f kg, r %.2f, %.2f cm "
                "after %.2f s\n", phase, groups[g].n, groups[g].x_cm, groups[g].y_cm, truth.mass_kg, 100 * truth.com_x_m,
                100 * truth.com_y_m, e.inertial.mass_kg, 100 * e.inertial.com_x_m, 100 * e.inertial.com_y_m,
                session.motionTime());
    ASSERT_EQ(e.outcome, EstimateOutcome::kEstimated) << e.status;
    EXPECT_EQ(e.method, "mlp_window");
    EXPECT_NEAR(session.motionTime(), 134 * 0.02, 1e-6) << "the window: 135 samples from the first moving one";
    EXPECT_NEAR(e.inertial.com_x_m, truth.com_x_m, 0.015) << "r_x";
    EXPECT_NEAR(e.inertial.com_y_m, truth.com_y_m, 0.005) << "r_y";
    EXPECT_NEAR(e.inertial.mass_kg, truth.mass_kg, 2.0) << "mass";
    EXPECT_TRUE(e.com_x_identified);
  }
}

// The shipped model (models/model1_window.json) and its dataset: the model, its metrics and its
// golden vectors name the same data; that hash is the one of the dataset parts listed in the
// metrics; and the generator in this tree regenerates the probe (the first episodes of part 00)
// with the SHA-256 recorded when the model was trained (scripts/make_window_model.py).
TEST(MlpWindowModel, TheShippedModelsDatasetHashesAgreeAndItsProbeRegenerates) {
  const MlpModel model = MlpModel::load(test::sourcePath("models/model1_window.json"));
  const YAML::Node metrics = YAML::LoadFile(test::sourcePath("models/model1_window.metrics.json"));
  const YAML::Node golden = YAML::LoadFile(test::sourcePath("test/data/golden_model1_window.json"));
  const std::string hash = model.training().data_hash;
  ASSERT_EQ(hash.rfind("sha256:", 0), 0u) << hash;
  EXPECT_EQ(hash.size(), 7u + 64u) << hash;
  EXPECT_EQ(metrics["data_hash"].as<std::string>(), hash);
  EXPECT_EQ(golden["data_hash"].as<std::string>(), hash);
  // The hash of several parts is the SHA-256 of their "sha256:<hex>" names, concatenated in order.
  std::string names;
  for (const YAML::Node& part : metrics["parts"]) names += "sha256:" + part["sha256"].as<std::string>();
  ASSERT_FALSE(names.empty());
  EXPECT_EQ(metrics["parts"].size() == 1 ? names : "sha256:" + sha256Hex(names.data(), names.size()), hash);

  const YAML::Node probe = metrics["probe"];
  const YAML::Node side = test::regenerateProbe(EDWA_MAKE_WINDOW_DATASET, probe["command"].as<std::string>(), "",
                                                EDWA_PROBE_DIR, "probe.json");
  EXPECT_EQ(side["sha256"].as<std::string>(), probe["sha256"].as<std::string>())
      << "make_window_dataset no longer generates the data model1_window was trained on: regenerate it "
         "(scripts/make_window_model.py --install)";
  EXPECT_EQ(side["rows"].as<int>(), probe["episodes"].as<int>());
}

}  // namespace
}  // namespace edwa
