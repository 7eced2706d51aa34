// Helpers for the MLP tests: model files written from random weights, and a double-precision
// reference evaluation with Eigen's matrix products.
#pragma once

#include <cmath>
#include <cstdio>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "energy_dwa_local_planner/learning/feature_catalog.hpp"
#include "energy_dwa_local_planner/learning/mlp_model.hpp"

namespace edwa::test {

struct TestModelSpec {
  std::string task = "torque";
  std::vector<std::string> inputs = {"v", "omega", "v_dot", "omega_dot", "r_x", "r_y", "m"};
  std::vector<int> hidden = {20, 40, 40};
  std::vector<std::string> outputs = {"tau_r", "tau_l"};
  unsigned seed = 1;
  std::string window;  // non-empty: a windowed model (version 2), this JSON object as its window
};

inline std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.9g", v);
  return buf;
}

inline std::string features(const std::vector<std::string>& names) {
  std::string out = "[";
  for (std::size_t i = 0; i < names.size(); ++i) {
    const FeatureInfo* f = findFeature(names[i].substr(0, names[i].find('[')));  // "v[3]": v's unit
    out += std::string(i ? ", " : "") + "{\"name\": \"" + names[i] + "\", \"unit\": \"" + (f ? f->unit : "?") + "\"}";
  }
  return out + "]";
}

// A complete, valid model file with weights ~ U(−s, s), s = 1/√fan_in, and non-trivial
// normalisation, in the format scripts/train.py writes.
inline std::string modelJson(const TestModelSpec& spec) {
  std::mt19937 rng(spec.seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const auto list = [&](std::size_t n, double scale, double offset) {
    std::string out = "[";
    for (std::size_t i = 0; i < n; ++i) out += (i ? ", " : "") + num(offset + scale * u(rng));
    return out + "]";
  };
  std::ostringstream o;
  o << "{\n  \"format\": \"edwa_mlp\",\n  \"version\": " << (spec.window.empty() ? 1 : 2)
    << ",\n  \"name\": \"test_model\",\n  \"task\": \"" << spec.task << "\",\n  \"activation\": \"tanh\",\n";
  if (!spec.window.empty()) o << "  \"window\": " << spec.window << ",\n";
  o << "  \"inputs\": " << features(spec.inputs) << ",\n  \"outputs\": " << features(spec.outputs) << ",\n";
  o << "  \"input_normalization\": {\"mean\": " << list(spec.inputs.size(), 0.5, 0.0)
    << ", \"std\": " << list(spec.inputs.size(), 0.4, 1.0) << "},\n";
  o << "  \"output_normalization\": {\"mean\": " << list(spec.outputs.size(), 2.0, 0.0)
    << ", \"std\": " << list(spec.outputs.size(), 1.0, 3.0) << "},\n";
  o << "  \"layers\": [\n";
  std::vector<int> sizes = {static_cast<int>(spec.inputs.size())};
  sizes.insert(sizes.end(), spec.hidden.begin(), spec.hidden.end());
  sizes.push_back(static_cast<int>(spec.outputs.size()));
  for (std::size_t l = 0; l + 1 < sizes.size(); ++l) {
    const double scale = 1.5 / std::sqrt(static_cast<double>(sizes[l]));
    o << "    {\"weights\": [";
    for (int r = 0; r < sizes[l + 1]; ++r) o << (r ? ", " : "") << list(static_cast<std::size_t>(sizes[l]), scale, 0.0);
    o << "], \"biases\": " << list(static_cast<std::size_t>(sizes[l + 1]), 0.3, 0.0) << "}"
      << (l + 2 < sizes.size() ? "," : "") << "\n";
  }
  o << "  ],\n  \"training\": {\"data_hash\": \"sha256:test\", \"seed\": 3, \"epochs\": 7, \"source\": \"test\"},\n";
  o << "  \"metrics\": {\"note\": \"random weights\"}\n}\n";
  return o.str();
}

// The model in double precision through Eigen's matrix products and std::tanh.
inline Eigen::MatrixXd referenceOutputs(const MlpModel& m, const Eigen::MatrixXd& x) {
  Eigen::MatrixXd h = (x.colwise() - m.inputMean().cast<double>()).array().colwise() / m.inputStd().cast<double>().array();
  for (std::size_t l = 0; l < m.layers().size(); ++l) {
    const MlpLayer& layer = m.layers()[l];
    h = (layer.weights.cast<double>() * h).colwise() + layer.biases.cast<double>();
    if (l + 1 < m.layers().size()) h = h.array().tanh().matrix();
  }
  return (h.array().colwise() * m.outputStd().cast<double>().array()).colwise() + m.outputMean().cast<double>().array();
}

// Inputs spread over mean ± 3 std of each feature.
inline Eigen::MatrixXf randomInputs(const MlpModel& m, Eigen::Index n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-3.0f, 3.0f);
  Eigen::MatrixXf x(m.inputCount(), n);
  for (Eigen::Index c = 0; c < n; ++c)
    for (int i = 0; i < m.inputCount(); ++i) x(i, c) = m.inputMean()[i] + u(rng) * m.inputStd()[i];
  return x;
}

}  // namespace edwa::test
