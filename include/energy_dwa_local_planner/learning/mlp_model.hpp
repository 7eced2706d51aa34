// MlpModel: a trained multi-layer perceptron read from its model file (format `edwa_mlp`,
// version 1, described in models/README.md): tanh hidden layers, a linear output layer and the
// input/output standardisation it was trained with (DESIGN.md §6).
//
//   y = out_mean + out_std ⊙ (W_L tanh(… tanh(W_1 (x − in_mean) ⊘ in_std + b_1) …) + b_L)
//
// The file is validated completely at load: format and version, task, activation, feature names
// (known ones, with their units, see feature_catalog.hpp), layer sizes chained from the inputs to
// the outputs, finite weights and positive standard deviations. Every error is an InvalidInput
// naming the file, the field, the value and what was expected. Evaluation lives in
// mlp_evaluator.hpp.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "energy_dwa_local_planner/learning/feature_catalog.hpp"

namespace edwa {

struct MlpFeature {
  std::string name;  // e.g. "v_dot"
  std::string unit;  // e.g. "m/s^2"
};

struct MlpLayer {
  Eigen::MatrixXf weights;  // out × in
  Eigen::VectorXf biases;   // out
};

// Provenance written by scripts/train.py; informative, not used to evaluate.
struct MlpTrainingInfo {
  std::string data_hash;    // "sha256:…" of the training dataset's columns
  std::string source;       // model | sim
  std::string noise;        // noise type of the training data
  std::string feature_set;  // paper | extended
  std::uint64_t seed = 0;
  int epochs = 0;
};

class MlpModel {
 public:
  // Reads and validates a model file; InvalidInput names the file, field, value and expectation.
  static MlpModel load(const std::string& path);
  // The same from text; `origin` names it in errors (e.g. the file it came from).
  static MlpModel parse(const std::string& text, const std::string& origin);

  const std::string& name() const { return name_; }
  const std::string& origin() const { return origin_; }
  MlpTask task() const { return task_; }
  int inputCount() const { return static_cast<int>(inputs_.size()); }
  int outputCount() const { return static_cast<int>(outputs_.size()); }
  const std::vector<MlpFeature>& inputs() const { return inputs_; }
  const std::vector<MlpFeature>& outputs() const { return outputs_; }
  std::vector<std::string> inputNames() const;
  std::vector<std::string> outputNames() const;
  // Row of `name` in the input matrix, or -1.
  int inputIndex(const std::string& name) const;
  int outputIndex(const std::string& name) const;

  // Throws InvalidInput unless the model's inputs are exactly `names`, in that order (the rows
  // the caller will fill); the message lists both and what is missing or extra.
  void requireInputs(const std::vector<std::string>& names) const;

  const std::vector<MlpLayer>& layers() const { return layers_; }  // hidden (tanh) ..., output
  const Eigen::VectorXf& inputMean() const { return input_mean_; }
  const Eigen::VectorXf& inputStd() const { return input_std_; }
  const Eigen::VectorXf& outputMean() const { return output_mean_; }
  const Eigen::VectorXf& outputStd() const { return output_std_; }
  const MlpTrainingInfo& training() const { return training_; }

  static constexpr const char* kFormat = "edwa_mlp";
  static constexpr int kVersion = 1;

 private:
  MlpModel() = default;
  std::string name_;
  std::string origin_;
  MlpTask task_ = MlpTask::kTorque;
  std::vector<MlpFeature> inputs_;
  std::vector<MlpFeature> outputs_;
  std::vector<MlpLayer> layers_;
  Eigen::VectorXf input_mean_, input_std_, output_mean_, output_std_;
  MlpTrainingInfo training_;
};

// Path of a shipped model file: $EDWA_MODEL_DIR/<file_name> when that variable is set, else the
// package's models/<file_name> (as defaultSgvConfigPath() does for config/).
std::string defaultModelPath(const std::string& file_name);

}  // namespace edwa
