#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "../support/test_config.hpp"
#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/dynamics/kinetic_model.hpp"
#include "energy_dwa_local_planner/dynamics/load_composition.hpp"
#include "energy_dwa_local_planner/estimation/load_trust.hpp"
#include "energy_dwa_local_planner/estimation/least_squares_estimator.hpp"
#include "energy_dwa_local_planner/estimation/savitzky_golay.hpp"

namespace edwa {
namespace {

const SgvConfig& cfg() { return test::shippedConfig(); }

TEST(SavitzkyGolay, DifferentiatesQuadraticsExactly) {
  const SavitzkyGolay sg(5, 2, 0.02);
  double w[13];
  ASSERT_EQ(sg.windowSize(), 13);
  for (int i = 0; i < 13; ++i) {
    const double t = (i - 6) * 0.02 + 1.0;
    w[i] = 3.0 + 2.0 * t - 0.7 * t * t;
  }
  EXPECT_NEAR(sg.smooth(w), 3.0 + 2.0 - 0.7, 1e-12);
  EXPECT_NEAR(sg.derivative(w), 2.0 - 1.4, 1e-9);
  EXPECT_THROW(SavitzkyGolay(0, 2, 0.02), InvalidInput);
  EXPECT_THROW(SavitzkyGolay(3, 7, 0.02), InvalidInput);
}

// A start manoeuvre: accelerate to 0.6 m/s, then (optionally) a gentle S-turn.
struct Manoeuvre {
  bool turn = true;
  BodyVelocity u(double t) const {
    const double s = std::min(t / 1.5, 1.0);
    const double v = 0.6 * s * s * (3 - 2 * s);
    const double w = turn && t > 1.0 ? 0.4 * std::sin(2 * M_PI * (t - 1.0) / 3.0) : 0.0;
    return {v, w};
  }
  BodyAcceleration a(double t) const {
    const double h = 1e-5;
    const BodyVelocity p = u(t + h), m = u(t - h);
    return {(p.v_mps - m.v_mps) / (2 * h), (p.omega_rps - m.omega_rps) / (2 * h)};
  }
};

struct Truth {
  LoadedVehicle loaded;
  KineticModel model;
};

Truth truthFor(double x, double y, double mass) {
  BoxLoad box{mass, 0.4, 0.3, 0.25, x, y, 0.125};
  const VehicleSpec& v = cfg().vehicle("table2_sgv");
  LoadedVehicle lv = composeLoads(v, {box});
  return {lv, KineticModel(lv.inertial, v.drive, Resistance::fromStaticLoads(cfg().resistance, v, lv.inertial))};
}

// The torque a drive reports at t: its mean over the period ending at t.
WheelPair heldTorque(const Truth& truth, const Manoeuvre& m, double t) {
  WheelPair sum;
  for (int j = 0; j < 10; ++j) {
    const double tj = t - 0.02 + (j + 0.5) * 0.002;
    const WheelPair tau = truth.model.inverse(m.u(tj), m.a(tj));
    sum.right += 0.1 * tau.right;
    sum.left += 0.1 * tau.left;
  }
  return sum;
}

LoadEstimate identify(const Truth& truth, const Manoeuvre& m, double seconds, double v_noise, double tau_noise,
                      LeastSquaresEstimator* keep = nullptr) {
  LeastSquaresEstimator own(LeastSquaresParams{}, cfg().vehicle("table2_sgv"), cfg().resistance);
  LeastSquaresEstimator& est = keep ? *keep : own;
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int k = 0; k * 0.02 <= seconds; ++k) {
    const double t = k * 0.02;
    MotionSample s{t, m.u(t), heldTorque(truth, m, t)};
    s.velocity.v_mps += v_noise * n(rng);
    s.velocity.omega_rps += v_noise / 0.38 * n(rng);
    s.torque_nm.right += tau_noise * n(rng);
    s.torque_nm.left += tau_noise * n(rng);
    est.add(s);
  }
  return est.estimate();
}

TEST(LeastSquaresEstimator, RecoversTheLoadFromNoiselessModelData) {
  for (const auto& [x, y, mass] : {std::tuple{0.44, 0.22, 68.0}, std::tuple{-0.2, -0.2, 83.0}, std::tuple{0.0, 0.1, 20.0}}) {
    const Truth truth = truthFor(x, y, mass);
    const LoadEstimate e = identify(truth, Manoeuvre{}, 4.0, 0.0, 0.0);
    const InertialParams& p = truth.loaded.inertial;
    EXPECT_NEAR(e.inertial.mass_kg, p.mass_kg, 0.002 * p.mass_kg);
    EXPECT_NEAR(e.inertial.com_x_m, p.com_x_m, 0.002);
    EXPECT_NEAR(e.inertial.com_y_m, p.com_y_m, 0.002);
    EXPECT_NEAR(e.inertial.inertia_com_kgm2, p.inertia_com_kgm2, 0.1 * p.inertia_com_kgm2);
    EXPECT_TRUE(e.com_x_identified);
    EXPECT_EQ(e.quality, EstimateQuality::kGood) << e.status;
    EXPECT_EQ(e.method, "least_squares");
  }
}

// Noise type 1 (DESIGN.md §6): σ_v = 1 % of a 0.3 m/s spread, σ_τ = 5 % of a 2 N·m spread.
TEST(LeastSquaresEstimator, MeetsTheGoalsUnderNoiseType1InThreeSeconds) {
  const Truth truth = truthFor(0.29, -0.15, 43.0);
  const LoadEstimate e = identify(truth, Manoeuvre{}, 3.0, 0.003, 0.1);
  const InertialParams& p = truth.loaded.inertial;
  EXPECT_NEAR(e.inertial.mass_kg, p.mass_kg, 0.02 * p.mass_kg);
  EXPECT_NEAR(e.inertial.com_x_m, p.com_x_m, 0.01);
  EXPECT_NEAR(e.inertial.com_y_m, p.com_y_m, 0.01);
  // The reported σ is honest: the errors are within 3σ.
  EXPECT_LT(std::abs(e.inertial.mass_kg - p.mass_kg), 3.0 * e.massStd() + 0.1);
  EXPECT_LT(std::abs(e.inertial.com_y_m - p.com_y_m), 3.0 * e.comYStd() + 1e-4);
}

TEST(LeastSquaresEstimator, StraightMotionLeavesComXUnidentified) {
  const Truth truth = truthFor(0.44, 0.22, 68.0);
  LeastSquaresEstimator est(LeastSquaresParams{}, cfg().vehicle("table2_sgv"), cfg().resistance);
  const LoadEstimate e = identify(truth, Manoeuvre{false}, 4.0, 0.0, 0.0, &est);
  EXPECT_FALSE(e.com_x_identified);
  EXPECT_NE(e.status.find("r_x not identifiable"), std::string::npos) << e.status;
  EXPECT_DOUBLE_EQ(e.inertial.com_x_m, cfg().vehicle("table2_sgv").own.com_x_m);  // not a guess
  EXPECT_NEAR(e.comXStd(), LeastSquaresParams{}.prior_com_std_m, 1e-12);
  EXPECT_EQ(e.quality, EstimateQuality::kWeak);
  EXPECT_FALSE(est.converged());
  // Mass and r_y come from the straight acceleration alone.
  EXPECT_NEAR(e.inertial.mass_kg, truth.loaded.inertial.mass_kg, 0.005 * truth.loaded.inertial.mass_kg);
  EXPECT_NEAR(e.inertial.com_y_m, truth.loaded.inertial.com_y_m, 0.003);
}

// The hosts' one rule for an estimate (estimation/load_trust.hpp).
TEST(TrustEstimate, UsesGoodAndWeakEstimatesTheVehicleCanCarryAndNothingElse) {
  const VehicleSpec v = test::shippedConfig().vehicle();
  InertialParams load = v.own;
  load.mass_kg += 50.0, load.inertia_com_kgm2 += 3.0;
  EXPECT_TRUE(trustEstimate(v, EstimateQuality::kGood, load, "e").use());
  EXPECT_TRUE(trustEstimate(v, EstimateQuality::kWeak, load, "e").use());
  const LoadTrust bad = trustEstimate(v, EstimateQuality::kBad, load, "e");
  EXPECT_EQ(bad.verdict, LoadTrust::Verdict::kNotTrusted);
  EXPECT_EQ(bad.why, "quality bad");
  InertialParams tipping = load;
  tipping.com_y_m = 2.0;  // beyond the wheels
  const LoadTrust tip = trustEstimate(v, EstimateQuality::kGood, tipping, "e");
  EXPECT_EQ(tip.verdict, LoadTrust::Verdict::kInvalid);
  EXPECT_NE(tip.why.find("e.com = (" ), std::string::npos) << tip.why;
  InertialParams light = load;
  light.mass_kg = 0.5 * v.own.mass_kg;  // lighter than the vehicle itself
  EXPECT_EQ(trustEstimate(v, EstimateQuality::kGood, light, "e").verdict, LoadTrust::Verdict::kInvalid);
}

TEST(LeastSquaresEstimator, TooLittleDataGivesNoUsableEstimate) {
  const Truth truth = truthFor(0.2, 0.1, 50.0);
  const LoadEstimate e = identify(truth, Manoeuvre{}, 0.3, 0.0, 0.0);
  EXPECT_EQ(e.quality, EstimateQuality::kBad);
  EXPECT_NE(e.status.find("too little data"), std::string::npos) << e.status;
  EXPECT_EQ(e.outcome, EstimateOutcome::kTooLittleData);
}

TEST(LeastSquaresEstimator, ConvergesOnceTheSTurnHasExcitedEverything) {
  const Truth truth = truthFor(-0.15, 0.2, 51.0);
  LeastSquaresEstimator est(LeastSquaresParams{}, cfg().vehicle("table2_sgv"), cfg().resistance);
  Manoeuvre m;
  int converged_at = -1;
  for (int k = 0; k < 300 && converged_at < 0; ++k) {
    const double t = k * 0.02;
    est.add({t, m.u(t), heldTorque(truth, m, t)});
    if (est.converged()) converged_at = k;
  }
  ASSERT_GT(converged_at, 0);
  EXPECT_GT(converged_at * 0.02, 1.0);  // not before the turning starts
  EXPECT_LT(converged_at * 0.02, 4.0);
}

TEST(LeastSquaresEstimator, RejectsInvalidParameters) {
  LeastSquaresParams p;
  p.force_noise_std_n = -1.0;
  EXPECT_THROW(LeastSquaresEstimator(p, cfg().vehicle(), cfg().resistance), InvalidInput);
  p = LeastSquaresParams{};
  p.window_s = 0.001;
  EXPECT_THROW(LeastSquaresEstimator(p, cfg().vehicle(), cfg().resistance), InvalidInput);
}

}  // namespace
}  // namespace edwa
