// Smoke test of the whole learning chain with the real tools: make_dataset writes a tiny dataset,
// scripts/train.py trains a [20, 40, 40] MLP on it for a few epochs, the loss falls, and the C++
// side loads and evaluates the model file it wrote. (The shipped models are not retrained here.)
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "../support/test_config.hpp"
#include "energy_dwa_local_planner/learning/mlp_evaluator.hpp"
#include "energy_dwa_local_planner/learning/mlp_model.hpp"

namespace edwa {
namespace {

int run(const std::string& command) {
  std::cout << "+ " << command << std::endl;
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(LearningSmoke, TinyDatasetTrainsAModelWhoseLossFallsAndThatCppLoads) {
  const std::string dir = EDWA_SMOKE_DIR;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  ASSERT_EQ(run(std::string(EDWA_MAKE_DATASET) + " --source model --samples 8000 --min-duration 4 --max-duration 6 "
                "--noise 1 --seed 3 --quiet --out " + dir + "/tiny"),
            0);
  ASSERT_TRUE(std::filesystem::exists(dir + "/tiny_noise1.json"));
  ASSERT_EQ(run("/usr/bin/python3 " + test::sourcePath("scripts/train.py") + " --data " + dir +
                "/tiny_noise1.json --model 2 --features extended --method mlp --epochs 6 --batch-size 256 "
                "--seed 1 --name smoke --out-model " + dir + "/smoke.json --out-metrics " + dir +
                "/smoke_metrics.json --golden " + dir + "/smoke_golden.json"),
            0);
  const YAML::Node metrics = YAML::LoadFile(dir + "/smoke_metrics.json");
  const YAML::Node history = metrics["history"];
  ASSERT_GE(history.size(), 2u);
  const double first = history[0]["train_loss"].as<double>();
  const double last = history[history.size() - 1]["train_loss"].as<double>();
  std::cout << "train loss " << first << " -> " << last << "\n";
  EXPECT_LT(last, 0.8 * first) << "the training loss did not fall";
  EXPECT_LT(history[history.size() - 1]["val_loss"].as<double>(), history[0]["val_loss"].as<double>());

  const MlpModel m = MlpModel::load(dir + "/smoke.json");
  EXPECT_NO_THROW(m.requireInputs(extendedInputs(MlpTask::kTorque)));
  EXPECT_EQ(m.training().epochs, static_cast<int>(history.size()));
  const YAML::Node golden = YAML::LoadFile(dir + "/smoke_golden.json");
  const Eigen::Index n = static_cast<Eigen::Index>(golden["inputs"].size());
  ASSERT_GE(n, 1000);
  MlpEvaluator eval(m, n);
  for (Eigen::Index c = 0; c < n; ++c)
    for (int i = 0; i < m.inputCount(); ++i) eval.inputs()(i, c) = golden["inputs"][c][i].as<float>();
  EXPECT_EQ(eval.evaluate(n), 0);
  double worst = 0.0;
  for (Eigen::Index c = 0; c < n; ++c)
    for (int o = 0; o < 2; ++o) {
      const double want = golden["outputs"][c][o].as<double>();
      worst = std::max(worst, std::abs(eval.outputs()(o, c) - want) / std::max(std::abs(want), double(m.outputStd()[o])));
    }
  EXPECT_LT(worst, 1e-5);
}

}  // namespace
}  // namespace edwa
