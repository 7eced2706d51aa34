#include "energy_dwa_local_planner/common/yaml_reader.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "energy_dwa_local_planner/common/invalid_input.hpp"

namespace edwa {

YamlReader::YamlReader(YAML::Node node, std::string origin, std::string path)
    : node_(std::move(node)), origin_(std::move(origin)), path_(std::move(path)) {}

namespace {

// Walks the document as the readers will (aliases expanded), within `budget` nodes, and rejects
// a key repeated within one mapping. Iterative: the depth is yaml-cpp's to bound.
void checkDocument(const YAML::Node& root, const std::string& origin, std::size_t budget, std::size_t bytes) {
  std::vector<std::pair<YAML::Node, std::string>> stack{{root, ""}};
  std::size_t visited = 0;
  while (!stack.empty()) {
    const YAML::Node node = stack.back().first;
    const std::string path = std::move(stack.back().second);
    stack.pop_back();
    if (++visited > budget)
      throw InvalidInput(origin + ": document", "more than " + std::to_string(budget) + " nodes once its aliases are expanded",
                         "at most " + std::to_string(budget) + " for its " + std::to_string(bytes) + " bytes");
    if (node.IsMap()) {
      std::set<std::string> keys;
      for (const auto& kv : node) {
        const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : std::string("<non-scalar key>");
        if (!keys.insert(key).second)
          throw InvalidInput(origin + ": " + (path.empty() ? "" : path + ".") + key,
                             "repeated (line " + std::to_string(kv.first.Mark().line + 1) + ")",
                             "each key once per mapping (YAML keeps only one of them)");
        stack.emplace_back(kv.second, path.empty() ? key : path + "." + key);
      }
    } else if (node.IsSequence()) {
      for (std::size_t i = node.size(); i-- > 0;) stack.emplace_back(node[i], path + "[" + std::to_string(i) + "]");
    }
  }
}

}  // namespace

YamlReader YamlReader::fromFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InvalidInput("file", "'" + path + "'", "a readable YAML file");
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size > static_cast<std::streamoff>(kMaxBytes))
    throw InvalidInput(path + ": file size", std::to_string(size) + " bytes", "at most " + std::to_string(kMaxBytes) + " bytes");
  in.seekg(0, std::ios::beg);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return fromString(buffer.str(), path);
}

YamlReader YamlReader::fromString(const std::string& text, const std::string& origin) {
  if (text.size() > kMaxBytes)
    throw InvalidInput(origin + ": size", std::to_string(text.size()) + " bytes", "at most " + std::to_string(kMaxBytes) + " bytes");
  try {
    YAML::Node root = YAML::Load(text);
    if (!root.IsMap())
      throw InvalidInput(origin + ": document", root.IsNull() ? "empty" : "not a mapping",
                         "a YAML mapping at the top level");
    checkDocument(root, origin, kMinNodeBudget + kNodesPerByte * text.size(), text.size());
    return YamlReader(root, origin, "");
  } catch (const YAML::Exception& err) {
    throw InvalidInput(origin + ": YAML syntax", "line " + std::to_string(err.mark.line + 1),
                       "valid YAML (" + err.msg + ")");
  }
}

std::string YamlReader::where(const std::string& key) const {
  std::string full = path_;
  if (!key.empty()) full += (full.empty() || key[0] == '[' ? "" : ".") + key;
  return origin_ + ": " + (full.empty() ? "<top>" : full);
}

bool YamlReader::has(const std::string& key) const { return node_.IsMap() && node_[key]; }

bool YamlReader::isList(const std::string& key) const { return has(key) && node_[key].IsSequence(); }

YamlReader YamlReader::child(const std::string& key) const {
  if (!has(key)) throw InvalidInput(where(key), "missing", "a mapping");
  YAML::Node sub = node_[key];
  if (!sub.IsMap()) throw InvalidInput(where(key), "not a mapping", "a mapping of fields");
  return YamlReader(sub, origin_, path_.empty() ? key : path_ + "." + key);
}

