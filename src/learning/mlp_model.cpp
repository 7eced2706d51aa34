#include "energy_dwa_local_planner/learning/mlp_model.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <optional>
#include <utility>
#include <sstream>

#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/common/yaml_reader.hpp"

namespace edwa {
namespace {

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return "[" + out + "]";
}

// "tau_r[3]" -> ("tau_r", 3); "tau_r" -> ("tau_r", -1); a malformed bin -> ("", -2).
std::pair<std::string, int> splitBin(const std::string& name) {
  const std::size_t open = name.find('[');
  if (open == std::string::npos) return {name, -1};
  if (open == 0 || name.back() != ']' || open + 2 >= name.size()) return {"", -2};
  const std::string digits = name.substr(open + 1, name.size() - open - 2);
  if (digits.size() > 6 || digits.find_first_not_of("0123456789") != std::string::npos) return {"", -2};
  return {name.substr(0, open), std::stoi(digits)};
}

// Feature list of the model file: known names with their catalogue units, no duplicates. With
// `bins` > 0 (a windowed model, inputs only) every name is `<feature>[<bin>]`, bin in [0, bins).
std::vector<MlpFeature> readFeatures(const YamlReader& root, const std::string& key, int bins) {
  const std::vector<YamlReader> items = root.sequence(key);
  if (items.empty()) throw InvalidInput(root.where(key), "an empty list", "at least one feature");
  std::vector<MlpFeature> out;
  for (const YamlReader& item : items) {
    item.allowOnly({"name", "unit", "description"});
    MlpFeature f;
    f.name = item.text("name");
    f.unit = item.text("unit");
    const std::pair<std::string, int> split = splitBin(f.name);
    f.signal = split.first;
    f.bin = split.second;
    if (bins > 0 && (f.bin < 0 || f.bin >= bins))
      throw InvalidInput(item.where("name"), "'" + f.name + "'",
                         "<feature>[<bin>] with bin in [0, " + std::to_string(bins - 1) + "] (the window's bins)");
    if (bins == 0 && f.bin != -1)
      throw InvalidInput(item.where("name"), "'" + f.name + "'",
                         "a feature without a bin (binned inputs need a version 2 file with a window)");
    const FeatureInfo* known = findFeature(f.signal);
    if (!known) throw InvalidInput(item.where("name"), "'" + f.name + "'", "a known feature: " + knownFeatureNames());
    if (f.unit != known->unit)
      throw InvalidInput(item.where("unit"), "'" + f.unit + "'",
                         "'" + std::string(known->unit) + "' (the unit of " + f.signal + ")");
    for (const MlpFeature& seen : out)
      if (seen.name == f.name) throw InvalidInput(item.where("name"), "'" + f.name + "'", "each feature once");
    out.push_back(f);
  }
  return out;
}

float toFloat(double value, const std::string& field) {
  if (std::abs(value) > std::numeric_limits<float>::max())
    throw InvalidInput(field, formatNumber(value), "a finite float32 value");
  return static_cast<float>(value);
}

Eigen::VectorXf readVector(const YamlReader& node, const std::string& key, std::size_t count, bool positive) {
  const std::vector<double> values = node.numbers(key, count);
  Eigen::VectorXf out(static_cast<Eigen::Index>(count));
  for (std::size_t i = 0; i < count; ++i) {
    const std::string field = node.where(key) + "[" + std::to_string(i) + "]";
    if (positive) requirePositive(values[i], field);
    // A spread must stay positive in float32: 1e-300 becomes 0 there (and a subnormal divides to inf).
    if (positive && values[i] < std::numeric_limits<float>::min())
      throw InvalidInput(field, formatNumber(values[i]),
                         "a value >= " + formatNumber(std::numeric_limits<float>::min()) + " (positive in float32)");
    out[static_cast<Eigen::Index>(i)] = toFloat(values[i], field);
  }
  return out;
}

void readNormalization(const YamlReader& root, const std::string& key, std::size_t count, Eigen::VectorXf& mean,
                       Eigen::VectorXf& std) {
  const YamlReader node = root.child(key);
  node.allowOnly({"mean", "std"});
  mean = readVector(node, "mean", count, false);
  std = readVector(node, "std", count, true);
}

int readInteger(const YamlReader& node, const std::string& key, double lo, double hi) {
  const double value = node.number(key);  // (not integer(): the message gives the range)
  if (value != std::floor(value) || value < lo || value > hi)
    throw InvalidInput(node.where(key), formatNumber(value),
                       "an integer in [" + formatNumber(lo) + ", " + formatNumber(hi) + "]");
  return static_cast<int>(value);
}

std::vector<MlpLayer> readLayers(const YamlReader& root, int inputs, int outputs) {
  const std::vector<YamlReader> items = root.sequence("layers");
  if (items.empty()) throw InvalidInput(root.where("layers"), "an empty list", "at least the output layer");
  std::vector<MlpLayer> out;
  std::size_t width = static_cast<std::size_t>(inputs);
  for (std::size_t l = 0; l < items.size(); ++l) {
    const YamlReader& item = items[l];
    item.allowOnly({"weights", "biases"});
    const std::vector<YamlReader> rows = item.sequence("weights");
    const bool last = l + 1 == items.size();
    if (rows.empty() || (last && rows.size() != static_cast<std::size_t>(outputs)))
      throw InvalidInput(item.where("weights"), std::to_string(rows.size()) + " rows",
                         last ? std::to_string(outputs) + " rows (one per output of the model)"
                              : std::string("at least one row (one per neuron)"));
    MlpLayer layer;
    layer.weights.resize(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(width));
    for (std::size_t r = 0; r < rows.size(); ++r) {
      // Each row has one weight per output of the previous layer (or per input feature).
      const std::vector<double> values = rows[r].asNumbers(width);
      for (std::size_t c = 0; c < width; ++c)
        layer.weights(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) =
            toFloat(values[c], rows[r].where() + "[" + std::to_string(c) + "]");
    }
    layer.biases = readVector(item, "biases", rows.size(), false);
    width = rows.size();
    out.push_back(std::move(layer));
  }
  return out;
}

}  // namespace

