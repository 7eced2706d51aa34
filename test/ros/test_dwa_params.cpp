// dwa_local_planner configurations on this planner, without a ROS master: dwa_local_planner's own
// defaults (generated at test time from its sources, scripts/dwa_defaults.py), a turtlebot-style
// file (test/config/turtlebot_style_sgv.yaml), the older names, reversing, unknown names and wrong
// types. Every name is honoured with its meaning or named in the one warning line with the reason;
// then the headless runner drives the obstacle world with each configuration.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <xmlrpcpp/XmlRpcValue.h>
#include <yaml-cpp/yaml.h>

#include "../support/test_config.hpp"
#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/mission/mission_runner.hpp"
#include "energy_dwa_local_planner/ros/planner_params_ros.hpp"

namespace edwa::ros_conv {
namespace {

using XmlRpc::XmlRpcValue;

// A YAML document as rosparam would put it on the parameter server.
XmlRpcValue toXmlRpc(const YAML::Node& n) {
  if (n.IsMap()) {
    XmlRpcValue v;
    for (const auto& kv : n) v[kv.first.as<std::string>()] = toXmlRpc(kv.second);
    return v;
  }
  if (n.IsSequence()) {
    XmlRpcValue v;
    v.setSize(static_cast<int>(n.size()));
    for (std::size_t i = 0; i < n.size(); ++i) v[static_cast<int>(i)] = toXmlRpc(n[i]);
    return v;
  }
  const std::string s = n.Scalar();
  if (n.Tag() == "!") return XmlRpcValue(s);  // quoted
  if (s == "true" || s == "false" || s == "True" || s == "False") return XmlRpcValue(s == "true" || s == "True");
  std::size_t end = 0;
  try {
    const long i = std::stol(s, &end);
    if (end == s.size()) return XmlRpcValue(static_cast<int>(i));
    const double d = std::stod(s, &end);
    if (end == s.size()) return XmlRpcValue(d);
  } catch (const std::exception&) {
  }
  return XmlRpcValue(s);
}

PlannerParams base() { return loadPlannerParams(test::sourcePath("config/planner.yaml")); }

PlannerParams mapped(const XmlRpcValue& ns, ParamReport& report) {
  return plannerParams(ns, base(), "/move_base/EnergyDWAPlannerROS/", pluginOptionNames(), &report);
}

std::string errorOf(const XmlRpcValue& ns) {
  try {
    ParamReport report;
    mapped(ns, report);
  } catch (const InvalidInput& err) {
    return err.what();
  }
  return "accepted";
}

double numberOf(const XmlRpcValue& v) {
  return v.getType() == XmlRpcValue::TypeInt ? static_cast<int>(v) : static_cast<double>(v);
}

// Every PlannerParams field whose name is in `ns` holds the value given there.
void expectFieldsFrom(const XmlRpcValue& ns, const PlannerParams& p) {
#define EDWA_CHECK(name)                                                                          \
  if (ns.hasMember(#name)) {                                                                      \
    const XmlRpcValue& v = ns[#name];                                                             \
    if (v.getType() == XmlRpcValue::TypeBoolean) EXPECT_EQ(static_cast<bool>(p.name), static_cast<bool>(v)) << #name; \
    else EXPECT_DOUBLE_EQ(static_cast<double>(p.name), numberOf(v)) << #name;                     \
  }
  EDWA_PLANNER_PARAMS(EDWA_CHECK)
#undef EDWA_CHECK
}

// Drives the obstacle world's section (16 m past the unexpected box) headless with `p`.
SectionResult driveObstacleWorld(const PlannerParams& p) {
  const SgvConfig& sgv = test::shippedConfig();
  const Scenario sc = loadScenario(scenarioPath("obstacle"), sgv);
  const MissionRunner runner(sgv, loadSimParams(defaultSimConfigPath()), p, sc, MissionOptions{});
  const MissionResult m = runner.run({"E", p.energy_scale, EnergyPredictor::kPhysics, LoadKnowledge::kEstimated}, 1);
  EXPECT_EQ(m.sections.size(), 1u);
  return m.sections.empty() ? SectionResult{} : m.sections.front();
}

// dwa_local_planner's defaults: its cfg (with base_local_planner's generic limits), read from the
// sources by scripts/dwa_defaults.py, and the ones DWAPlanner/DWAPlannerROS read in code.
XmlRpcValue dwaDefaults(std::string& why_not) {
  const std::string command = "/usr/bin/python3 " + test::sourcePath("scripts/dwa_defaults.py") + " --namespace ''";
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), pclose);
  std::string text;
  char buf[4096];
  while (pipe && std::fgets(buf, sizeof(buf), pipe.get())) text += buf;
  const int status = pipe ? pclose(pipe.release()) : -1;
  if (status != 0) {
    why_not = "scripts/dwa_defaults.py found no dwa_local_planner sources (exit " + std::to_string(status) + ")";
    return XmlRpcValue();
  }
  XmlRpcValue ns = toXmlRpc(YAML::Load(text));
  // Read in code, not from the cfg (dwa_planner.cpp, dwa_planner_ros.cpp, latched_stop_rotate_controller.cpp).
  ns["sum_scores"] = false;
  ns["publish_cost_grid_pc"] = false;
  ns["publish_traj_pc"] = false;
  ns["global_frame_id"] = std::string("odom");
  ns["cheat_factor"] = 1.0;
  ns["odom_topic"] = std::string("odom");
  ns["latch_xy_goal_tolerance"] = false;
  return ns;
}

TEST(DwaParams, DwaLocalPlannersOwnDefaultsAreEachHonouredOrNamedInTheWarningLine) {
  std::string why_not;
  const XmlRpcValue ns = dwaDefaults(why_not);
  if (ns.getType() != XmlRpcValue::TypeStruct) GTEST_SKIP() << why_not;
  ASSERT_GE(ns.size(), 35) << "dwa_local_planner has more parameters than that";
  ParamReport report;
  const PlannerParams p = mapped(ns, report);
  expectFieldsFrom(ns, p);
  EXPECT_DOUBLE_EQ(p.max_vel_trans, 0.55);
  EXPECT_DOUBLE_EQ(p.min_vel_trans, 0.1);
  EXPECT_DOUBLE_EQ(p.min_vel_theta, 0.4);
  EXPECT_EQ(p.vx_samples, 3);
  EXPECT_TRUE(p.use_dwa);
  EXPECT_DOUBLE_EQ(p.stop_time_buffer, 0.2);
  EXPECT_DOUBLE_EQ(p.max_scaling_factor, 0.2);
  // Each name is honoured (a planner parameter or the plugin's option) or in the warning line.
  const std::string line = report.ignoredLine();
  for (auto it = ns.begin(); it != ns.end(); ++it) {
    const std::string& name = it->first;
    const bool honoured = std::find(plannerParamNames().begin(), plannerParamNames().end(), name) != plannerParamNames().end() ||
                          std::find(pluginOptionNames().begin(), pluginOptionNames().end(), name) != pluginOptionNames().end();
    const bool named = std::any_of(report.ignored.begin(), report.ignored.end(),
                                   [&](const auto& item) { return item.first.rfind(name + " ", 0) == 0; });
    EXPECT_NE(honoured, named) << name << ": honoured " << honoured << ", named " << named << " in: " << line;
  }
  EXPECT_EQ(line,
            "ignored parameters: acc_lim_trans 0.1 (dwa_local_planner does not apply it either: acc_lim_x limits the "
            "translation); acc_lim_y 2.5, max_vel_y 0.1, min_vel_y -0.1, vy_samples 10 (the SGV is a differential drive: no "
            "lateral motion); cheat_factor 1 (an undocumented factor: the alignment terms switch off within "
            "forward_point_distance of the goal, as with its default 1)");
  EXPECT_EQ(report.renamedLine(), "");
}

TEST(DwaParams, TheSgvDrivesTheObstacleWorldWithDwaLocalPlannersDefaultsAndItsOwnAccelerationLimits) {
  std::string why_not;
  XmlRpcValue ns = dwaDefaults(why_not);
  if (ns.getType() != XmlRpcValue::TypeStruct) GTEST_SKIP() << why_not;
  ParamReport report;
  // dwa_local_planner's 2.5 m/s² (a small robot's) is more than the SGV's 20 N·m motors give its
  // 138 kg: the runner refuses the section and says why, as it would on the real vehicle.
  const SectionResult refused = driveObstacleWorld(mapped(ns, report));
  EXPECT_FALSE(refused.success);
  EXPECT_NE(refused.reason.find("to accelerate at 2.5 m/s²"), std::string::npos) << refused.reason;
  // With the SGV's acceleration limits (what a user sets for a robot), dwa_local_planner's one-period
  // window from rest reaches 0.05 m/s and 0.1 rad/s: every sample is slower than min_vel_trans (0.1)
  // and turns slower than min_vel_theta (0.4), so none is a candidate and the SGV cannot start —
  // as with dwa_local_planner itself (config/move_base_dwa.yaml sets its minima to 0 for that reason).
  ns["acc_lim_x"] = 1.0;
  ns["acc_lim_theta"] = 2.0;
  const SectionResult stuck = driveObstacleWorld(mapped(ns, report));
  EXPECT_FALSE(stuck.success);
  EXPECT_NE(stuck.reason.find("no valid trajectory"), std::string::npos) << stuck.reason;
  EXPECT_LT(stuck.distance_m, 0.05);
  // With this planner's default window (use_dwa false: what is reachable within sim_time) and every
  // other default of dwa_local_planner's (0.55 m/s, 3 x 20 samples, min_vel_trans 0.1, min_vel_theta
  // 0.4, its weights, stop_time_buffer 0.2, footprint scaling 0.2) the SGV passes the box.
  ns["use_dwa"] = false;
  const SectionResult r = driveObstacleWorld(mapped(ns, report));
  EXPECT_TRUE(r.success) << r.reason;
  EXPECT_EQ(r.collisions, 0);
  std::printf("dwa_local_planner's defaults: %s; with the SGV's acceleration limits: %s; and use_dwa false: %s in %.1f s, "
              "%.1f m, %.0f J\n",
              refused.reason.c_str(), stuck.reason.c_str(), r.success ? "reached" : r.reason.c_str(), r.time_s, r.distance_m,
              r.energy_j);
}

XmlRpcValue turtlebotStyle() {
  return toXmlRpc(YAML::LoadFile(test::sourcePath("test/config/turtlebot_style_sgv.yaml"))["EnergyDWAPlannerROS"]);
}

TEST(DwaParams, ATurtlebotStyleFileIsReadAndWhatDoesNotApplyIsNamedInOneLine) {
  const XmlRpcValue ns = turtlebotStyle();
  ParamReport report;
  PlannerParams p = mapped(ns, report);
  expectFieldsFrom(ns, p);
  EXPECT_DOUBLE_EQ(p.min_vel_trans, 0.4);
  EXPECT_DOUBLE_EQ(p.min_vel_theta, 0.5);
  EXPECT_DOUBLE_EQ(p.max_scaling_factor, 0.2);
  EXPECT_FALSE(p.latch_xy_goal_tolerance);
  // move_base runs at 20 Hz; the file's 10 Hz is named, not used.
  useHostRate(p, 20.0, ns, report);
  EXPECT_DOUBLE_EQ(p.controller_frequency, 20.0);
  EXPECT_EQ(report.ignoredLine(),
            "ignored parameters: acc_lim_y 0, max_vel_y 0, min_vel_y 0, vy_samples 0 (the SGV is a differential drive: no "
            "lateral motion); controller_frequency 10 (the planner runs at move_base's controller_frequency, 20 Hz)");
  // The same rate as move_base's is simply used.
  ParamReport same;
  PlannerParams q = mapped(ns, same);
  useHostRate(q, 10.0, ns, same);
  EXPECT_EQ(same.ignoredLine().find("controller_frequency"), std::string::npos) << same.ignoredLine();
}

TEST(DwaParams, WithTheTurtlebotStyleFileTheObstacleWorldEndsReachedOrWithTheFailureReported) {
  ParamReport report;
  PlannerParams p = mapped(turtlebotStyle(), report);
  p.controller_frequency = 20.0;  // the runner's rate, as move_base's
  const SectionResult r = driveObstacleWorld(p);
  // min_vel_trans 0.4 leaves few ways past the box (slower samples must turn at 0.5 rad/s or more):
  // the SGV passes it, or finds no admissible trajectory beside it and says so (here the runner
  // ends the section; in move_base the plugin's false lets move_base replan and recover,
  // move_base_energy_turtlebot_style.test). It never stands there unreported or collides.
  EXPECT_TRUE(r.success || r.reason.rfind("no valid trajectory", 0) == 0) << r.reason;
  EXPECT_EQ(r.reason.find("timeout"), std::string::npos) << r.reason;
  EXPECT_EQ(r.collisions, 0);
  std::printf("turtlebot-style file: %s in %.1f s, %.1f m, %.0f J\n", r.success ? "reached" : r.reason.c_str(), r.time_s,
              r.distance_m, r.energy_j);
}

TEST(DwaParams, OlderNamesAreReadAsTheCurrentOnesAndNamedInTheirOwnLine) {
  XmlRpcValue ns;
  ns["max_trans_vel"] = 0.6;
  ns["min_trans_vel"] = 0.1;
  ns["max_rot_vel"] = 0.9;
  ns["min_rot_vel"] = 0.3;
  ns["rot_stopped_vel"] = 0.02;
  ns["vtheta_samples"] = 30;
  ns["acc_limit_trans"] = 0.5;
  ParamReport report;
  const PlannerParams p = mapped(ns, report);
  EXPECT_DOUBLE_EQ(p.max_vel_trans, 0.6);
  EXPECT_DOUBLE_EQ(p.min_vel_trans, 0.1);
  EXPECT_DOUBLE_EQ(p.max_vel_theta, 0.9);
  EXPECT_DOUBLE_EQ(p.min_vel_theta, 0.3);
  EXPECT_DOUBLE_EQ(p.theta_stopped_vel, 0.02);
  EXPECT_EQ(p.vth_samples, 30);
  EXPECT_EQ(report.renamedLine(),
            "older names read as their current ones: max_rot_vel -> max_vel_theta, max_trans_vel -> max_vel_trans, "
            "min_rot_vel -> min_vel_theta, min_trans_vel -> min_vel_trans, rot_stopped_vel -> theta_stopped_vel, "
            "vtheta_samples -> vth_samples");
  EXPECT_EQ(report.ignoredLine(),
            "ignored parameters: acc_limit_trans 0.5 (dwa_local_planner does not apply it either: acc_lim_x limits the "
            "translation)");
}

TEST(DwaParams, AnOlderNameBesideItsCurrentOneIsNamedAndTheCurrentOneWins) {
  XmlRpcValue ns;
  ns["max_rot_vel"] = 2.0;
  ns["max_vel_theta"] = 1.5;
  ParamReport report;
  EXPECT_DOUBLE_EQ(mapped(ns, report).max_vel_theta, 1.5);
  EXPECT_EQ(report.renamedLine(), "");
  EXPECT_EQ(report.ignoredLine(),
            "ignored parameters: max_rot_vel 2 (an older name of max_vel_theta, which is set too and used)");
}

TEST(DwaParams, ReversingIsRefusedAtStartWithTheValueAndWhy) {
  XmlRpcValue ns;
  ns["min_vel_x"] = -0.26;
  const std::string e = errorOf(ns);
  EXPECT_NE(e.find("/move_base/EnergyDWAPlannerROS/min_vel_x = -0.26: expected a finite value >= 0"), std::string::npos) << e;
  EXPECT_NE(e.find("does not drive backwards"), std::string::npos) << e;
}

TEST(DwaParams, UnknownNamesAreNamedAsIgnoredInTheSameLine) {
  XmlRpcValue ns;
  ns["pdist_scale"] = 0.6;             // base_local_planner's TrajectoryPlannerROS
  ns["holonomic_robot"] = false;
  ns["max_vel_x"] = 0.5;
  ParamReport report;
  EXPECT_DOUBLE_EQ(mapped(ns, report).max_vel_x, 0.5);
  EXPECT_EQ(report.ignoredLine(),
            "ignored parameters: holonomic_robot false (the SGV is a differential drive: no lateral motion); pdist_scale "
            "0.6 (not a parameter of dwa_local_planner or of this planner)");
}

TEST(DwaParams, WrongTypesAndInvalidValuesNameTheParameterAndTheValueTyped) {
  const auto one = [](const char* name, const XmlRpcValue& v) {
    XmlRpcValue ns;
    ns[name] = v;
    return errorOf(ns);
  };
  EXPECT_NE(one("vx_samples", 20.5).find("vx_samples = 20.5: expected an integer"), std::string::npos);
  EXPECT_NE(one("vx_samples", 0).find("vx_samples = 0: expected an integer in [1, 200]"), std::string::npos);
  EXPECT_NE(one("max_vel_x", std::string("fast")).find("max_vel_x = 'fast': expected a number"), std::string::npos);
  EXPECT_NE(one("max_vel_x", -1.0).find("max_vel_x = -1: expected a finite value in (0, 100]"), std::string::npos);
  EXPECT_NE(one("use_dwa", 1).find("use_dwa = 1: expected true or false"), std::string::npos);
  EXPECT_NE(one("energy_predictor", std::string("gpu")).find("energy_predictor = 'gpu': expected mlp or physics"),
            std::string::npos);
  EXPECT_EQ(one("vx_samples", 20.0), "accepted");  // rosparam writes 20.0 for a YAML float
}

// The critics list as a ROS parameter: a list of names (as DWB's `critics`), or one text of names
// (what dynamic_reconfigure holds); a bad entry names the parameter, the entry and what was expected.
TEST(DwaParams, TheCriticsListIsReadAsAListOrAsTextAndBadEntriesAreNamed) {
  XmlRpcValue ns;
  ns["critics"][0] = std::string("obstacle");
  ns["critics"][1] = std::string("goal_distance");
  ns["critics"][2] = std::string("energy");
  ParamReport report;
  EXPECT_EQ(mapped(ns, report).critics, (std::vector<std::string>{"obstacle", "goal_distance", "energy"}));
  EXPECT_EQ(report.ignoredLine(), "");
  XmlRpcValue text;
  text["critics"] = std::string("oscillation, obstacle path_distance");
  EXPECT_EQ(mapped(text, report).critics, (std::vector<std::string>{"oscillation", "obstacle", "path_distance"}));
  XmlRpcValue unknown;
  unknown["critics"][0] = std::string("obstacle");
  unknown["critics"][1] = std::string("BaseObstacle");
  std::string e = errorOf(unknown);
  EXPECT_NE(e.find("/move_base/EnergyDWAPlannerROS/critics = 'BaseObstacle' (entry 1): expected a critic name: one of oscillation, "
                   "obstacle"), std::string::npos) << e;
  XmlRpcValue typed;
  typed["critics"][0] = std::string("obstacle");
  typed["critics"][1] = 3;
  e = errorOf(typed);
  EXPECT_NE(e.find("/move_base/EnergyDWAPlannerROS/critics[1] = 3: expected a critic name (a string)"), std::string::npos) << e;
  XmlRpcValue number;
  number["critics"] = 2.0;
  e = errorOf(number);
  EXPECT_NE(e.find("/move_base/EnergyDWAPlannerROS/critics = 2: expected a list of critic names"), std::string::npos) << e;
}

}  // namespace
}  // namespace edwa::ros_conv