std::vector<YamlReader> YamlReader::sequence(const std::string& key) const {
  if (!has(key)) throw InvalidInput(where(key), "missing", "a list");
  YAML::Node sub = node_[key];
  if (!sub.IsSequence()) throw InvalidInput(where(key), "not a list", "a list");
  std::vector<YamlReader> out;
  const std::string base = path_.empty() ? key : path_ + "." + key;
  for (std::size_t i = 0; i < sub.size(); ++i)
    out.push_back(YamlReader(sub[i], origin_, base + "[" + std::to_string(i) + "]"));
  return out;
}

std::vector<std::string> YamlReader::keys() const {
  std::vector<std::string> out;
  if (!node_.IsMap()) return out;
  for (const auto& kv : node_) out.push_back(kv.first.as<std::string>());
  return out;
}

double YamlReader::number(const std::string& key) const {
  if (!has(key)) throw InvalidInput(where(key), "missing", "a number");
  const YAML::Node value = node_[key];
  if (!value.IsScalar()) throw InvalidInput(where(key), "not a scalar", "a number");
  double out = 0.0;
  try {
    out = value.as<double>();
  } catch (const YAML::Exception&) {
    throw InvalidInput(where(key), "'" + value.Scalar() + "'", "a number");
  }
  if (!std::isfinite(out)) throw InvalidInput(where(key), value.Scalar(), "a finite number");
  return out;
}

double YamlReader::number(const std::string& key, double fallback) const {
  return has(key) ? number(key) : fallback;
}

int YamlReader::integer(const std::string& key) const {
  const double x = number(key);
  if (x != std::floor(x) || std::abs(x) > 2147483647.0) throw InvalidInput(where(key), formatNumber(x), "a whole number");
  return static_cast<int>(x);
}

int YamlReader::integer(const std::string& key, int fallback) const { return has(key) ? integer(key) : fallback; }

std::vector<double> YamlReader::numbers(const std::string& key, std::size_t count) const {
  if (!has(key)) throw InvalidInput(where(key), "missing", "a list of numbers");
  return YamlReader(node_[key], origin_, path_.empty() ? key : path_ + "." + key).asNumbers(count);
}

std::vector<double> YamlReader::asNumbers(std::size_t count) const {
  const std::string expected = count ? "a list of " + std::to_string(count) + " numbers" : "a list of numbers";
  if (!node_.IsSequence()) throw InvalidInput(where(), "not a list", expected);
  if (count && node_.size() != count) throw InvalidInput(where(), std::to_string(node_.size()) + " items", expected);
  std::vector<double> out;
  for (std::size_t i = 0; i < node_.size(); ++i) {
    const std::string item = where() + "[" + std::to_string(i) + "]";
    double value = 0.0;
    try {
      value = node_[i].as<double>();
    } catch (const YAML::Exception&) {
      throw InvalidInput(item, "'" + (node_[i].IsScalar() ? node_[i].Scalar() : std::string("?")) + "'", "a number");
    }
    if (!std::isfinite(value)) throw InvalidInput(item, formatNumber(value), "a finite number");
    out.push_back(value);
  }
  return out;
}

std::string YamlReader::text(const std::string& key) const {
  if (!has(key)) throw InvalidInput(where(key), "missing", "a text value");
  const YAML::Node value = node_[key];
  if (!value.IsScalar()) throw InvalidInput(where(key), "not a scalar", "a text value");
  return value.Scalar();
}

std::string YamlReader::text(const std::string& key, const std::string& fallback) const {
  return has(key) ? text(key) : fallback;
}

std::string YamlReader::scalarText() const {
  if (!node_.IsScalar()) throw InvalidInput(where(), "not a scalar", "a text value");
  return node_.Scalar();
}

bool YamlReader::flag(const std::string& key, bool fallback) const {
  if (!has(key)) return fallback;
  try {
    return node_[key].as<bool>();
  } catch (const YAML::Exception&) {
    throw InvalidInput(where(key), "'" + text(key) + "'", "true or false");
  }
}

void YamlReader::allowOnly(std::initializer_list<const char*> allowed) const {
  for (const std::string& key : keys()) {
    const bool known = std::any_of(allowed.begin(), allowed.end(),
                                   [&](const char* a) { return key == a; });
    if (!known) {
      std::string list;
      for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
      throw InvalidInput(where(key), "unknown field", "one of: " + list);
    }
  }
}

}  // namespace edwa
