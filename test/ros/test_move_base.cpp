// rostest (move_base_*.test): real move_base (ROS navigation, noetic) on this package's simulator,
// with EnergyDWAPlannerROS or dwa_local_planner as its local planner (launch/move_base_sim.launch).
// Sends the world's first section goal through move_base's action (and, with ~then_goal, a
// second goal from where it ended) and checks how each ends:
//   ~expect reached   SUCCEEDED at the goal with no collision (the default);
//   ~expect aborted   ABORTED by move_base after controller_patience and its recoveries ("Failed to
//                     find a valid control"), with the planner's reason logged before, no collision;
//   ~expect ended     either of the two (for a configuration whose outcome depends on how move_base's
//                     threads interleave with the simulator: the point is that it never ends with
//                     "Robot is oscillating" or not at all);
// either within ~max_sim_s (~then_max_sim_s) of simulated time. Limits are limits: over each leg
// the commands the simulator took stay within the planner's max_vel_x and max_vel_theta, and the
// ground truth within them plus the velocity controller's overshoot (ControllerOvershoot), from
// sgv/get_ground_truth's peaks (~command_rounding: how far a command may round past the limits,
// 0 unless set). With ~reconfigure it also changes parameters live through the plugin's
// dynamic_reconfigure server on the way: invalid values (vx_samples 0, max_vel_x -1) must be
// rejected with the value typed in the log and the previous parameters kept, a valid one
// (energy_scale 2.5) taken, and the SGV must keep driving to the goal.
// ~report_contains lists texts ('|'-separated) the plugin's latched ~parameter_report must hold
// (its start-up lines).
#include <cmath>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

#include <actionlib/client/simple_action_client.h>
#include <dynamic_reconfigure/Reconfigure.h>
#include <gtest/gtest.h>
#include <move_base_msgs/MoveBaseAction.h>
#include <ros/ros.h>
#include <ros/topic.h>
#include <rosgraph_msgs/Log.h>
#include <std_msgs/String.h>

#include "energy_dwa_local_planner/GetGroundTruth.h"
#include "energy_dwa_local_planner/ros/conversions.hpp"
#include "energy_dwa_local_planner/map/scenario.hpp"
#include "energy_dwa_local_planner/sim/speed_peaks.hpp"