MlpModel MlpModel::load(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InvalidInput("model file", "'" + path + "'", "a readable edwa_mlp model file (JSON)");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return parse(buffer.str(), path);
}

MlpModel MlpModel::parse(const std::string& text, const std::string& origin) {
  // yaml-cpp reads JSON (a subset of YAML 1.2); a truncated file fails here, with the line.
  std::optional<YamlReader> parsed;
  try {
    parsed.emplace(YamlReader::fromString(text, origin));
  } catch (const InvalidInput& err) {
    throw InvalidInput(origin + ": document", "corrupt or truncated (" + std::string(err.what()) + ")",
                       "a complete edwa_mlp model file (JSON)");
  }
  const YamlReader& root = *parsed;
  root.allowOnly({"format", "version", "name", "task", "description", "activation", "window", "inputs", "outputs",
                  "input_normalization", "output_normalization", "layers", "training", "metrics"});
  if (root.text("format") != kFormat)
    throw InvalidInput(root.where("format"), "'" + root.text("format") + "'", std::string("'") + kFormat + "'");
  const int version = readInteger(root, "version", 0, 1e6);
  if (version < kOldestVersion || version > kVersion)
    throw InvalidInput(root.where("version"), std::to_string(version),
                       "version " + std::to_string(kOldestVersion) + " or " + std::to_string(kVersion) +
                           " (the ones this build reads)");
  if (version == 1 && root.has("window"))
    throw InvalidInput(root.where("window"), "present in a version 1 file", "version 2 for a windowed model");
  if (version == 2 && !root.has("window"))
    throw InvalidInput(root.where("window"), "missing", "a window (version 2 files are windowed models)");
  MlpModel m;
  m.origin_ = origin;
  m.name_ = root.text("name");
  if (m.name_.empty()) throw InvalidInput(root.where("name"), "''", "a non-empty name");
  m.task_ = parseMlpTask(root.text("task"), root.where("task"));
  if (root.text("activation") != "tanh")
    throw InvalidInput(root.where("activation"), "'" + root.text("activation") + "'",
                       "'tanh' (the hidden-layer activation of paper Table 1)");
  if (version == 2) {
    const YamlReader w = root.child("window");
    w.allowOnly({"samples", "bins", "period_s", "derivative_half_window", "derivative_order", "residual_std"});
    MlpWindowSpec& spec = m.window_;
    spec.derivative_half_window = readInteger(w, "derivative_half_window", 1, 50);
    spec.derivative_order = readInteger(w, "derivative_order", 1, 2 * spec.derivative_half_window);
    spec.samples = readInteger(w, "samples", 2 * spec.firstUsable() + 1, 1e6);
    spec.bins = readInteger(w, "bins", 1, spec.usable());
    if (spec.usable() % spec.bins != 0)
      throw InvalidInput(w.where("bins"), std::to_string(spec.bins),
                         "a divisor of the " + std::to_string(spec.usable()) +
                             " samples with a full filter window (samples - 2 (derivative_half_window + 1))");
    spec.period_s = w.number("period_s");
    requirePositive(spec.period_s, w.where("period_s"));
  }
  m.inputs_ = readFeatures(root, "inputs", m.window_.bins);
  m.outputs_ = readFeatures(root, "outputs", 0);
  if (m.windowed()) m.window_.residual_std = readVector(root.child("window"), "residual_std", m.outputs_.size(), true);
  readNormalization(root, "input_normalization", m.inputs_.size(), m.input_mean_, m.input_std_);
  readNormalization(root, "output_normalization", m.outputs_.size(), m.output_mean_, m.output_std_);
  m.layers_ = readLayers(root, m.inputCount(), m.outputCount());

  const YamlReader training = root.child("training");
  m.training_.data_hash = training.text("data_hash");
  m.training_.seed = static_cast<std::uint64_t>(readInteger(training, "seed", 0, 2147483647.0));
  m.training_.epochs = readInteger(training, "epochs", 0, 1e9);
  m.training_.source = training.text("source", "");
  m.training_.noise = training.text("noise", "");
  m.training_.feature_set = training.text("feature_set", "");
  return m;
}

