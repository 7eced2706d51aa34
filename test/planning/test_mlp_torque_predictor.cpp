// MlpTorquePredictor: model 2 in the energy critic. Agreement with the physics on a straight
// acceleration, the fallback for invalid outputs, and the errors for unusable model files.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>

#include <gtest/gtest.h>

#include "../learning/mlp_test_models.hpp"
#include "../support/test_config.hpp"
#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/dynamics/load_composition.hpp"
#include "energy_dwa_local_planner/planning/mlp_torque_predictor.hpp"
#include "energy_dwa_local_planner/planning/planner_params.hpp"
#include "energy_dwa_local_planner/planning/torque_predictor_factory.hpp"

namespace edwa {
namespace {

const SgvConfig& cfg() { return test::shippedConfig(); }
const VehicleSpec& sgv() { return cfg().vehicle("table2_sgv"); }

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InvalidInput& e) {
    return e.what();
  }
  return "(no error)";
}

std::string writeFile(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

// A straight acceleration from rest to 0.8 m/s at 0.5 and 1.0 m/s², then holding, with the
// paper's 68 kg container load: the shipped model 2 (trained on the ODE simulator, which follows
// eq. 6 to 0.03 N*m here) and the inverse dynamics of eq. 6 should tell the same torques within a
// fixed bound: RMS gap below 0.8 N*m and largest gap below 1.6 N*m, about 7 % and 15 % of the
// ~11 N*m per wheel this SGV needs at 1 m/s² (printed), the error at which the energy of a
// candidate would be misjudged by more than the gaps between the candidates the planner ranks.
// Three initialisations on one split measured 0.26 to 0.59 N*m RMS here; a retrained model that
// does worse fails this test rather than loosening it.
TEST(MlpTorquePredictor, AgreesWithThePhysicsOnAStraightAcceleration) {
  constexpr double kMaxRmsNm = 0.8, kMaxGapNm = 1.6;
  MlpTorquePredictor mlp(defaultEnergyModelPath(), sgv(), cfg().resistance);
  PhysicsTorquePredictor physics(sgv(), cfg().resistance);
  for (const double load_y : {0.0, 0.2}) {
    const InertialParams load = composeLoads(sgv(), {BoxLoad{68, 0.4, 0.3, 0.25, 0.1, load_y, 0.125}}).inertial;
    mlp.setLoad(load);
    physics.setLoad(load);
    std::vector<float> v, w, vd, wd;
    for (const float a : {0.5f, 1.0f})  // points 0-15 at 0.5 m/s², 16-31 at 1.0 m/s²
      for (int k = 1; k <= 16; ++k) v.push_back(0.05f * k), w.push_back(0.0f), vd.push_back(a), wd.push_back(0.0f);
    for (int k = 1; k <= 4; ++k) v.push_back(0.2f * k), w.push_back(0.0f), vd.push_back(0.0f), wd.push_back(0.0f);
    const int n = static_cast<int>(v.size());
    std::vector<float> mr(n), ml(n), pr(n), pl(n);
    const MotionPoints in{v.data(), w.data(), vd.data(), wd.data()};
    EXPECT_EQ(mlp.predict(n, in, mr.data(), ml.data()), 0);
    physics.predict(n, in, pr.data(), pl.data());
    double sq = 0.0, worst = 0.0, peak = 0.0;
    for (int i = 0; i < n; ++i) {
      for (const double d : {mr[i] - pr[i], ml[i] - pl[i]}) sq += d * d, worst = std::max(worst, std::abs(d));
      peak = std::max({peak, std::abs(static_cast<double>(pr[i])), std::abs(static_cast<double>(pl[i]))});
    }
    const double rms = std::sqrt(sq / (2 * n));
    std::printf("load y %.1f m: MLP vs physics torque RMS %.3f N*m, max %.3f N*m over %d points (physics peak %.1f N*m "
                "per wheel)\n", load_y, rms, worst, n, peak);
    EXPECT_LT(rms, kMaxRmsNm) << "load y " << load_y;
    EXPECT_LT(worst, kMaxGapNm) << "load y " << load_y;
    // Accelerating harder needs more torque (same speed, 1.0 against 0.5 m/s²), and holding less.
    for (int k = 0; k < 16; ++k) EXPECT_GT(mr[16 + k] + ml[16 + k], mr[k] + ml[k]) << "v " << v[k];
    EXPECT_LT(mr[35] + ml[35], mr[15] + ml[15]);  // 0.8 m/s held against accelerating through it
  }
}

TEST(MlpTorquePredictor, BatchesLargerThanOnePassAreEvaluatedInChunks) {
  MlpTorquePredictor small(defaultEnergyModelPath(), sgv(), cfg().resistance, 7);
  MlpTorquePredictor big(defaultEnergyModelPath(), sgv(), cfg().resistance);
  const int n = 50;
  std::vector<float> v(n), w(n), vd(n), wd(n), a(n), b(n), c(n), d(n);
  for (int i = 0; i < n; ++i) v[i] = 0.02f * i, w[i] = 0.5f - 0.02f * i, vd[i] = 0.3f, wd[i] = -0.2f;
  const MotionPoints in{v.data(), w.data(), vd.data(), wd.data()};
  small.predict(n, in, a.data(), b.data());
  big.predict(n, in, c.data(), d.data());
  for (int i = 0; i < n; ++i) {
    EXPECT_FLOAT_EQ(a[i], c[i]);
    EXPECT_FLOAT_EQ(b[i], d[i]);
  }
}

// A model whose outputs overflow float for part of the inputs (output mean and std 3e38, so any
// positive normalised output above ~0.13 is inf): the evaluator flags those points invalid and the
// predictor gives the physics' torques there, and the model's elsewhere.
TEST(MlpTorquePredictor, InvalidOutputsFallBackToThePhysics) {
  std::string text = test::modelJson({});
  const std::size_t on = text.find("\"output_normalization\"");
  for (const char* key : {"\"mean\": [", "\"std\": ["}) {
    const std::size_t from = text.find(key, on) + std::string(key).size(), to = text.find(']', from);
    text.replace(from, to - from, "3e+38, 3e+38");
  }
  const MlpModel model = MlpModel::parse(text, "overflowing model");
  MlpTorquePredictor mlp(model, sgv(), cfg().resistance);
  PhysicsTorquePredictor physics(sgv(), cfg().resistance);
  // The random test model is normalised for inputs of order 1: a load of that size keeps its
  // tanh layers out of saturation, so the outputs vary across the points.
  const InertialParams load{0.8, 0.1, -0.05, 0.05};
  mlp.setLoad(load);
  physics.setLoad(load);
  MlpEvaluator raw(model, 64);
  const int n = 64;
  std::vector<float> v(n), w(n), vd(n), wd(n), mr(n), ml(n), pr(n), pl(n);
  for (int i = 0; i < n; ++i) v[i] = -1.0f + 2.0f * i / n, w[i] = std::sin(0.3f * i), vd[i] = std::cos(0.7f * i), wd[i] = 0.1f * (i % 5);
  const MotionPoints in{v.data(), w.data(), vd.data(), wd.data()};
  const int fell_back = mlp.predict(n, in, mr.data(), ml.data());
  physics.predict(n, in, pr.data(), pl.data());
  for (int i = 0; i < n; ++i) {
    raw.inputs().col(i) << v[i], w[i], vd[i], wd[i], static_cast<float>(load.com_x_m), static_cast<float>(load.com_y_m),
        static_cast<float>(load.mass_kg);
  }
  const int invalid = raw.evaluate(n);
  ASSERT_GT(invalid, 0);
  ASSERT_LT(invalid, n);
  EXPECT_EQ(fell_back, invalid);
  EXPECT_EQ(mlp.fallbacksTotal(), static_cast<std::uint64_t>(invalid));
  for (int i = 0; i < n; ++i) {
    ASSERT_TRUE(std::isfinite(mr[i]) && std::isfinite(ml[i])) << i;
    const bool valid = raw.valid()[i];
    EXPECT_EQ(mr[i], valid ? raw.outputs()(0, i) : pr[i]) << i;
    EXPECT_EQ(ml[i], valid ? raw.outputs()(1, i) : pl[i]) << i;
  }
}

TEST(MlpTorquePredictor, NanInputsAreFlaggedAndCounted) {
  MlpTorquePredictor mlp(defaultEnergyModelPath(), sgv(), cfg().resistance);
  std::vector<float> v{0.5f, NAN, 0.5f}, w{0.0f, 0.0f, NAN}, vd{0.0f, 0.0f, 0.0f}, wd{0.0f, 0.0f, 0.0f}, r(3), l(3);
  EXPECT_EQ(mlp.predict(3, {v.data(), w.data(), vd.data(), wd.data()}, r.data(), l.data()), 2);
  EXPECT_TRUE(std::isfinite(r[0]) && std::isfinite(l[0]));
}

TEST(MlpTorquePredictor, UnusableModelFilesAreRejectedWithReasons) {
  const VehicleSpec& v = sgv();
  const ResistanceParams& res = cfg().resistance;
  // Model 1 instead of model 2.
  EXPECT_NE(errorOf([&] { MlpTorquePredictor(defaultModelPath("model1_paper.json"), v, res); }).find("expected 'torque'"),
            std::string::npos);
  // An input the energy critic cannot provide.
  test::TestModelSpec spec;
  spec.inputs = {"v", "omega", "tau_r"};
  const std::string e1 = errorOf([&] { MlpTorquePredictor(MlpModel::parse(test::modelJson(spec), "m.json"), v, res); });
  EXPECT_NE(e1.find("m.json: inputs = 'tau_r'"), std::string::npos) << e1;
  // Missing file, truncated file.
  const std::string e2 = errorOf([&] { MlpTorquePredictor("/nonexistent/model2.json", v, res); });
  EXPECT_NE(e2.find("/nonexistent/model2.json"), std::string::npos) << e2;
  const std::string full = test::modelJson({});
  const std::string cut = writeFile("truncated_model2.json", full.substr(0, full.size() / 2));
  const std::string e3 = errorOf([&] { MlpTorquePredictor(cut, v, res); });
  EXPECT_NE(e3.find("truncated_model2.json"), std::string::npos) << e3;
  // The factory: mlp with a bad path names it; '' takes the shipped model.
  PlannerParams p;
  p.energy_predictor = EnergyPredictor::kMlp;
  p.energy_model_path = "/nonexistent/model2.json";
  EXPECT_NE(errorOf([&] { makeTorquePredictor(p, v, cfg()); }).find("/nonexistent/model2.json"), std::string::npos);
  p.energy_model_path.clear();
  EXPECT_STREQ(makeTorquePredictor(p, v, cfg())->name(), "mlp");
  p.energy_predictor = EnergyPredictor::kPhysics;
  EXPECT_STREQ(makeTorquePredictor(p, v, cfg())->name(), "physics");
}

}  // namespace
}  // namespace edwa