namespace {

using MoveBaseClient = actionlib::SimpleActionClient<move_base_msgs::MoveBaseAction>;

// move_base's log lines, as they arrive on /rosout.
struct MoveBaseLog {
  std::mutex mutex;
  std::vector<std::pair<double, std::string>> lines;  // (sim time, text)
  void onLog(const rosgraph_msgs::Log::ConstPtr& m) {
    if (m->name != "/move_base") return;
    std::lock_guard<std::mutex> lock(mutex);
    lines.emplace_back(m->header.stamp.toSec(), m->msg);
  }
  // The first line containing `text` after `since` (sim time); -1 if none.
  double find(const std::string& text, double since, std::string* line = nullptr) {
    std::lock_guard<std::mutex> lock(mutex);
    for (const auto& [t, msg] : lines)
      if (t >= since && msg.find(text) != std::string::npos) {
        if (line) *line = msg;
        return t;
      }
    return -1.0;
  }
};

// dynamic_reconfigure's set_parameters with one value; the configuration the server reports back.
template <typename Parameter, typename T>
bool reconfigure(const std::string& server, const std::string& name, T value, dynamic_reconfigure::Config& reported) {
  dynamic_reconfigure::Reconfigure srv;
  Parameter p;
  p.name = name;
  p.value = value;
  if constexpr (std::is_same<Parameter, dynamic_reconfigure::DoubleParameter>::value) srv.request.config.doubles.push_back(p);
  else srv.request.config.ints.push_back(p);
  if (!ros::service::call(server + "/set_parameters", srv)) return false;
  reported = srv.response.config;
  return true;
}

double reportedDouble(const dynamic_reconfigure::Config& c, const std::string& name) {
  for (const auto& d : c.doubles)
    if (d.name == name) return d.value;
  return NAN;
}

int reportedInt(const dynamic_reconfigure::Config& c, const std::string& name) {
  for (const auto& i : c.ints)
    if (i.name == name) return i.value;
  return -12345;
}

// Wait (wall time, the sim does not advance by itself) until the log holds `text` after `since`.
bool waitForLog(MoveBaseLog& log, const std::string& text, double since, std::string* line = nullptr) {
  const ros::WallTime until = ros::WallTime::now() + ros::WallDuration(5.0);
  while (ros::WallTime::now() < until) {
    if (log.find(text, since, line) >= 0) return true;
    ros::WallDuration(0.02).sleep();
  }
  return false;
}

// Live changes on the way: two invalid values rejected (their own value in the error, the old
// parameters kept), then a valid one taken.
void reconfigureOnTheWay(const std::string& planner, MoveBaseLog& log) {
  ros::NodeHandle nh;
  dynamic_reconfigure::Config reported;
  const double t0 = ros::Time::now().toSec();
  std::string line;
  ASSERT_TRUE(reconfigure<dynamic_reconfigure::IntParameter>(planner, "vx_samples", 0, reported));
  EXPECT_EQ(reportedInt(reported, "vx_samples"), 20) << "vx_samples 0 must be rejected, not clamped to 1";
  EXPECT_TRUE(waitForLog(log, "rejected reconfiguration, keeping the previous parameters", t0, &line));
  EXPECT_NE(line.find("vx_samples = 0: expected an integer in [1, 200]"), std::string::npos) << line;
  const double t1 = ros::Time::now().toSec();
  ASSERT_TRUE(reconfigure<dynamic_reconfigure::DoubleParameter>(planner, "max_vel_x", -1.0, reported));
  EXPECT_DOUBLE_EQ(reportedDouble(reported, "max_vel_x"), 0.8) << "max_vel_x -1 must be rejected";
  EXPECT_TRUE(waitForLog(log, "max_vel_x = -1: expected a finite value in (0, 100]", t1, &line)) << line;
  int vx = 0;
  EXPECT_TRUE(nh.getParam(planner + "/vx_samples", vx));
  EXPECT_EQ(vx, 20);
  // A live change of δ, as rqt_reconfigure makes it.
  ASSERT_TRUE(reconfigure<dynamic_reconfigure::DoubleParameter>(planner, "energy_scale", 2.5, reported));
  EXPECT_DOUBLE_EQ(reportedDouble(reported, "energy_scale"), 2.5);
  EXPECT_DOUBLE_EQ(reportedDouble(reported, "max_vel_x"), 0.8);
  double on_server = -1.0;
  EXPECT_TRUE(nh.getParam(planner + "/energy_scale", on_server));
  EXPECT_DOUBLE_EQ(on_server, 2.5);
}

struct Leg {
  std::string name;
  edwa::Pose2D goal;
  std::string expect;  // reached | aborted
  double max_sim_s = 0;
  bool reconfigure = false;
};

// Sends one goal through move_base's action and checks how it ends (see the top of this file).
void drive(const Leg& leg, const std::string& planner, MoveBaseLog& log, ros::ServiceClient& truth, MoveBaseClient& client) {
  ASSERT_TRUE(leg.expect == "reached" || leg.expect == "aborted" || leg.expect == "ended") << leg.name << ": expect " << leg.expect;
  move_base_msgs::MoveBaseGoal goal;
  goal.target_pose.header.frame_id = "map";
  goal.target_pose.header.stamp = ros::Time::now();
  goal.target_pose.pose = edwa::ros_conv::toPose(leg.goal);
  energy_dwa_local_planner::GetGroundTruth gt0, gt;
  gt0.request.reset_peaks = true;  // the leg's speed peaks start now
  ASSERT_TRUE(truth.call(gt0));
  const double t_goal = ros::Time::now().toSec();
  client.sendGoal(goal);
  const ros::Time deadline = ros::Time::now() + ros::Duration(leg.max_sim_s);  // sim time
  bool reconfigured = false;
  while (ros::ok() && ros::Time::now() < deadline && !client.waitForResult(ros::Duration(0.2))) {
    if (leg.reconfigure && !reconfigured && truth.call(gt) && gt.response.pose.x - gt0.response.pose.x > 2.0) {
      reconfigureOnTheWay(planner, log);  // two metres into the route
      reconfigured = true;
    }
  }
  const double t_end = ros::Time::now().toSec();
  ASSERT_TRUE(client.getState().isDone()) << leg.name << ": no result within " << leg.max_sim_s << " s of sim time; state "
                                          << client.getState().toString();
  ASSERT_TRUE(truth.call(gt));
  EXPECT_EQ(gt.response.collisions - gt0.response.collisions, 0) << leg.name;
  const double off_goal = std::hypot(gt.response.pose.x - leg.goal.x_m, gt.response.pose.y - leg.goal.y_m);
  std::string reason_line;
  const double t_reason = log.find("EnergyDWAPlannerROS: cannot make progress: ", t_goal, &reason_line);
  const bool succeeded = client.getState() == actionlib::SimpleClientGoalState::SUCCEEDED;
  const std::string expect = leg.expect != "ended" ? leg.expect : succeeded ? "reached" : "aborted";
  if (expect == "reached") {
    EXPECT_EQ(client.getState(), actionlib::SimpleClientGoalState::SUCCEEDED) << leg.name << ": " << client.getState().getText();
    EXPECT_LT(off_goal, 0.2) << leg.name;
  } else {
    EXPECT_EQ(client.getState(), actionlib::SimpleClientGoalState::ABORTED) << leg.name << ": " << client.getState().getText();
    EXPECT_EQ(client.getState().getText(), "Failed to find a valid control. Even after executing recovery behaviors.")
        << leg.name << ": aborted by move_base's controller_patience and recoveries, not by oscillation_timeout";
    EXPECT_GE(t_reason, 0.0) << leg.name << ": the planner's reason was not logged";
    EXPECT_LE(t_reason, t_end) << leg.name;
  }
  if (expect == "reached" && planner.find("EnergyDWAPlannerROS") != std::string::npos) {
    // The plugin's profile of its cycles, logged at the goal.
    std::string profile;
    EXPECT_TRUE(waitForLog(log, "EnergyDWAPlannerROS: cycle stages over ", t_goal, &profile)) << leg.name;
    for (const char* stage : {"plugin cycle ", "pose and odometry ", "costmap copy ", "local plan ", "trajectories ",
                              "critic obstacle ", "critic energy ", "selection ", "progress and publish "})
      EXPECT_NE(profile.find(stage), std::string::npos) << leg.name << ": no stage '" << stage << "' in: " << profile;
  }
  if (leg.reconfigure) {
    EXPECT_TRUE(reconfigured) << leg.name << ": the route ended before the reconfiguration point";
  }
  double max_vel_x = NAN, max_vel_theta = NAN;
  ros::NodeHandle nh;
  EXPECT_TRUE(nh.getParam(planner + "/max_vel_x", max_vel_x) && nh.getParam(planner + "/max_vel_theta", max_vel_theta)) << planner;
  // ~command_rounding: 0 for EnergyDWAPlannerROS; dwa_local_planner computes its velocities in
  // float, and 0.8f = 0.800000012.
  const double rounding = ros::NodeHandle("~").param<double>("command_rounding", 0.0);
  const auto& r = gt.response;
  EXPECT_LE(r.peak_command_v_mps, max_vel_x + rounding) << leg.name;
  EXPECT_LE(r.peak_command_omega_rps, max_vel_theta + rounding) << leg.name;
  EXPECT_LE(r.peak_v_mps, max_vel_x + edwa::ControllerOvershoot::v_mps) << leg.name;
  EXPECT_LE(r.peak_omega_rps, max_vel_theta + edwa::ControllerOvershoot::omega_rps) << leg.name;
  std::printf("%s: peaks: command %.9f m/s %.9f rad/s, ground truth %.4f m/s %.4f rad/s, odometry %.4f m/s %.4f rad/s "
              "(max_vel_x %.2f, max_vel_theta %.2f)\n", leg.name.c_str(), r.peak_command_v_mps, r.peak_command_omega_rps,
              r.peak_v_mps, r.peak_omega_rps, r.peak_odom_v_mps, r.peak_odom_omega_rps, max_vel_x, max_vel_theta);
  std::printf("%s: %s %s at (%.2f, %.2f), %.2f m from the goal, after %.1f s of sim time, %.0f J, %d collisions%s%s\n",
              leg.name.c_str(), client.getState().toString().c_str(), client.getState().getText().c_str(), gt.response.pose.x,
              gt.response.pose.y, off_goal, gt.response.sim_time_s - gt0.response.sim_time_s,
              gt.response.total_energy_j - gt0.response.total_energy_j, gt.response.collisions - gt0.response.collisions,
              reason_line.empty() ? "" : "; planner: ", reason_line.c_str());
}

TEST(MoveBase, TheWorldsGoalsEndAsExpectedWithoutCollision) {
  ros::NodeHandle nh, pnh("~");
  const std::string world = pnh.param<std::string>("world", "obstacle");
  const std::string planner = pnh.param<std::string>("planner_namespace", "/move_base/EnergyDWAPlannerROS");
  const std::string report_contains = pnh.param<std::string>("report_contains", "");
  const edwa::SgvConfig sgv = edwa::loadSgvConfig(edwa::defaultSgvConfigPath());
  const edwa::Scenario sc = edwa::loadScenario(edwa::scenarioPath(world), sgv);
  const edwa::Section& a = sc.sections.front();
  std::vector<Leg> legs;
  legs.push_back({world + " section " + a.name + " via " + planner, a.goal, pnh.param<std::string>("expect", "reached"),
                  pnh.param<double>("max_sim_s", a.routeLengthM(sc.start) / 0.3 + 30.0), pnh.param<bool>("reconfigure", false)});
  // ~then_goal "x, y, yaw": a second goal from where the first ended, ~then_expect, ~then_max_sim_s.
  const std::string then = pnh.param<std::string>("then_goal", "");
  if (!then.empty()) {
    edwa::Pose2D g;
    ASSERT_EQ(std::sscanf(then.c_str(), "%lf , %lf , %lf", &g.x_m, &g.y_m, &g.yaw_rad), 3) << "~then_goal: " << then;
    legs.push_back({"then (" + then + ")", g, pnh.param<std::string>("then_expect", "reached"),
                    pnh.param<double>("then_max_sim_s", 60.0), false});
  }

  MoveBaseLog log;
  ros::Subscriber log_sub = nh.subscribe("/rosout", 200, &MoveBaseLog::onLog, &log);
  ros::ServiceClient truth = nh.serviceClient<energy_dwa_local_planner::GetGroundTruth>("sgv/get_ground_truth");
  ASSERT_TRUE(truth.waitForExistence(ros::Duration(60.0))) << "no simulator";
  MoveBaseClient client(nh, "move_base", true);
  // Wall time: simulated time runs freely until a controller drives.
  const ros::WallTime until = ros::WallTime::now() + ros::WallDuration(90.0);
  while (!client.isServerConnected() && ros::WallTime::now() < until) ros::WallDuration(0.05).sleep();
  ASSERT_TRUE(client.isServerConnected()) << "no move_base action server (did the local planner load?)";
  if (legs.front().reconfigure) {
    ASSERT_TRUE(ros::service::waitForService(planner + "/set_parameters", 30000));
  }
  for (const Leg& leg : legs) {
    drive(leg, planner, log, truth, client);
    if (::testing::Test::HasFatalFailure()) return;
  }
  if (!report_contains.empty()) {
    // The plugin's start-up lines (latched: /rosout came too late for them).
    const auto report = ros::topic::waitForMessage<std_msgs::String>(planner + "/parameter_report", nh, ros::Duration(10.0));
    ASSERT_TRUE(report) << "no " << planner << "/parameter_report";
    std::stringstream items(report_contains);
    for (std::string item; std::getline(items, item, '|');)
      EXPECT_NE(report->data.find(item), std::string::npos) << "not in the parameter report: " << item << "\nreport: " << report->data;
  }
}

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_move_base");
  ros::NodeHandle nh;
  ros::AsyncSpinner spinner(1);
  spinner.start();
  return RUN_ALL_TESTS();
}
