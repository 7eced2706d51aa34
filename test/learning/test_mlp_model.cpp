// MlpModel: loading and validating model files (models/README.md), with clear errors for bad ones.
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "../support/dataset_probe.hpp"
#include "../support/test_config.hpp"
#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/learning/mlp_model.hpp"
#include "energy_dwa_local_planner/learning/dataset_file.hpp"
#include "mlp_test_models.hpp"

namespace edwa {
namespace {

std::string validText() { return test::modelJson({}); }

// The InvalidInput message of parsing `text`, or "" when it loads.
std::string errorOf(const std::string& text) {
  try {
    MlpModel::parse(text, "bad.json");
  } catch (const InvalidInput& err) {
    return err.what();
  }
  return "";
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

#define EXPECT_ERROR_MENTIONS(text, ...)                                   \
  do {                                                                    \
    const std::string message = errorOf(text);                            \
    ASSERT_FALSE(message.empty()) << "loaded without error";              \
    for (const char* part : {__VA_ARGS__}) EXPECT_NE(message.find(part), std::string::npos) << message; \
  } while (0)

TEST(MlpModel, LoadsAValidModelWithItsShapeNamesAndProvenance) {
  const MlpModel m = MlpModel::parse(validText(), "valid.json");
  EXPECT_EQ(m.name(), "test_model");
  EXPECT_EQ(m.task(), MlpTask::kTorque);
  EXPECT_EQ(m.inputCount(), 7);
  EXPECT_EQ(m.outputCount(), 2);
  ASSERT_EQ(m.layers().size(), 4u);
  EXPECT_EQ(m.layers()[0].weights.rows(), 20);
  EXPECT_EQ(m.layers()[0].weights.cols(), 7);
  EXPECT_EQ(m.layers()[2].weights.rows(), 40);
  EXPECT_EQ(m.layers()[3].weights.rows(), 2);
  EXPECT_EQ(m.inputs()[2].name, "v_dot");
  EXPECT_EQ(m.inputs()[2].unit, "m/s^2");
  EXPECT_EQ(m.inputIndex("m"), 6);
  EXPECT_EQ(m.inputIndex("tau_r"), -1);
  EXPECT_EQ(m.outputIndex("tau_l"), 1);
  EXPECT_EQ(m.training().data_hash, "sha256:test");
  EXPECT_EQ(m.training().epochs, 7);
  EXPECT_NO_THROW(m.requireInputs(extendedInputs(MlpTask::kTorque)));
}

TEST(MlpModel, ShippedDefaultModelsLoadWithThePapersAndTheExtendedFeatures) {
  struct Case { const char* file; MlpTask task; bool extended; };
  for (const Case c : {Case{"model1_paper", MlpTask::kCom, false}, Case{"model1_extended", MlpTask::kCom, true},
                       Case{"model2_paper", MlpTask::kTorque, false}, Case{"model2_extended", MlpTask::kTorque, true}}) {
    const auto t0 = std::chrono::steady_clock::now();
    const MlpModel m = MlpModel::load(test::sourcePath(std::string("models/") + c.file + ".json"));
    const double ms = 1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::cout << c.file << ": loaded and validated in " << ms << " ms\n";
    EXPECT_LT(ms, 500.0) << "yaml-cpp is too slow for the weight arrays";
    EXPECT_EQ(m.task(), c.task);
    EXPECT_NO_THROW(m.requireInputs(c.extended ? extendedInputs(c.task) : paperInputs(c.task))) << c.file;
    EXPECT_EQ(m.outputNames(), taskOutputs(c.task));
    ASSERT_EQ(m.layers().size(), 4u) << "paper Table 1: hidden layers [20, 40, 40]";
    EXPECT_EQ(m.layers()[0].weights.rows(), 20);
    EXPECT_EQ(m.layers()[1].weights.rows(), 40);
    EXPECT_EQ(m.layers()[2].weights.rows(), 40);
    EXPECT_EQ(m.training().source, "sim");
    EXPECT_EQ(m.training().data_hash.rfind("sha256:", 0), 0u);
  }
}

// The four default models' dataset (scripts/run_table1.py --install): the model, its metrics and its
// golden vectors name the same data; the probe recorded at install is of that dataset (its first
// episodes, checked against the dataset's first rows then); and make_dataset in this tree
// regenerates the probe with the SHA-256 recorded. Fails when the simulator's or the generator's
// output changes: the defaults then no longer match the data this tree makes.
TEST(MlpModel, ShippedDefaultModelsDatasetHashesAgreeAndTheirProbeRegenerates) {
  std::map<std::string, YAML::Node> regenerated;  // by probe command: the four share one dataset
  for (const char* name : {"model1_paper", "model1_extended", "model2_paper", "model2_extended"}) {
    SCOPED_TRACE(name);
    const MlpModel model = MlpModel::load(test::sourcePath(std::string("models/") + name + ".json"));
    const YAML::Node metrics = YAML::LoadFile(test::sourcePath(std::string("models/") + name + ".metrics.json"));
    const YAML::Node golden = YAML::LoadFile(test::sourcePath(std::string("test/data/golden_") + name + ".json"));
    const std::string hash = model.training().data_hash;
    ASSERT_EQ(hash.rfind("sha256:", 0), 0u) << hash;
    EXPECT_EQ(hash.size(), 7u + 64u) << hash;
    EXPECT_EQ(metrics["data_hash"].as<std::string>(), hash);
    ASSERT_TRUE(golden["data_hash"]) << "golden vectors without the data_hash of their model";
    EXPECT_EQ(golden["data_hash"].as<std::string>(), hash);

    const YAML::Node probe = metrics["probe"];
    ASSERT_TRUE(probe.IsMap()) << "no dataset probe in the metrics file: install the model with "
                                  "scripts/run_table1.py --install, which records it";
    EXPECT_EQ("sha256:" + probe["dataset_sha256"].as<std::string>(), hash) << "the probe is of another dataset";
    EXPECT_EQ(probe["source"].as<std::string>(), "sim");
    const std::string command = probe["command"].as<std::string>();
    if (!regenerated.count(command)) {
      const auto t0 = std::chrono::steady_clock::now();
      regenerated[command] = test::regenerateProbe(EDWA_MAKE_DATASET, command, " -j 1 --quiet", EDWA_PROBE_DIR,
                                                   "probe_noise" + probe["noise"].as<std::string>() + ".json");
      std::cout << command << ": regenerated in "
                << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() << " s\n";
    }
    const YAML::Node& side = regenerated[command];
    EXPECT_EQ(side["samples"].as<int>(), probe["samples"].as<int>());
    if (side["sha256"].as<std::string>() != probe["sha256"].as<std::string>()) {
      // Not bit for bit: a build that rounds differently in the last bit (EDWA_NATIVE_ARCH=ON's fused
      // multiply-adds: at most 2e-9 m/s² in the accelerations), or a changed simulator. Each
      // column's mean and RMS, within 1e-6 of its RMS, tell them apart (the 2026-12-13 simulator's
      // torques differ from today's by up to 4.9 N·m on these episodes).
      const YAML::Node columns = probe["columns_mean_rms"];
      ASSERT_TRUE(columns.IsMap()) << "the probe differs bit for bit and has no column fingerprints to compare";
      const Dataset data = readDataset(std::string(EDWA_PROBE_DIR) + "/probe_noise" + probe["noise"].as<std::string>() + ".json");
      for (const auto& kv : columns) {
        const std::string column = kv.first.as<std::string>();
        const double mean = kv.second[0].as<double>(), rms = kv.second[1].as<double>();
        const std::vector<float>& values = data.column(column).values;
        double sum = 0.0, sum_sq = 0.0;
        for (const float x : values) sum += x, sum_sq += static_cast<double>(x) * x;
        const double n = static_cast<double>(values.size()), tolerance = 1e-6 * rms + 1e-12;
        EXPECT_NEAR(sum / n, mean, tolerance)
            << column << ": make_dataset no longer generates the data " << name << " was trained on (" << hash
            << "): regenerate the dataset and the defaults (scripts/run_table1.py --force --install, models/README.md)";
        EXPECT_NEAR(std::sqrt(sum_sq / n), rms, tolerance) << column;
      }
      std::cout << "  " << name << ": the probe differs from the recorded one bit for bit but not in its "
                << columns.size() << " columns' mean and RMS (within 1e-6 of the RMS): a build with other rounding\n";
    }
    EXPECT_EQ(side["episodes"].as<int>(), probe["episodes"].as<int>());
  }
}

TEST(MlpModel, MissingFileNamesThePath) {
  try {
    MlpModel::load("/nonexistent/model.json");
    FAIL() << "loaded a missing file";
  } catch (const InvalidInput& err) {
    EXPECT_NE(std::string(err.what()).find("/nonexistent/model.json"), std::string::npos) << err.what();
  }
}

TEST(MlpModel, TruncatedFileIsACorruptOrTruncatedError) {
  const std::string text = validText();
  for (double keep : {0.0, 0.1, 0.5, 0.9, 0.999}) {
    const std::string cut = text.substr(0, static_cast<std::size_t>(keep * text.size()));
    const std::string message = errorOf(cut);
    ASSERT_FALSE(message.empty()) << "kept " << keep;
    EXPECT_NE(message.find("bad.json"), std::string::npos) << message;
    EXPECT_NE(message.find("corrupt or truncated"), std::string::npos) << message;
  }
}

TEST(MlpModel, CorruptBytesAreAnError) {
  std::string text = validText();
  // Overwrite a stretch in the middle of the weights with binary garbage.
  const std::size_t at = text.find("\"layers\"") + 200;
  for (std::size_t i = 0; i < 40; ++i) text[at + i] = static_cast<char>(0x80 + (i * 37) % 120);
  EXPECT_FALSE(errorOf(text).empty());
  EXPECT_ERROR_MENTIONS("\x89PNG\r\n\x1a\n binary", "bad.json");
}

TEST(MlpModel, WrongFormatVersionTaskOrActivationAreNamed) {
  EXPECT_ERROR_MENTIONS(replaced(validText(), "\"edwa_mlp\"", "\"keras\""), "format", "'keras'", "edwa_mlp");
  EXPECT_ERROR_MENTIONS(replaced(validText(), "\"version\": 1", "\"version\": 3"), "version", "3", "1 or 2");
  EXPECT_ERROR_MENTIONS(replaced(validText(), "\"version\": 1", "\"version\": 0"), "version", "0", "1 or 2");
  EXPECT_ERROR_MENTIONS(replaced(validText(), "\"task\": \"torque\"", "\"task\": \"energy\""), "task", "'energy'");
  EXPECT_ERROR_MENTIONS(replaced(validText(), "\"tanh\"", "\"relu\""), "activation", "'relu'", "tanh");
  EXPECT_ERROR_MENTIONS(replaced(validText(), "\"metrics\"", "\"metrix\""), "metrix", "unknown field");
}

// Version 2: a windowed model 1 (mlp_window), inputs named <feature>[<bin>].
test::TestModelSpec windowSpec() {
  test::TestModelSpec spec;
  spec.task = "com";
  spec.inputs.clear();
  for (const char* f : {"v", "omega", "v_dot", "omega_dot", "tau_r", "tau_l"})
    for (int b = 0; b < 3; ++b) spec.inputs.push_back(std::string(f) + "[" + std::to_string(b) + "]");
  spec.outputs = {"r_x", "r_y", "m"};
  spec.hidden = {8};
  spec.window = R"({"samples": 18, "bins": 3, "period_s": 0.02, "derivative_half_window": 2,)"
                R"( "derivative_order": 2, "residual_std": [0.01, 0.002, 1.5]})";
  return spec;
}

TEST(MlpModel, Version2LoadsAWindowedModelWithItsWindowAndBinnedInputs) {
  const MlpModel m = MlpModel::parse(test::modelJson(windowSpec()), "window.json");
  ASSERT_TRUE(m.windowed());
  EXPECT_EQ(m.window().samples, 18);
  EXPECT_EQ(m.window().bins, 3);
  EXPECT_DOUBLE_EQ(m.window().period_s, 0.02);
  EXPECT_EQ(m.window().firstUsable(), 3);  // half window 2, plus the central difference
  EXPECT_EQ(m.window().usable(), 12);       // 18 - 2 * 3
  EXPECT_EQ(m.window().binSize(), 4);
  ASSERT_EQ(m.window().residual_std.size(), 3);
  EXPECT_FLOAT_EQ(m.window().residual_std[2], 1.5f);
  EXPECT_EQ(m.inputCount(), 18);
  EXPECT_EQ(m.inputs()[4].name, "omega[1]");
  EXPECT_EQ(m.inputs()[4].signal, "omega");
  EXPECT_EQ(m.inputs()[4].bin, 1);
  EXPECT_EQ(m.inputs()[4].unit, "rad/s");
  EXPECT_EQ(m.inputIndex("omega"), -1) << "a windowed model has no per-sample input";
  EXPECT_FALSE(MlpModel::parse(validText(), "v1.json").windowed());
}

TEST(MlpModel, WindowAndVersionMustAgreeAndBinsMustFit) {
  const std::string text = test::modelJson(windowSpec());
  EXPECT_ERROR_MENTIONS(replaced(text, "\"version\": 2", "\"version\": 1"), "window", "version 1", "version 2");
  EXPECT_ERROR_MENTIONS(replaced(validText(), "\"version\": 1", "\"version\": 2"), "window", "missing");
  EXPECT_ERROR_MENTIONS(replaced(text, "\"omega[1]\"", "\"omega[3]\""), "'omega[3]'", "[0, 2]");
  EXPECT_ERROR_MENTIONS(replaced(text, "\"omega[1]\"", "\"omega\""), "'omega'", "<feature>[<bin>]");
  EXPECT_ERROR_MENTIONS(replaced(text, "\"omega[1]\"", "\"omega[x]\""), "'omega[x]'");
  EXPECT_ERROR_MENTIONS(replaced(text, "\"omega[1]\"", "\"spin[1]\""), "'spin[1]'", "known feature");
  EXPECT_ERROR_MENTIONS(replaced(text, "\"bins\": 3", "\"bins\": 5"), "window.bins", "5", "divisor of the 12");
  EXPECT_ERROR_MENTIONS(replaced(text, "\"period_s\": 0.02", "\"period_s\": -0.02"), "period_s", "-0.02");
  EXPECT_ERROR_MENTIONS(replaced(text, "[0.01, 0.002, 1.5]", "[0.01, 0.002]"), "residual_std");
  EXPECT_ERROR_MENTIONS(replaced(text, "\"samples\": 18", "\"samples\": 6"), "samples", "6");
  // A per-sample model may not use binned names.
  EXPECT_ERROR_MENTIONS(replaced(validText(), "\"v\"", "\"v[0]\""), "'v[0]'", "version 2");
}

TEST(MlpModel, LayerSizesMustChainFromInputsToOutputs) {
  test::TestModelSpec spec;
  std::string text = test::modelJson(spec);
  // Drop the first number of the second layer's fourth row: 19 weights where 20 are needed.
  const std::size_t layer1 = text.find("{\"weights\": [", text.find("{\"weights\": [") + 1);
  std::size_t row = text.find('[', layer1 + 13);  // row 0
  for (int r = 0; r < 3; ++r) row = text.find('[', row + 1);  // row 3
  text.erase(row + 1, text.find(", ", row) + 2 - (row + 1));
  EXPECT_ERROR_MENTIONS(text, "layers[1].weights[3]", "19 items", "20 numbers");

  spec.outputs = {"tau_r", "tau_l"};
  std::string three = test::modelJson(spec);
  // An output layer of 2 rows declared against 3 outputs.
  three = replaced(three, "{\"name\": \"tau_l\", \"unit\": \"N*m\"}]",
                   "{\"name\": \"tau_l\", \"unit\": \"N*m\"}, {\"name\": \"i_z\", \"unit\": \"kg*m^2\"}]");
  EXPECT_FALSE(errorOf(three).empty());
}

// A wrong feature count: the feature lists and the normalisation or the layers disagree.
TEST(MlpModel, AWrongFeatureCountIsNamedWithTheCounts) {
  // The input list loses m (6 features) while the normalisation and first layer keep 7.
  const std::string six = replaced(validText(), ", {\"name\": \"m\", \"unit\": \"kg\"}]", "]");
  std::cout << "6 inputs, 7 columns: " << errorOf(six) << "\n";
  EXPECT_ERROR_MENTIONS(six, "bad.json", "input_normalization.mean = 7 items", "a list of 6 numbers");
  // An extra output declared against an output layer of 2 rows.
  const std::string three = replaced(validText(), "{\"name\": \"tau_l\", \"unit\": \"N*m\"}]",
                                     "{\"name\": \"tau_l\", \"unit\": \"N*m\"}, {\"name\": \"i_z\", \"unit\": \"kg*m^2\"}]");
  std::cout << "3 outputs, 2 rows: " << errorOf(three) << "\n";
  EXPECT_ERROR_MENTIONS(three, "bad.json", "output_normalization.mean = 2 items", "a list of 3 numbers");
}

TEST(MlpModel, NonFiniteOrOutOfRangeNumbersAreRejected) {
  const std::string text = validText();
  const std::size_t at = text.find("\"biases\": [") + 11;
  const std::size_t end = text.find(',', at);
  for (const char* bad : {"NaN", ".nan", "Infinity", "1e39"}) {
    std::string t = text;
    t.replace(at, end - at, bad);
    EXPECT_ERROR_MENTIONS(t, "layers[0].biases[0]");
  }
  EXPECT_ERROR_MENTIONS(replaced(validText(), "\"std\": [", "\"std\": [-1.0, "), "input_normalization.std");
  std::string zero = validText();
  const std::size_t s = zero.find("\"std\": [") + 8;
  zero.replace(s, zero.find(',', s) - s, "0");
  EXPECT_ERROR_MENTIONS(zero, "input_normalization.std[0]", "> 0");
}

TEST(MlpModel, FeaturesMustBeKnownWithTheirUnits) {
  EXPECT_ERROR_MENTIONS(replaced(validText(), "\"name\": \"v_dot\"", "\"name\": \"accel\""), "inputs[2].name",
                        "'accel'", "v_dot");
  EXPECT_ERROR_MENTIONS(replaced(validText(), "\"unit\": \"m/s^2\"", "\"unit\": \"g\""), "inputs[2].unit", "'g'",
                        "'m/s^2'");
  EXPECT_ERROR_MENTIONS(replaced(validText(), "\"name\": \"omega\", \"unit\": \"rad/s\"", "\"name\": \"v\", \"unit\": \"m/s\""), "inputs[1].name",
                        "each feature once");
}

TEST(MlpModel, RequireInputsNamesTheMismatchAndTheWrongCount) {
  const MlpModel m = MlpModel::parse(validText(), "valid.json");
  try {
    m.requireInputs(paperInputs(MlpTask::kTorque));  // 4 features to a 7-feature model
    FAIL() << "accepted 4 features for a 7-input model";
  } catch (const InvalidInput& err) {
    const std::string message = err.what();
    EXPECT_NE(message.find("valid.json"), std::string::npos) << message;
    EXPECT_NE(message.find("7 inputs"), std::string::npos) << message;
    EXPECT_NE(message.find("4 inputs"), std::string::npos) << message;
    EXPECT_NE(message.find("the caller lacks [v_dot, omega_dot, m]"), std::string::npos) << message;
  }
  std::vector<std::string> swapped = extendedInputs(MlpTask::kTorque);
  std::swap(swapped[0], swapped[1]);
  try {
    m.requireInputs(swapped);
    FAIL() << "accepted features in another order";
  } catch (const InvalidInput& err) {
    EXPECT_NE(std::string(err.what()).find("different order"), std::string::npos) << err.what();
  }
}

}  // namespace
}  // namespace edwa
