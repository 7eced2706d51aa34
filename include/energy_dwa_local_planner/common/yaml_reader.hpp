// YamlReader: reads a YAML file with errors that name the file, the field path and the value.
// A thin layer over yaml-cpp so every config loader reports problems the same way.
#pragma once

#include <initializer_list>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace edwa {

class YamlReader {
 public:
  // Bounds on what a document may make us read: its size, and its node count with every alias
  // expanded (an alias-amplified 412 KB file would otherwise expand to millions of nodes).
  static constexpr std::size_t kMaxBytes = 16u << 20;
  static constexpr std::size_t kNodesPerByte = 1;  // expanded nodes allowed per byte of text, plus:
  static constexpr std::size_t kMinNodeBudget = 10000;

  // Throws InvalidInput when the file cannot be read, is larger than kMaxBytes, is not valid
  // YAML, repeats a key within a mapping (yaml-cpp would keep the first silently), or expands to
  // more nodes than its size allows.
  static YamlReader fromFile(const std::string& path);
  static YamlReader fromString(const std::string& text, const std::string& origin);

  // Field path of this node, e.g. "config/sgv.yaml: motor.idle_power_w".
  std::string where(const std::string& key = "") const;

  bool has(const std::string& key) const;
  bool isList(const std::string& key) const;  // present and a sequence
  YamlReader child(const std::string& key) const;  // required mapping
  std::vector<YamlReader> sequence(const std::string& key) const;  // required sequence
  std::vector<std::string> keys() const;            // keys of this mapping

  double number(const std::string& key) const;                  // required, finite
  double number(const std::string& key, double fallback) const;  // optional, finite if present
  // A whole number (`rays: 2.5` is an error, not 2) within int's range; ranges are validate()'s.
  int integer(const std::string& key) const;
  int integer(const std::string& key, int fallback) const;
  // Required list of finite numbers; `count` > 0 also requires exactly that many.
  std::vector<double> numbers(const std::string& key, std::size_t count = 0) const;
  // This node itself as a list of numbers (for lists of lists, e.g. waypoints).
  std::vector<double> asNumbers(std::size_t count = 0) const;
  std::string text(const std::string& key) const;               // required scalar
  std::string text(const std::string& key, const std::string& fallback) const;
  std::string scalarText() const;  // this node itself as text (items of a list of names)
  bool flag(const std::string& key, bool fallback) const;

  // Rejects keys not in `allowed`, so a misspelt parameter is an error rather than ignored.
  void allowOnly(std::initializer_list<const char*> allowed) const;

 private:
  YamlReader(YAML::Node node, std::string origin, std::string path);
  YAML::Node node_;
  std::string origin_;  // file name or other source
  std::string path_;    // dotted path inside the document
};

}  // namespace edwa
