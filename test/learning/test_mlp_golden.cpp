// Golden vectors: for each shipped model (model1_window too), ≥ 1000 inputs and the outputs PyTorch computed for them
// right after training (scripts/train.py --golden, in test/data/). The C++ evaluator must give the
// same outputs within 1e-5 relative.
//
// "Relative" is |c − p| / max(|p|, σ): relative to the output's magnitude, floored at the output's
// training std σ (its scale in the model file), because two float32 evaluations cannot agree to
// 1e-5 of a value near zero: both PyTorch's and our result differ from an exact float64 evaluation
// by up to ~1e-5 of 0.1 σ (the test prints the figures). A second check shows the remaining
// difference is float32 rounding on both sides: the C++ output is no farther from the float64
// evaluation than PyTorch's is (up to a factor 2).
// GCC 12's false "'__Y' is used uninitialized" in avx512fintrin.h when Eigen's vectorised tanh is
// inlined (see src/learning/mlp_evaluator.cpp); before the first Eigen include.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

#include <cmath>
#include <iostream>
#include <string>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "../support/test_config.hpp"
#include "energy_dwa_local_planner/learning/mlp_evaluator.hpp"
#include "energy_dwa_local_planner/learning/mlp_model.hpp"
#include "mlp_test_models.hpp"

namespace edwa {
namespace {

void checkGolden(const std::string& name) {
  const YAML::Node golden = YAML::LoadFile(test::sourcePath("test/data/golden_" + name + ".json"));
  const MlpModel model = MlpModel::load(test::sourcePath(golden["model"].as<std::string>()));
  const YAML::Node inputs = golden["inputs"], outputs = golden["outputs"];
  const Eigen::Index n = static_cast<Eigen::Index>(inputs.size());
  ASSERT_GE(n, 1000) << "at least 1000 golden inputs";
  ASSERT_EQ(outputs.size(), inputs.size());
  MlpEvaluator eval(model, n);
  for (Eigen::Index c = 0; c < n; ++c) {
    ASSERT_EQ(static_cast<int>(inputs[c].size()), model.inputCount());
    for (int i = 0; i < model.inputCount(); ++i) eval.inputs()(i, c) = inputs[c][i].as<float>();
  }
  ASSERT_EQ(eval.evaluate(n), 0);
  const Eigen::MatrixXd exact = test::referenceOutputs(model, eval.inputs().leftCols(n).cast<double>());
  double worst = 0.0, worst_tenth = 0.0, worst_abs = 0.0, cpp_exact = 0.0, torch_exact = 0.0;
  for (Eigen::Index c = 0; c < n; ++c)
    for (int o = 0; o < model.outputCount(); ++o) {
      const double want = outputs[c][o].as<double>(), got = eval.outputs()(o, c), sigma = model.outputStd()[o];
      worst = std::max(worst, std::abs(got - want) / std::max(std::abs(want), sigma));
      worst_tenth = std::max(worst_tenth, std::abs(got - want) / std::max(std::abs(want), 0.1 * sigma));
      worst_abs = std::max(worst_abs, std::abs(got - want));
      const double e = exact(o, c), scale = std::max(std::abs(e), 0.1 * sigma);
      cpp_exact = std::max(cpp_exact, std::abs(got - e) / scale);
      torch_exact = std::max(torch_exact, std::abs(want - e) / scale);
    }
  std::cout << name << ": " << n << " golden samples; C++ vs PyTorch worst relative difference " << worst
            << " (floor 1 std), " << worst_tenth << " (floor 0.1 std), worst absolute " << worst_abs
            << "; against float64: C++ " << cpp_exact << ", PyTorch " << torch_exact << " (floor 0.1 std)\n";
  EXPECT_LT(worst, 1e-5) << name;
  EXPECT_LT(cpp_exact, 2.0 * torch_exact + 1e-6) << name << ": C++ is less accurate than PyTorch";
}

TEST(MlpGolden, Model1PaperEqualsPyTorch) { checkGolden("model1_paper"); }
TEST(MlpGolden, Model1ExtendedEqualsPyTorch) { checkGolden("model1_extended"); }
TEST(MlpGolden, Model2PaperEqualsPyTorch) { checkGolden("model2_paper"); }
TEST(MlpGolden, Model2ExtendedEqualsPyTorch) { checkGolden("model2_extended"); }
// The windowed model 1 (mlp_window, 150 binned inputs, format version 2).
TEST(MlpGolden, Model1WindowEqualsPyTorch) { checkGolden("model1_window"); }

}  // namespace
}  // namespace edwa
