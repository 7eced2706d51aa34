// One default per parameter, and ranges that are validation's: PlannerParams' initialisers,
// config/planner.yaml, cfg/EnergyDWAPlanner.cfg (the generated EnergyDWAPlannerConfig),
// config/move_base_energy_dwa.yaml's planner section, every launch file's planner arguments and
// the README's tables all give the same default; the cfg sets no clamping range and each
// description's "valid: ..." is what PlannerParams::validate accepts; and the shipped move_base
// configuration's recovery behaviours clear the obstacle layers its costmaps have. Fails as soon
// as one of them drifts. No ROS master.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "../support/test_config.hpp"
#include "energy_dwa_local_planner/EnergyDWAPlannerConfig.h"
#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/ros/planner_params_ros.hpp"

namespace edwa {
namespace {

using Config = energy_dwa_local_planner::EnergyDWAPlannerConfig;

PlannerParams shipped() { return loadPlannerParams(test::sourcePath("config/planner.yaml")); }

std::string readText(const std::string& relative) {
  std::ifstream in(test::sourcePath(relative));
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

bool isPlannerParam(const std::string& name) {
  return std::find(plannerParamNames().begin(), plannerParamNames().end(), name) != plannerParamNames().end();
}

// A parameter's value in config/planner.yaml as text a person would write ("0.8", "true", "physics",
// "", a list's items separated by spaces: "oscillation obstacle ...").
std::string yamlText(const std::string& name) {
  const YAML::Node n = YAML::LoadFile(test::sourcePath("config/planner.yaml"))[name];
  if (n && n.IsSequence()) return criticListText(n.as<std::vector<std::string>>());
  return n ? n.Scalar() : "<missing>";
}

// Whether a value written somewhere else means the same as planner.yaml's for `name`.
bool sameValue(const std::string& name, std::string text) {
  for (const char quote : {'`', '\'', '"'}) text.erase(std::remove(text.begin(), text.end(), quote), text.end());
  std::string ours = yamlText(name);
  for (const char quote : {'\'', '"'}) ours.erase(std::remove(ours.begin(), ours.end(), quote), ours.end());
  if (text == ours) return true;
  char* end = nullptr;
  const double a = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0') return false;
  const double b = std::strtod(ours.c_str(), &end);
  return *end == '\0' && a == b;
}

TEST(ParameterDefaults, PlannerParamsInitialisersAreConfigPlannerYaml) {
  const PlannerParams d, f = shipped();
#define EDWA_SAME(name) EXPECT_EQ(d.name, f.name) << #name;
  EDWA_PLANNER_PARAMS(EDWA_SAME)
#undef EDWA_SAME
  EXPECT_EQ(d.controller_frequency, f.controller_frequency);
  EXPECT_EQ(d.energy_predictor, f.energy_predictor);
  EXPECT_EQ(d.energy_normalization, f.energy_normalization);
  EXPECT_EQ(d.energy_model_path, f.energy_model_path);
  EXPECT_EQ(d.critics, f.critics);
  // planner.yaml lists every parameter (no silent fallback to the initialisers).
  for (const std::string& name : plannerParamNames()) EXPECT_NE(yamlText(name), "<missing>") << name;
}

TEST(ParameterDefaults, TheCfgDefaultsAreConfigPlannerYamlAndItHasNoOtherParameters) {
  const Config c = Config::__getDefault__();
  const PlannerParams f = shipped();
#define EDWA_SAME(name) EXPECT_EQ(static_cast<double>(c.name), static_cast<double>(f.name)) << #name;
  EDWA_PLANNER_PARAMS(EDWA_SAME)
#undef EDWA_SAME
  EXPECT_EQ(c.energy_predictor, toString(f.energy_predictor));
  EXPECT_EQ(c.energy_normalization, toString(f.energy_normalization));
  EXPECT_EQ(c.critics, criticListText(f.critics));
  EXPECT_EQ(ros_conv::plannerParams(c, f).critics, f.critics);  // and read back from the cfg's text
  for (const auto& d : Config::__getParamDescriptions__())
    EXPECT_TRUE(isPlannerParam(d->name) || d->name == "restore_defaults") << d->name << " is not a planner parameter";
}

TEST(ParameterDefaults, TheMoveBaseConfigGivesThePlannerYamlValues) {
  const YAML::Node ns = YAML::LoadFile(test::sourcePath("config/move_base_energy_dwa.yaml"))["EnergyDWAPlannerROS"];
  ASSERT_TRUE(ns && ns.IsMap());
  for (const auto& kv : ns) {
    const std::string name = kv.first.as<std::string>();
    if (isPlannerParam(name)) {
      EXPECT_TRUE(sameValue(name, kv.second.Scalar())) << "config/move_base_energy_dwa.yaml: " << name << " = "
                                                       << kv.second.Scalar() << ", config/planner.yaml: " << yamlText(name);
    } else {
      const auto& opts = ros_conv::pluginOptionNames();
      EXPECT_NE(std::find(opts.begin(), opts.end(), name), opts.end()) << name << " is neither a planner parameter nor a plugin option";
    }
  }
}

TEST(ParameterDefaults, EveryLaunchFilesPlannerArgumentsDefaultToTheConfig) {
  const std::vector<std::string> files = {"launch/demo.launch", "launch/estimator.launch", "launch/move_base_energy_dwa.launch",
                                          "launch/move_base_sim.launch", "launch/navigation.launch", "launch/planner.launch",
                                          "launch/sim.launch"};
  const std::regex arg(R"re(<arg\s+name="([^"]+)"\s+default="([^"]*)")re");
  const std::regex literal(R"re(<param\s+(?:if="[^"]*"\s+)?name="(?:EnergyDWAPlannerROS/)?([a-z_]+)"\s+value="([^"$]*)")re");
  int planner_args = 0;
  for (const std::string& file : files) {
    const std::string text = readText(file);
    ASSERT_FALSE(text.empty()) << file;
    for (auto it = std::sregex_iterator(text.begin(), text.end(), arg); it != std::sregex_iterator(); ++it) {
      const std::string name = (*it)[1], value = (*it)[2];
      if (!isPlannerParam(name)) continue;
      ++planner_args;
      EXPECT_TRUE(value.empty() || sameValue(name, value))
          << file << ": arg " << name << " defaults to '" << value << "', config/planner.yaml has " << yamlText(name);
    }
    for (auto it = std::sregex_iterator(text.begin(), text.end(), literal); it != std::sregex_iterator(); ++it) {
      if (isPlannerParam((*it)[1])) {
        EXPECT_TRUE(sameValue((*it)[1], (*it)[2])) << file << ": param " << (*it)[1] << " set to " << (*it)[2];
      }
    }
  }
  EXPECT_GE(planner_args, 5) << "the launch files' planner arguments were not found (did their format change?)";
}

// The README's tables of (names, defaults): rows whose first cell lists the names in backticks and
// whose `column`-th cell lists as many defaults.
std::vector<std::pair<std::string, std::string>> readmeTable(const std::string& header, int column) {
  const std::string text = readText("README.md");
  std::vector<std::pair<std::string, std::string>> out;
  const std::size_t start = text.find(header);
  if (start == std::string::npos) return out;
  std::istringstream lines(text.substr(start));
  std::string line;
  std::getline(lines, line);
  std::getline(lines, line);  // |---|
  const std::regex name(R"(`([a-z_0-9]+)`)");
  while (std::getline(lines, line) && line.rfind("|", 0) == 0) {
    std::vector<std::string> cells;
    std::stringstream row(line.substr(1));
    for (std::string cell; std::getline(row, cell, '|');) cells.push_back(cell);
    if (static_cast<int>(cells.size()) <= column) continue;
    std::vector<std::string> names, values;
    for (auto it = std::sregex_iterator(cells[0].begin(), cells[0].end(), name); it != std::sregex_iterator(); ++it)
      names.push_back((*it)[1]);
    std::string v = cells[column];
    for (std::size_t p; (p = v.find("\u2212")) != std::string::npos;) v.replace(p, 3, "-");
    std::stringstream vs(v);
    for (std::string item; std::getline(vs, item, ',');) {
      item.erase(0, item.find_first_not_of(' '));
      item.erase(item.find_last_not_of(' ') + 1);
      values.push_back(item);
    }
    if (names.size() != values.size()) continue;
    for (std::size_t i = 0; i < names.size(); ++i) out.emplace_back(names[i], values[i]);
  }
  return out;
}

TEST(ParameterDefaults, TheReadmeTablesGiveThePlannerYamlDefaultsForEveryParameter) {
  const auto table = readmeTable("| parameter | default | unit | meaning |", 1);
  std::set<std::string> seen;
  for (const auto& [name, value] : table) {
    if (!isPlannerParam(name)) continue;
    seen.insert(name);
    EXPECT_TRUE(sameValue(name, value)) << "README: " << name << " = " << value << ", config/planner.yaml: " << yamlText(name);
  }
  for (const std::string& name : plannerParamNames()) EXPECT_TRUE(seen.count(name)) << name << " is not in the README's table";
  // The dwa_local_planner mapping's "here" column.
  int compared = 0;
  for (const auto& [name, value] : readmeTable("| dwa_local_planner | its default | here | |", 2)) {
    char* end = nullptr;
    std::strtod(value.c_str(), &end);
    const bool literal = value == "true" || value == "false" || (end != value.c_str() && *end == '\0');
    if (!isPlannerParam(name) || !literal) continue;  // e.g. controller_frequency: "move_base's"
    ++compared;
    EXPECT_TRUE(sameValue(name, value)) << "README (dwa table): " << name << " = " << value << ", config/planner.yaml: "
                                        << yamlText(name);
  }
  EXPECT_GE(compared, 25);
}

// Sets the numeric PlannerParams field `name`; false if there is none.
bool setNumber(PlannerParams& p, const std::string& name, double v) {
#define EDWA_SET(field)                                        \
  if (name == #field) {                                        \
    using T = decltype(p.field);                               \
    if (std::is_same<T, bool>::value) return false;            \
    p.field = static_cast<T>(v);                               \
    return true;                                               \
  }
  EDWA_PLANNER_PARAMS(EDWA_SET)
#undef EDWA_SET
  return false;
}

std::string validationOf(const std::string& name, double v) {
  PlannerParams p = shipped();
  if (!setNumber(p, name, v)) return "no such field";
  try {
    p.validate();
  } catch (const InvalidInput& err) {
    return err.what();
  }
  return "accepted";
}

TEST(ParameterDefaults, TheCfgClampsNothingAndItsStatedRangesAreWhatValidationAccepts) {
  const Config lo = Config::__getMin__(), hi = Config::__getMax__();
  const std::regex valid(R"(\(valid: ([^)]*)\)$)");
  int checked = 0;
  for (const auto& d : Config::__getParamDescriptions__()) {
    if (d->type != "double" && d->type != "int") continue;
    // dynamic_reconfigure clamps to min/max before the planner sees a value: there must be none.
    boost::any any_lo, any_hi;
    d->getValue(lo, any_lo);
    d->getValue(hi, any_hi);
    if (d->type == "double") {
      EXPECT_EQ(boost::any_cast<double>(any_lo), -std::numeric_limits<double>::infinity()) << d->name;
      EXPECT_EQ(boost::any_cast<double>(any_hi), std::numeric_limits<double>::infinity()) << d->name;
    } else {
      EXPECT_EQ(boost::any_cast<int>(any_lo), std::numeric_limits<int>::min()) << d->name;
      EXPECT_EQ(boost::any_cast<int>(any_hi), std::numeric_limits<int>::max()) << d->name;
    }
    std::smatch m;
    ASSERT_TRUE(std::regex_search(d->description, m, valid)) << d->name << ": no '(valid: ...)' in its description";
    const std::string range = m[1];
    const double step = d->type == "int" ? 1.0 : 1e-3;
    const auto rejects = [&](double v) {
      const std::string e = validationOf(d->name, v);
      EXPECT_NE(e.find(d->name + " = " + (d->type == "int" ? std::to_string(static_cast<int>(v)) : formatNumber(v))),
                std::string::npos)
          << d->name << " = " << v << " (valid: " << range << "): " << e;
    };
    const auto accepts = [&](double v) { EXPECT_EQ(validationOf(d->name, v), "accepted") << d->name << " = " << v; };
    std::smatch b;
    if (std::regex_search(range, b, std::regex(R"(^\[([-0-9.]+), ([-0-9.]+)\])"))) {
      const double a = std::stod(b[1]), z = std::stod(b[2]);
      accepts(a), accepts(z), rejects(a - step), rejects(z + step), rejects(a - 1000);
    } else if (std::regex_search(range, b, std::regex(R"(^\(([-0-9.]+), ([-0-9.]+)\])"))) {
      const double a = std::stod(b[1]), z = std::stod(b[2]);
      // (the ends are not always accepted alone: max_vel_x 100 takes more than 1000 rollout steps)
      rejects(a), rejects(z + step), rejects(z * 10), rejects(a - 1000);
    } else if (std::regex_search(range, b, std::regex(R"(^>= ([-0-9.]+))"))) {
      accepts(std::stod(b[1])), rejects(std::stod(b[1]) - step), rejects(std::stod(b[1]) - 1);
    } else if (std::regex_search(range, b, std::regex(R"(^> ([-0-9.]+))"))) {
      rejects(std::stod(b[1])), rejects(std::stod(b[1]) - 1);
    } else {
      ADD_FAILURE() << d->name << ": cannot read the range '" << range << "'";
    }
    ++checked;
  }
  EXPECT_GE(checked, 35);
}

TEST(ParameterDefaults, TheShippedRecoveriesClearTheObstacleLayersOfBothCostmaps) {
  const YAML::Node mb = YAML::LoadFile(test::sourcePath("config/move_base_energy_dwa.yaml"));
  // The clear_costmap_recovery behaviours move_base runs: the configured list, else its defaults.
  std::vector<std::string> clearing;
  if (mb["recovery_behaviors"]) {
    for (const auto& r : mb["recovery_behaviors"])
      if (r["type"].as<std::string>() == "clear_costmap_recovery/ClearCostmapRecovery") clearing.push_back(r["name"].as<std::string>());
  } else {
    clearing = {"conservative_reset", "aggressive_reset"};
  }
  ASSERT_FALSE(clearing.empty());
  for (const char* costmap : {"global_costmap", "local_costmap"}) {
    std::vector<std::string> obstacle_layers, all;
    for (const auto& layer : mb[costmap]["plugins"]) {
      all.push_back(layer["name"].as<std::string>());
      const std::string type = layer["type"].as<std::string>();
      if (type == "costmap_2d::ObstacleLayer" || type == "costmap_2d::VoxelLayer") obstacle_layers.push_back(all.back());
    }
    ASSERT_FALSE(obstacle_layers.empty()) << costmap;
    for (const std::string& recovery : clearing) {
      std::vector<std::string> names = {"obstacles"};  // clear_costmap_recovery's default layer_names
      if (mb[recovery] && mb[recovery]["layer_names"]) names = mb[recovery]["layer_names"].as<std::vector<std::string>>();
      for (const std::string& layer : obstacle_layers)
        EXPECT_NE(std::find(names.begin(), names.end(), layer), names.end())
            << recovery << " clears " << ::testing::PrintToString(names) << " but " << costmap << "'s obstacle layer is " << layer;
      for (const std::string& n : names)
        EXPECT_NE(std::find(all.begin(), all.end(), n), all.end()) << recovery << " names layer " << n << ", which " << costmap
                                                                    << " does not have";
    }
  }
}

}  // namespace
}  // namespace edwa