std::vector<std::string> MlpModel::inputNames() const {
  std::vector<std::string> out;
  for (const MlpFeature& f : inputs_) out.push_back(f.name);
  return out;
}

std::vector<std::string> MlpModel::outputNames() const {
  std::vector<std::string> out;
  for (const MlpFeature& f : outputs_) out.push_back(f.name);
  return out;
}

int MlpModel::inputIndex(const std::string& name) const {
  for (std::size_t i = 0; i < inputs_.size(); ++i)
    if (inputs_[i].name == name) return static_cast<int>(i);
  return -1;
}

int MlpModel::outputIndex(const std::string& name) const {
  for (std::size_t i = 0; i < outputs_.size(); ++i)
    if (outputs_[i].name == name) return static_cast<int>(i);
  return -1;
}

void MlpModel::requireInputs(const std::vector<std::string>& names) const {
  const std::vector<std::string> have = inputNames();
  if (have == names) return;
  std::vector<std::string> missing, extra;
  for (const std::string& n : names)
    if (std::find(have.begin(), have.end(), n) == have.end()) missing.push_back(n);
  for (const std::string& n : have)
    if (std::find(names.begin(), names.end(), n) == names.end()) extra.push_back(n);
  std::string detail = std::to_string(have.size()) + " inputs " + joined(have);
  std::string expected = std::to_string(names.size()) + " inputs " + joined(names) + " (what the caller provides";
  if (!missing.empty()) expected += "; the model lacks " + joined(missing);
  if (!extra.empty()) expected += "; the caller lacks " + joined(extra);
  if (missing.empty() && extra.empty()) expected += "; same features, different order";
  throw InvalidInput(origin_ + ": inputs", detail, expected + ")");
}

std::string defaultModelPath(const std::string& file_name) {
  const char* dir = std::getenv("EDWA_MODEL_DIR");
  return std::string(dir && *dir ? dir : EDWA_SOURCE_DIR "/models") + "/" + file_name;
}

}  // namespace edwa
