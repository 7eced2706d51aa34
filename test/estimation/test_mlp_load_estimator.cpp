// MlpLoadEstimator (issue 5, method mlp): model 1 averaged over the window, on synthetic data
// from the kinetic model (eq. 6 plus the losses) with known loads.
#include <cmath>
#include <functional>

#include <gtest/gtest.h>

#include "../learning/mlp_test_models.hpp"
#include "../support/test_config.hpp"
#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/dynamics/kinetic_model.hpp"
#include "energy_dwa_local_planner/dynamics/load_composition.hpp"
#include "energy_dwa_local_planner/estimation/mlp_load_estimator.hpp"

namespace edwa {
namespace {

const SgvConfig& cfg() { return test::shippedConfig(); }
const VehicleSpec& sgv() { return cfg().vehicle("table2_sgv"); }

// Accelerate to 0.6 m/s over 1.5 s, then (optionally) an S-turn of ±0.4 rad/s.
BodyVelocity u(double t, bool turn) {
  const double s = std::min(t / 1.5, 1.0);
  return {0.6 * s * s * (3 - 2 * s), turn && t > 1.0 ? 0.4 * std::sin(2 * M_PI * (t - 1.0) / 3.0) : 0.0};
}

// Feeds `seconds` of the manoeuvre, with the load's torques from the kinetic model.
void feed(MlpLoadEstimator& est, const InertialParams& load, double seconds, bool turn) {
  const KineticModel model(load, sgv().drive, Resistance::fromStaticLoads(cfg().resistance, sgv(), load));
  for (int k = 0; k * 0.02 <= seconds; ++k) {
    const double t = k * 0.02, h = 1e-5;
    const BodyVelocity a = u(t + h, turn), b = u(t - h, turn);
    const BodyAcceleration acc{(a.v_mps - b.v_mps) / (2 * h), (a.omega_rps - b.omega_rps) / (2 * h)};
    est.add({t, u(t, turn), model.inverse(u(t, turn), acc)});
  }
}

InertialParams boxAt(double x, double y) {
  return composeLoads(sgv(), {BoxLoad{68, 0.4, 0.3, 0.25, x, y, 0.125}}).inertial;
}

// The shipped model 1 (paper features, trained on the ODE simulator) on the kinetic model's data,
// a 68 kg box 0.2 m left or right of centre (r_y of the loaded SGV ±0.091 m). Model 1 is weak
// (report/table1.md: per sample barely better than the mean): measured here, the averaged r_y is
// -0.001 m for the box on the left and -0.019 m on the right, in the right order but far short
// of the truth. So the test asserts the order only; estimator_bench reports its real accuracy.
TEST(MlpLoadEstimator, TheShippedModelOrdersLoadsLeftOfRight) {
  double ry[2];
  for (int side = 0; side < 2; ++side) {
    MlpLoadEstimator est(MlpEstimatorParams{}, sgv());
    const InertialParams truth = boxAt(0.0, side ? -0.2 : 0.2);
    feed(est, truth, 4.0, true);
    const LoadEstimate e = est.estimate();
    ry[side] = e.inertial.com_y_m;
    std::printf("true r_y %.3f m: mlp r_y %.3f m, r_x %.3f m (true %.3f) from %d samples\n", truth.com_y_m,
                e.inertial.com_y_m, e.inertial.com_x_m, truth.com_x_m, e.samples);
    EXPECT_TRUE(est.converged());
    EXPECT_EQ(e.method, "mlp");
    EXPECT_EQ(e.quality, EstimateQuality::kWeak);  // never better: mass not estimated
    EXPECT_DOUBLE_EQ(e.inertial.mass_kg, sgv().own.mass_kg);
    EXPECT_NE(e.status.find("mass not estimated"), std::string::npos) << e.status;
    EXPECT_TRUE(e.com_x_identified);
  }
  EXPECT_GT(ry[0], ry[1]);
}

// With a model of known outputs, the estimate is exactly the mean of the per-sample predictions
// of the moving samples; samples at rest are skipped, and the spread is their standard deviation.
TEST(MlpLoadEstimator, AveragesThePredictionsOfTheMovingSamples) {
  test::TestModelSpec spec;
  spec.task = "com";
  spec.inputs = {"v", "omega", "tau_r", "tau_l"};
  spec.outputs = {"r_x", "r_y"};
  spec.hidden = {5};
  const MlpModel model = MlpModel::parse(test::modelJson(spec), "test model 1");
  MlpLoadEstimator est(MlpEstimatorParams{}, sgv(), model);
  MlpEvaluator ref(model, 1);
  double sx = 0, sy = 0, sxx = 0;
  int n = 0;
  for (int k = 0; k < 200; ++k) {
    const MotionSample s{0.02 * k, {k < 20 ? 0.0 : 0.3 + 0.001 * k, 0.2 * std::sin(0.05 * k)}, {2.0 + 0.01 * k, 1.0 - 0.02 * k}};
    est.add(s);
    if (k < 20) continue;  // at rest
    ref.inputs().col(0) << static_cast<float>(s.velocity.v_mps), static_cast<float>(s.velocity.omega_rps),
        static_cast<float>(s.torque_nm.right), static_cast<float>(s.torque_nm.left);
    ref.evaluate(1);
    const double x = ref.outputs()(0, 0), y = ref.outputs()(1, 0);
    sx += x, sy += y, sxx += x * x, ++n;
  }
  const LoadEstimate e = est.estimate();
  EXPECT_EQ(e.samples, 180);
  const double half_l = 0.5 * sgv().body_length_m, half_w = 0.5 * sgv().body_width_m;
  EXPECT_NEAR(e.inertial.com_x_m, std::clamp(sx / n, -half_l, half_l), 1e-6);
  EXPECT_NEAR(e.inertial.com_y_m, std::clamp(sy / n, -half_w, half_w), 1e-6);
  EXPECT_NEAR(e.comXStd(), std::sqrt(std::max(0.0, sxx / n - (sx / n) * (sx / n))), 1e-6);
  // reset() forgets.
  est.reset();
  EXPECT_EQ(est.estimate().samples, 0);
  EXPECT_EQ(est.estimate().quality, EstimateQuality::kBad);
}

TEST(MlpLoadEstimator, WithoutTurningRxIsNotIdentifiedAndItDoesNotConverge) {
  MlpLoadEstimator est(MlpEstimatorParams{}, sgv());
  feed(est, boxAt(0.2, 0.1), 4.0, false);
  const LoadEstimate e = est.estimate();
  EXPECT_FALSE(e.com_x_identified);
  EXPECT_FALSE(est.converged());
  EXPECT_NE(e.status.find("r_x not identified"), std::string::npos) << e.status;
}

TEST(MlpLoadEstimator, ExtendedModelUsesTheKnownMassAndDerivatives) {
  MlpEstimatorParams p;
  p.model_path = defaultModelPath("model1_extended.json");
  p.known_mass_kg = boxAt(0.0, 0.2).mass_kg;
  MlpLoadEstimator est(p, sgv());
  feed(est, boxAt(0.0, 0.2), 4.0, true);
  const LoadEstimate e = est.estimate();
  std::printf("extended: r_y %.3f m (true %.3f)\n", e.inertial.com_y_m, boxAt(0.0, 0.2).com_y_m);
  EXPECT_DOUBLE_EQ(e.inertial.mass_kg, p.known_mass_kg);
  // The filter's window (2k + 3 = 11 samples) fills first, and samples below 0.05 m/s are skipped.
  EXPECT_LE(e.samples, 201 - 10);
  EXPECT_GT(e.samples, 150);
  EXPECT_TRUE(std::isfinite(e.inertial.com_y_m));
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InvalidInput& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(MlpLoadEstimator, BadModelsParametersAndSamplesAreHandled) {
  // Model 2 is not a CoM model.
  MlpEstimatorParams p;
  p.model_path = defaultModelPath("model2_extended.json");
  EXPECT_NE(errorOf([&] { MlpLoadEstimator(p, sgv()); }).find("expected 'com'"), std::string::npos);
  // A model with input m needs the known mass.
  p.model_path = defaultModelPath("model1_extended.json");
  const std::string e = errorOf([&] { MlpLoadEstimator(p, sgv()); });
  EXPECT_NE(e.find("known_mass_kg = 0"), std::string::npos) << e;
  p = MlpEstimatorParams{};
  p.min_samples = 0;
  EXPECT_NE(errorOf([&] { MlpLoadEstimator(p, sgv()); }).find("mlp.min_samples = 0"), std::string::npos);
  // NaN samples are skipped and counted, never averaged in.
  MlpLoadEstimator est(MlpEstimatorParams{}, sgv());
  EXPECT_EQ(est.estimate().outcome, EstimateOutcome::kTooLittleData);  // no sample yet: no estimate
  est.add({0.0, {0.5, 0.1}, {NAN, 3.0}});
  est.add({0.02, {0.5, 0.1}, {3.0, 3.0}});
  EXPECT_EQ(est.invalidSamples(), 1);
  EXPECT_EQ(est.samples(), 1);
  EXPECT_TRUE(std::isfinite(est.estimate().inertial.com_y_m));
  EXPECT_EQ(est.estimate().outcome, EstimateOutcome::kEstimated);
}

}  // namespace
}  // namespace edwa
