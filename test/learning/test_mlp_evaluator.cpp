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

// Every kernel compiled in and runnable here (generic, avx2, avx512) gives the generic kernel's
// outputs within float rounding, at batch sizes that fill no tile, one tile, many tiles and many
// tiles plus one sample, for the shipped model 2 and for widths that are no multiple of the
// kernels' blocks, on inputs read through a stride (a block of a wider matrix).
TEST(MlpEvaluator, EveryKernelAgreesWithTheGenericOneAtAnyBatch) {
  test::TestModelSpec odd;
  odd.inputs = {"v", "omega", "m"}, odd.hidden = {7, 3, 11}, odd.outputs = {"tau_r"}, odd.seed = 11;
  const std::vector<MlpModel> models = {MlpModel::load(test::sourcePath("models/model2_extended.json")),
                                        MlpModel::parse(test::modelJson(odd), "odd.json")};
  for (const MlpModel& m : models) {
    SCOPED_TRACE(m.name());
    MlpEvaluator eval(m, 1001);
    for (const Eigen::Index n : {1, 7, 64, 1000, 1001}) {
      SCOPED_TRACE("batch " + std::to_string(n));
      const Eigen::MatrixXf wide = test::randomInputs(m, 2 * n, 40 + static_cast<unsigned>(n));
      const Eigen::Map<const Eigen::MatrixXf, 0, Eigen::OuterStride<>> x(wide.data(), m.inputCount(), n,
                                                                         Eigen::OuterStride<>(2 * m.inputCount()));
      Eigen::MatrixXf want(m.outputCount(), n), got(m.outputCount(), n);
      ValidityFlags ok_want(n), ok(n);
      eval.useKernel(MlpKernel::kGeneric);
      ASSERT_EQ(eval.evaluate(x, want, ok_want), 0);
      EXPECT_TRUE(want.allFinite());
      EXPECT_LT((want - test::referenceOutputs(m, x.cast<double>()).cast<float>()).cwiseAbs().maxCoeff(),
                1e-4 * m.outputStd().maxCoeff());
      for (const MlpKernel kernel : availableMlpKernels()) {
        SCOPED_TRACE(toString(kernel));
        eval.useKernel(kernel);
        got.setConstant(std::numeric_limits<float>::quiet_NaN());
        EXPECT_EQ(eval.evaluate(x, got, ok), 0);
        EXPECT_TRUE((ok == 1).all());
        expectClose(m, got, want.cast<double>());
      }
    }
  }
}

// A 1-1-1 network with unit weights and no standardisation computes tanh itself: every kernel's
// activation is within 4e-7 of std::tanh (about 3 float32 ulps of 1) from −20 to 20, exactly ±1
// far out, and a non-finite input is flagged, not clamped.
TEST(MlpEvaluator, EveryKernelsTanhIsWithinFloatRoundingOfStdTanh) {
  const std::string json = R"({"format": "edwa_mlp", "version": 1, "name": "tanh", "task": "torque",
    "activation": "tanh", "inputs": [{"name": "v", "unit": "m/s"}], "outputs": [{"name": "tau_r", "unit": "N*m"}],
    "input_normalization": {"mean": [0], "std": [1]}, "output_normalization": {"mean": [0], "std": [1]},
    "layers": [{"weights": [[1]], "biases": [0]}, {"weights": [[1]], "biases": [0]}],
    "training": {"data_hash": "sha256:test", "seed": 1, "epochs": 1, "source": "test"}, "metrics": {}})";
  const MlpModel m = MlpModel::parse(json, "tanh.json");
  const Eigen::Index n = 40001;
  Eigen::MatrixXf x(1, n + 5), y(1, n + 5);
  for (Eigen::Index c = 0; c < n; ++c) x(0, c) = -20.0f + 0.001f * static_cast<float>(c);
  x(0, n) = 1e30f, x(0, n + 1) = -1e30f, x(0, n + 2) = 0.0f;
  x(0, n + 3) = std::numeric_limits<float>::quiet_NaN(), x(0, n + 4) = -std::numeric_limits<float>::infinity();
  MlpEvaluator eval(m, n + 5);
  ValidityFlags ok(n + 5);
  for (const MlpKernel kernel : availableMlpKernels()) {
    SCOPED_TRACE(toString(kernel));
    eval.useKernel(kernel);
    EXPECT_EQ(eval.evaluate(x, y, ok), 2);
    double worst = 0.0;
    for (Eigen::Index c = 0; c < n; ++c) worst = std::max(worst, std::abs(y(0, c) - std::tanh(static_cast<double>(x(0, c)))));
    EXPECT_LT(worst, 4e-7);
    EXPECT_EQ(y(0, n), 1.0f);
    EXPECT_EQ(y(0, n + 1), -1.0f);
    EXPECT_EQ(y(0, n + 2), 0.0f);
    EXPECT_EQ(ok[n + 3], 0);
    EXPECT_EQ(ok[n + 4], 0);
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
