// Helpers shared by the core tests: the shipped config and the paper's reference tables.
#pragma once

#include <string>

#include <yaml-cpp/yaml.h>

#include "energy_dwa_local_planner/sgv_config.hpp"

namespace edwa::test {

inline std::string sourcePath(const std::string& relative) {
  return std::string(EDWA_SOURCE_DIR) + "/" + relative;
}

inline const SgvConfig& shippedConfig() {
  static const SgvConfig config = loadSgvConfig(sourcePath("config/sgv.yaml"));
  return config;
}

// reference/paper_tables.json (a copy of the paper's Tables 1-3), parsed with yaml-cpp.
inline YAML::Node paperTables() { return YAML::LoadFile(sourcePath("reference/paper_tables.json")); }

}  // namespace edwa::test
