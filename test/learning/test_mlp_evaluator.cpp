// MlpEvaluator: batched float32 inference equals a double-precision Eigen reference, flags
// non-finite samples invalid without touching the others, and lets the caller fall back.
// GCC 12's false "'__Y' is used uninitialized" in avx512fintrin.h when Eigen's vectorised tanh is
// inlined (see src/learning/mlp_evaluator.cpp); before the first Eigen include.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

#include <cmath>
#include <cstdlib>
#include <limits>

#include <gtest/gtest.h>

#include "../support/test_config.hpp"
#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/dynamics/kinetic_model.hpp"
#include "energy_dwa_local_planner/learning/mlp_evaluator.hpp"
#include "mlp_test_models.hpp"

namespace edwa {
namespace {

// |a − b| ≤ 1e-5 · max(|b|, 0.1 output std): relative, floored near 0 (float32 cannot do better).
void expectClose(const MlpModel& m, const Eigen::MatrixXf& got, const Eigen::MatrixXd& want, double rel = 1e-5) {
  double worst = 0.0;
  for (Eigen::Index c = 0; c < want.cols(); ++c)
    for (Eigen::Index o = 0; o < want.rows(); ++o) {
      const double scale = std::max(std::abs(want(o, c)), 0.1 * m.outputStd()[o]);
      worst = std::max(worst, std::abs(got(o, c) - want(o, c)) / scale);
    }
  EXPECT_LT(worst, rel) << "worst relative difference over " << want.cols() << " samples";
}

TEST(MlpEvaluator, MatchesADoublePrecisionEigenReferenceForAnyShapeAndBatch) {
  struct Shape { std::vector<std::string> in; std::vector<int> hidden; std::vector<std::string> out; };
  const std::vector<Shape> shapes = {
      {extendedInputs(MlpTask::kTorque), {20, 40, 40}, {"tau_r", "tau_l"}},  // paper Table 1 sizes
      {paperInputs(MlpTask::kCom), {20, 40, 40}, {"r_x", "r_y"}},
      {{"v", "omega", "m"}, {7, 3, 11}, {"tau_r"}},  // widths not multiples of the kernel's blocks
      {{"v", "omega"}, {}, {"tau_r", "tau_l"}},      // a single linear layer
  };
  unsigned seed = 1;
  for (const Shape& s : shapes) {
    test::TestModelSpec spec;
    spec.inputs = s.in, spec.hidden = s.hidden, spec.outputs = s.out, spec.seed = ++seed;
    const MlpModel m = MlpModel::parse(test::modelJson(spec), "shape.json");
    MlpEvaluator eval(m, 1000);
    // Every kernel this CPU runs (generic, and on x86-64 avx2 / avx512 chosen at run time).
    for (const MlpKernel kernel : availableMlpKernels()) {
      SCOPED_TRACE(toString(kernel));
      eval.useKernel(kernel);
      for (const Eigen::Index n : {1, 2, 15, 16, 17, 63, 64, 65, 1000}) {
        const Eigen::MatrixXf x = test::randomInputs(m, n, seed + static_cast<unsigned>(n));
        Eigen::MatrixXf y(m.outputCount(), n);
        ValidityFlags ok(n);
        EXPECT_EQ(eval.evaluate(x, y, ok), 0);
        EXPECT_TRUE((ok == 1).all());
        expectClose(m, y, test::referenceOutputs(m, x.cast<double>()));
      }
    }
  }
}

TEST(MlpEvaluator, TheWidestKernelThisCpuRunsIsTheDefaultAndEdwaMlpKernelPicksAnother) {
  const std::vector<MlpKernel> kernels = availableMlpKernels();
  ASSERT_FALSE(kernels.empty());
  EXPECT_EQ(kernels.front(), MlpKernel::kGeneric);
  const MlpModel m = MlpModel::parse(test::modelJson({}), "m.json");
  unsetenv("EDWA_MLP_KERNEL");
  EXPECT_EQ(MlpEvaluator(m, 8).kernel(), kernels.back());
  setenv("EDWA_MLP_KERNEL", "generic", 1);
  EXPECT_EQ(MlpEvaluator(m, 8).kernel(), MlpKernel::kGeneric);
  setenv("EDWA_MLP_KERNEL", "neon", 1);
  try {
    MlpEvaluator bad(m, 8);
    ADD_FAILURE() << "EDWA_MLP_KERNEL=neon accepted";
  } catch (const InvalidInput& err) {
    EXPECT_NE(std::string(err.what()).find("EDWA_MLP_KERNEL = 'neon': expected one this CPU runs: generic"), std::string::npos)
        << err.what();
  }
  unsetenv("EDWA_MLP_KERNEL");
  // The generic kernel is the build's target: without EDWA_NATIVE_ARCH, x86-64's SSE2 (4 floats).
#if defined(__x86_64__) && !defined(__AVX__)
  EXPECT_EQ(mlpKernelWidth(MlpKernel::kGeneric), 4);
#endif
}

TEST(MlpEvaluator, NonFiniteInputsAreFlaggedInvalidWithZeroOutputAndLeaveOthersBitIdentical) {
  const MlpModel m = MlpModel::parse(test::modelJson({}), "nan.json");
  const Eigen::Index n = 200;
  const Eigen::MatrixXf clean = test::randomInputs(m, n, 5);
  MlpEvaluator eval(m, n);
  Eigen::MatrixXf y_clean(2, n), y(2, n);
  ValidityFlags ok_clean(n), ok(n);
  ASSERT_EQ(eval.evaluate(clean, y_clean, ok_clean), 0);

  Eigen::MatrixXf x = clean;
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  x(0, 3) = nan;
  x(6, 64) = inf;       // first sample of the second tile (AVX-512)
  x(2, 65) = -inf;
  x(4, 199) = -nan;     // the last sample of the batch
  EXPECT_EQ(eval.evaluate(x, y, ok), 4);
  for (Eigen::Index c = 0; c < n; ++c) {
    const bool bad = c == 3 || c == 64 || c == 65 || c == 199;
    EXPECT_EQ(ok[c], bad ? 0 : 1) << "sample " << c;
    if (bad) {
      EXPECT_EQ(y(0, c), 0.0f) << c;
      EXPECT_EQ(y(1, c), 0.0f) << c;
    } else {
      EXPECT_EQ(y(0, c), y_clean(0, c)) << "NaN spilled into sample " << c;
      EXPECT_EQ(y(1, c), y_clean(1, c)) << "NaN spilled into sample " << c;
    }
  }
}

// The planner's pattern: model 2 for every sample, the analytic inverse dynamics of eq. 6 for the
// samples the network cannot score.
TEST(MlpEvaluator, CallerFallsBackToInverseDynamicsForInvalidSamples) {
  const MlpModel m = MlpModel::parse(test::modelJson({}), "fallback.json");
  m.requireInputs(extendedInputs(MlpTask::kTorque));
  const InertialParams inertial{150.0, 0.1, -0.05, 6.0};
  const KineticModel physics(inertial, DriveGeometry{});
  const Eigen::Index n = 50;
  MlpEvaluator eval(m, n);
  Eigen::MatrixXf& x = eval.inputs();
  for (Eigen::Index c = 0; c < n; ++c) {
    const float v = 0.02f * c, w = 0.5f - 0.02f * c;
    x.col(c) << v, w, 0.3f, -0.2f, 0.1f, -0.05f, 150.0f;
  }
  x(2, 7) = std::numeric_limits<float>::quiet_NaN();   // a broken acceleration estimate
  x(0, 30) = std::numeric_limits<float>::infinity();
  const int invalid = eval.evaluate(n);
  ASSERT_EQ(invalid, 2);
  Eigen::MatrixXf torque = eval.outputs().leftCols(n);
  int fallbacks = 0;
  for (Eigen::Index c = 0; c < n; ++c) {
    if (eval.valid()[c]) continue;
    const float v = 0.02f * c, w = 0.5f - 0.02f * c;  // the caller knows its own trajectory
    const WheelPair tau = physics.inverse({v, w}, {0.3, -0.2});
    torque(0, c) = static_cast<float>(tau.right);
    torque(1, c) = static_cast<float>(tau.left);
    ++fallbacks;
  }
  EXPECT_EQ(fallbacks, 2);
  EXPECT_TRUE(torque.allFinite());
  const WheelPair expect7 = physics.inverse({0.14, 0.36}, {0.3, -0.2});
  EXPECT_NEAR(torque(0, 7), expect7.right, 1e-4);
  EXPECT_NEAR(torque(1, 7), expect7.left, 1e-4);
}

TEST(MlpEvaluator, WrongFeatureCountOrOversizedBatchIsAClearError) {
  const MlpModel m = MlpModel::parse(test::modelJson({}), "count.json");
  MlpEvaluator eval(m, 10);
  Eigen::MatrixXf four(4, 5), y(2, 5);
  ValidityFlags ok(5);
  try {
    eval.evaluate(four, y, ok);
    FAIL() << "accepted 4 features for a 7-input model";
  } catch (const std::invalid_argument& err) {
    EXPECT_NE(std::string(err.what()).find("4 features"), std::string::npos) << err.what();
    EXPECT_NE(std::string(err.what()).find("expected 7"), std::string::npos) << err.what();
  }
  Eigen::MatrixXf big(7, 11), ybig(2, 11);
  ValidityFlags okbig(11);
  EXPECT_THROW(eval.evaluate(big, ybig, okbig), std::invalid_argument);
  EXPECT_THROW(eval.evaluate(11), std::invalid_argument);
  EXPECT_THROW(MlpEvaluator(m, 0), InvalidInput);
  EXPECT_EQ(eval.evaluate(0), 0);  // an empty batch is fine
}

}  // namespace
}  // namespace edwa
