// MlpModel: a trained multi-layer perceptron read from its model file (format `edwa_mlp`,
// version 1 or 2, described in models/README.md): tanh hidden layers, a linear output layer and the
// input/output standardisation it was trained with (DESIGN.md §6). Version 2 adds a `window`:
// the inputs are then per-bin means over a fixed window of samples, named `<feature>[<bin>]`
// (e.g. `tau_r[3]`), and the window says how the samples are taken (MlpWindowSpec).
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
  std::string name;  // e.g. "v_dot", or "v_dot[3]" in a windowed (version 2) model
  std::string unit;  // e.g. "m/s^2"
  std::string signal;  // the catalogue feature: name without its bin, e.g. "v_dot"
  int bin = -1;        // the bin of a windowed input, else -1
};

// How a windowed model's inputs are made (version 2 files, field `window`): the first `samples`
// samples, `period_s` apart, from the first moving sample; the derivatives (v_dot, omega_dot) from
// the estimator's Savitzky–Golay filter (half window, order); the samples where the filter has its
// full window (all but derivative_half_window + 1 at each end) split into `bins` equal bins, each
// input the mean of its signal over its bin. `residual_std` (one per output, same units) is the
// model's error spread on held-out episodes, the estimator's reported uncertainty.
struct MlpWindowSpec {
  int samples = 0;  // 0: not a windowed model (version 1)
  int bins = 0;
  double period_s = 0.0;
  int derivative_half_window = 0;
  int derivative_order = 0;
  Eigen::VectorXf residual_std;
  int firstUsable() const { return derivative_half_window + 1; }
  int usable() const { return samples - 2 * firstUsable(); }
  int binSize() const { return bins > 0 ? usable() / bins : 0; }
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
  bool windowed() const { return window_.samples > 0; }
  const MlpWindowSpec& window() const { return window_; }

  static constexpr const char* kFormat = "edwa_mlp";
  static constexpr int kVersion = 2;          // the newest this build reads
  static constexpr int kOldestVersion = 1;    // version 1: per-sample models, no window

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
  MlpWindowSpec window_;
};

// Path of a shipped model file: $EDWA_MODEL_DIR/<file_name> when that variable is set, else the
// package's models/<file_name> (as defaultSgvConfigPath() does for config/).
std::string defaultModelPath(const std::string& file_name);

}  // namespace edwa
