// rostest (issue 16, Deliver 4): a seeded random mutator feeds the running nodes hostile messages
// and service calls: NaN, infinite and huge numbers, empty and oversized arrays, arrays of
// mismatched lengths, stamps out of order (old, in the future, zero), unknown frames. The SGV is
// driving a goal while it happens. Targets (~targets, comma list):
//   odom, scan, map, load_estimate, plan, simple_goal   planner_node's inputs (hostile_navigation.test)
//   cmd_vel, set_loads, set_section                     sim_node's
//   joint_states, load_changed, estimate                estimator_node's
//   odom, load_estimate, simple_goal                    the plugin's and move_base's (hostile_move_base.test)
// After every target each node in ~nodes must still answer its XML-RPC getPid (alive, not hung),
// and over the whole run every /cmd_vel must be finite and within max_vel_x / max_vel_theta.
// Then, with the hostile publishers gone, the simulator is reset and the world's first goal must be
// reached: the nodes kept running with what they had. Prints the cases tried per target and the
// failures found. Deterministic mutants (fixed seed); the pacing between them is wall time.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <mutex>
#include <random>
#include <sstream>
#include <string>
#include <thread>

#include <unistd.h>
#include <vector>

#include <actionlib/client/simple_action_client.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/Twist.h>
#include <gtest/gtest.h>
#include <move_base_msgs/MoveBaseAction.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <ros/file_log.h>
#include <ros/master.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/LaserScan.h>
#include <std_srvs/Trigger.h>
#include <xmlrpcpp/XmlRpcClient.h>

#include "../support/master_lookup.hpp"
#include "energy_dwa_local_planner/GetGroundTruth.h"
#include "energy_dwa_local_planner/LoadChanged.h"
#include "energy_dwa_local_planner/LoadEstimate.h"
#include "energy_dwa_local_planner/SetLoads.h"
#include "energy_dwa_local_planner/SetSection.h"
#include "energy_dwa_local_planner/ros/conversions.hpp"
#include "energy_dwa_local_planner/map/scenario.hpp"

namespace {

using Client = actionlib::SimpleActionClient<move_base_msgs::MoveBaseAction>;
using State = actionlib::SimpleClientGoalState;
namespace edm = energy_dwa_local_planner;

// Draws hostile values. Every mutant starts from a valid message and gets 1-4 of them.
class Mutator {
 public:
  explicit Mutator(std::uint64_t seed) : rng_(seed) {}
  std::size_t below(std::size_t n) { return n == 0 ? 0 : static_cast<std::size_t>(rng_() % n); }
  bool coin() { return rng_() % 2 == 0; }
  double number() {
    static const double kHostile[] = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                                      -std::numeric_limits<double>::infinity(), 1e300, -1e300, 1e20, -1e20, 1e9, -1.0,
                                      0.0, 1e-300, -1e-300, 5e4};
    return kHostile[below(std::size(kHostile))];
  }
  // A count: empty, one, a few, or large (up to `big`).
  std::size_t count(std::size_t usual, std::size_t big) {
    switch (below(5)) {
      case 0: return 0;
      case 1: return 1;
      case 2: return big;
      default: return usual + below(usual + 1);
    }
  }
  // With `beyond_duration` false, the stamp a ros::Duration from now cannot reach (the last
  // representable second) is replaced by one 10⁹ s ahead (see ~goal_stamps_beyond_duration).
  ros::Time stamp(const ros::Time& now, bool beyond_duration = true) {
    switch (below(6)) {
      case 0: return ros::Time(0);
      case 1: return now + ros::Duration(1e5);                          // far in the future
      case 2: return now > ros::Time(60) ? now - ros::Duration(60) : ros::Time(1);  // old
      case 3: return beyond_duration ? ros::Time(4294967295u, 999999999u)  // the last representable
                                     : now + ros::Duration(1e9);
      case 4: return now + ros::Duration(0.5);
      default: return now;
    }
  }
  std::string frame() {
    static const char* const kFrames[] = {"", "nowhere", "map", "odom", "base_link", "/map", "laser", "\xff\xfe", "a/b/c/d"};
    return kFrames[below(std::size(kFrames))];
  }
  std::string text() {
    static const char* const kTexts[] = {"", "a", "../../etc/passwd", "%s%s%s%n", "\xff\xfe\xfd", "A",
                                         "table5_container", "section-that-does-not-exist"};
    std::string t = kTexts[below(std::size(kTexts))];
    if (below(8) == 0) t.assign(100000, 'x');
    return t;
  }
  // Sets one of `fields` (picked at random) to a hostile number.
  void hit(std::initializer_list<double*> fields) {
    auto it = fields.begin();
    std::advance(it, below(fields.size()));
    **it = number();
  }
  void hitFloat(std::initializer_list<float*> fields) {
    auto it = fields.begin();
    std::advance(it, below(fields.size()));
    **it = static_cast<float>(number());
  }
  int edits() { return 1 + static_cast<int>(below(4)); }

 private:
  std::mt19937_64 rng_;
};

// Asks the master for `node`'s URI and calls its getPid: false when the node is gone or does not
// answer (XML-RPC is served by a thread of its own, so a hung callback queue still answers; the
// final goal is what catches those).
// What roslaunch said of the processes that died, from the log of the rostest that started this
// test (its parent process; the log sits beside this run's log folder): "[move_base-3] process
// has died [pid 1, exit code -11" (a signal's number, negated). Empty when there is none.
std::string launchDeaths() {
  namespace fs = std::filesystem;
  std::string out;
  std::error_code err;
  const fs::path dir = fs::path(ros::file_log::getLogDirectory()).parent_path();
  const std::string suffix = "-" + std::to_string(getppid()) + ".log";
  for (const auto& entry : fs::directory_iterator(dir, err)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("roslaunch-", 0) != 0 && name.rfind("rostest-", 0) != 0) continue;
    if (name.size() < suffix.size() || name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0) continue;
    std::ifstream log(entry.path());
    for (std::string line; std::getline(log, line);) {
      // "[move_base-3] process has died [pid 1, exit code -11, cmd ...]", or for a required node
      // "...REQUIRED process [move_base-3] has died!" and then "process has died [pid 1, ...".
      const auto at = line.find("has died");
      if (at == std::string::npos) continue;
      const auto name_at = line.rfind('[', at);
      const auto pid_at = line.find("[pid", at);
      if (pid_at == std::string::npos) {
        if (name_at != std::string::npos) out += " " + line.substr(name_at, line.find(']', name_at) + 1 - name_at);
        continue;
      }
      const auto cmd_at = line.find(", cmd", pid_at);
      if (name_at != std::string::npos) out += " " + line.substr(name_at, line.find(']', name_at) + 1 - name_at);
      out += " " + line.substr(pid_at, cmd_at == std::string::npos ? std::string::npos : cmd_at - pid_at) + "]";
    }
  }
  return out;
}

bool alive(const std::string& node) {
  std::string host;
  int port = 0;
  if (!edwa::test::lookupNode(node, host, port)) return false;
  XmlRpc::XmlRpcClient c(host.c_str(), port, "/");
  XmlRpc::XmlRpcValue a, r;
  a[0] = ros::this_node::getName();
  return c.execute("getPid", a, r) && !c.isFault() && r.getType() == XmlRpc::XmlRpcValue::TypeArray && r.size() == 3 &&
         static_cast<int>(r[0]) == 1;
}

std::vector<std::string> splitList(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, ',');) {
    item.erase(0, item.find_first_not_of(' '));
    item.erase(item.find_last_not_of(' ') + 1);
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

nav_msgs::Odometry validOdom(const ros::Time& now) {
  nav_msgs::Odometry o;
  o.header.stamp = now;
  o.header.frame_id = "odom";
  o.child_frame_id = "base_link";
  o.pose.pose.position.x = 2.0;
  o.pose.pose.position.y = 2.0;
  o.pose.pose.orientation.w = 1.0;
  o.twist.twist.linear.x = 0.3;
  o.twist.twist.angular.z = 0.1;
  return o;
}

edm::BoxLoad hostileBox(Mutator& m) {
  edm::BoxLoad b;
  b.mass_kg = 20.0, b.length_m = 0.4, b.width_m = 0.3, b.height_m = 0.3, b.z_m = 0.15;
  if (m.below(4) == 0) b.preset = m.text();
  for (int e = m.edits(); e-- > 0;) m.hit({&b.mass_kg, &b.length_m, &b.width_m, &b.height_m, &b.x_m, &b.y_m, &b.z_m});
  return b;
}

edm::LoadEstimate hostileEstimate(Mutator& m, const ros::Time& now) {
  edm::LoadEstimate e;
  e.header.stamp = m.stamp(now);
  e.header.frame_id = m.frame();
  e.mass_kg = 120.0, e.com_x_m = 0.02, e.com_y_m = -0.01, e.inertia_z_kgm2 = 12.0;
  e.method = m.text();
  e.status = m.text();
  e.quality = static_cast<std::uint8_t>(m.below(256));
  e.com_x_identified = m.coin();
  for (int k = m.edits(); k-- > 0;) {
    if (m.below(5) == 0) e.covariance[m.below(16)] = m.number();
    else m.hit({&e.mass_kg, &e.com_x_m, &e.com_y_m, &e.inertia_z_kgm2, &e.window_s, &e.condition_number});
  }
  return e;
}

// One hostile-input target: sends one mutant per call.
struct Target {
  std::string name;
  std::function<void(Mutator&)> send;
};

// Publishers, service clients and the mutants for every target, on the node handle `nh`.
class Feeder {
 public:
  Feeder(ros::NodeHandle& nh, bool goal_stamps_beyond_duration)
      : nh_(nh), goal_stamps_beyond_duration_(goal_stamps_beyond_duration) {}

  Target make(const std::string& name) {
    if (name == "odom") {
      auto pub = advertise<nav_msgs::Odometry>("odom");
      return {name, [pub](Mutator& m) {
                nav_msgs::Odometry o = validOdom(ros::Time::now());
                o.header.stamp = m.stamp(ros::Time::now());
                if (m.below(3) == 0) o.header.frame_id = m.frame();
                for (int e = m.edits(); e-- > 0;)
                  m.hit({&o.twist.twist.linear.x, &o.twist.twist.angular.z, &o.twist.twist.linear.y, &o.pose.pose.position.x,
                         &o.pose.pose.position.y, &o.pose.pose.orientation.z, &o.pose.pose.orientation.w,
                         &o.pose.covariance[0], &o.twist.covariance[35]});
                pub.publish(o);
              }};
    }
    if (name == "scan") {
      auto pub = advertise<sensor_msgs::LaserScan>("scan");
      return {name, [pub](Mutator& m) {
                sensor_msgs::LaserScan s;
                s.header.stamp = m.stamp(ros::Time::now());
                s.header.frame_id = m.below(2) == 0 ? std::string("laser") : m.frame();
                s.angle_min = -1.5f, s.angle_max = 1.5f, s.angle_increment = 0.01f, s.range_min = 0.05f, s.range_max = 10.0f;
                s.ranges.assign(m.count(300, 1000000), 0.4f);
                for (int e = m.edits(); e-- > 0;) {
                  if (!s.ranges.empty() && m.coin()) s.ranges[m.below(s.ranges.size())] = static_cast<float>(m.number());
                  else m.hitFloat({&s.angle_min, &s.angle_max, &s.angle_increment, &s.range_min, &s.range_max, &s.time_increment});
                }
                pub.publish(s);
              }};
    }
    if (name == "map") {
      // Only maps that must be refused (the planner would rightly take a valid one in place of
      // the world's): wrong data sizes, sizes that overflow, bad resolution or origin.
      auto pub = advertise<nav_msgs::OccupancyGrid>("map");
      return {name, [pub](Mutator& m) {
                nav_msgs::OccupancyGrid g;
                g.header.stamp = m.stamp(ros::Time::now());
                g.header.frame_id = "map";
                g.info.resolution = 0.05f;
                g.info.width = 100, g.info.height = 80;
                g.info.origin.orientation.w = 1.0;
                switch (m.below(7)) {
                  case 0: g.info.width = 65536, g.info.height = 65536; break;   // 2^32 cells: 0 in 32 bits
                  case 1: g.info.width = 4294967295u, g.info.height = 2; break;
                  case 2: g.info.resolution = static_cast<float>(m.coin() ? std::nan("") : (m.coin() ? 0.0 : -0.05)); break;
                  case 3: g.info.origin.position.x = m.coin() ? std::nan("") : 1e300; break;
                  case 4: g.info.width = 0; break;
                  case 5: g.info.origin.orientation.z = 0.38, g.info.origin.orientation.w = 0.92; break;  // rotated
                  default: g.info.height = 81; break;  // one row more than the data
                }
                g.data.assign(100 * 80, static_cast<std::int8_t>(m.coin() ? 0 : -1));
                if (m.below(4) == 0) g.data[m.below(g.data.size())] = static_cast<std::int8_t>(m.below(256));
                pub.publish(g);
              }};
    }
    if (name == "load_estimate") {
      auto pub = advertise<edm::LoadEstimate>("load_estimate");
      return {name, [pub](Mutator& m) { pub.publish(hostileEstimate(m, ros::Time::now())); }};
    }
    if (name == "plan") {
      auto pub = advertise<nav_msgs::Path>("planner_node/plan");
      return {name, [pub](Mutator& m) {
                nav_msgs::Path p;
                p.header.stamp = m.stamp(ros::Time::now());
                p.header.frame_id = m.below(3) == 0 ? m.frame() : std::string("map");
                p.poses.resize(m.count(20, 200000));
                for (std::size_t k = 0; k < p.poses.size(); ++k) {
                  p.poses[k].header.frame_id = p.header.frame_id;
                  p.poses[k].pose.position.x = 2.0 + 0.05 * static_cast<double>(k % 200);
                  p.poses[k].pose.position.y = 2.0;
                  p.poses[k].pose.orientation.w = 1.0;
                }
                for (int e = m.edits(); e-- > 0 && !p.poses.empty();) {
                  auto& q = p.poses[m.below(p.poses.size())].pose;
                  m.hit({&q.position.x, &q.position.y, &q.orientation.z, &q.orientation.w});
                }
                pub.publish(p);
              }};
    }
    if (name == "simple_goal") {
      auto pub = advertise<geometry_msgs::PoseStamped>("move_base_simple/goal");
      const bool beyond = goal_stamps_beyond_duration_;
      return {name, [pub, beyond](Mutator& m) {
                geometry_msgs::PoseStamped g;
                g.header.stamp = m.stamp(ros::Time::now(), beyond);
                g.header.frame_id = m.below(2) == 0 ? m.frame() : std::string("map");
                g.pose.position.x = 3.0, g.pose.position.y = 2.0, g.pose.orientation.w = 1.0;
                for (int e = m.edits(); e-- > 0;)
                  m.hit({&g.pose.position.x, &g.pose.position.y, &g.pose.position.z, &g.pose.orientation.x,
                         &g.pose.orientation.z, &g.pose.orientation.w});
                pub.publish(g);
              }};
    }
    if (name == "cmd_vel") {
      auto pub = advertise<geometry_msgs::Twist>("cmd_vel");
      return {name, [pub](Mutator& m) {
                geometry_msgs::Twist t;
                t.linear.x = 0.2;
                for (int e = m.edits(); e-- > 0;) m.hit({&t.linear.x, &t.angular.z, &t.linear.y, &t.angular.x});
                pub.publish(t);
              }};
    }
    if (name == "joint_states") {
      auto pub = advertise<sensor_msgs::JointState>("joint_states");
      return {name, [pub](Mutator& m) {
                sensor_msgs::JointState j;
                j.header.stamp = m.stamp(ros::Time::now());
                j.name = {"wheel_right_joint", "wheel_left_joint"};
                j.position = {1.0, 2.0}, j.velocity = {3.0, 3.0}, j.effort = {1.5, 1.4};
                for (int e = m.edits(); e-- > 0;) {
                  switch (m.below(4)) {
                    case 0: j.name.resize(m.count(2, 100000), "wheel_right_joint"); break;
                    case 1: (m.coin() ? j.velocity : j.effort).resize(m.count(2, 100000), m.number()); break;
                    case 2: if (!j.effort.empty()) j.effort[m.below(j.effort.size())] = m.number(); break;
                    default: if (!j.velocity.empty()) j.velocity[m.below(j.velocity.size())] = m.number();
                  }
                }
                pub.publish(j);
              }};
    }
    if (name == "load_changed") {
      auto pub = advertise<edm::LoadChanged>("sgv/load_changed");
      return {name, [pub](Mutator& m) {
                edm::LoadChanged c;
                c.header.stamp = m.stamp(ros::Time::now());
                c.section = m.text();
                c.loads.resize(m.count(2, 10000));
                for (auto& b : c.loads) b = hostileBox(m);
                c.total_mass_kg = m.number();
                pub.publish(c);
              }};
    }
    if (name == "set_loads") {
      auto client = std::make_shared<ros::ServiceClient>(nh_.serviceClient<edm::SetLoads>("sgv/set_loads"));
      return {name, [client](Mutator& m) {
                edm::SetLoads s;
                s.request.loads.resize(m.count(2, 5000));
                for (auto& b : s.request.loads) b = hostileBox(m);
                if (m.below(3) == 0) s.request.section = m.text();
                client->call(s);
              }};
    }
    if (name == "set_section") {
      auto client = std::make_shared<ros::ServiceClient>(nh_.serviceClient<edm::SetSection>("sgv/set_section"));
      return {name, [client](Mutator& m) {
                edm::SetSection s;
                s.request.section = m.text();
                client->call(s);
              }};
    }
    if (name == "estimate") {
      auto client = std::make_shared<ros::ServiceClient>(nh_.serviceClient<std_srvs::Trigger>("estimator_node/estimate"));
      return {name, [client](Mutator&) {
                std_srvs::Trigger t;
                client->call(t);
              }};
    }
    ADD_FAILURE() << "~targets: unknown target '" << name << "'";
    return {name, [](Mutator&) {}};
  }

  // Drops every publisher (their subscribers stop hearing from this node).
  void shutdown() {
    for (auto& p : pubs_) p.shutdown();
    pubs_.clear();
  }

 private:
  template <class M>
  ros::Publisher advertise(const std::string& topic) {
    pubs_.push_back(nh_.advertise<M>(topic, 50));
    return pubs_.back();
  }
  ros::NodeHandle& nh_;
  bool goal_stamps_beyond_duration_;
  std::vector<ros::Publisher> pubs_;
};

// Every /cmd_vel the nodes under test publish (not this test's own, on the cmd_vel target).
struct CommandWatch {
  std::mutex m;
  int count = 0, nonfinite = 0, over = 0;
  double peak_v = 0.0, peak_w = 0.0;
  void on(const ros::MessageEvent<const geometry_msgs::Twist>& ev) {
    if (ev.getPublisherName() == ros::this_node::getName()) return;
    const auto& c = *ev.getMessage();
    std::lock_guard<std::mutex> lock(m);
    ++count;
    if (!std::isfinite(c.linear.x) || !std::isfinite(c.angular.z)) ++nonfinite;
    else peak_v = std::max(peak_v, std::abs(c.linear.x)), peak_w = std::max(peak_w, std::abs(c.angular.z));
  }
};

bool waitDone(Client& c, double wall_s) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(wall_s);
  while (std::chrono::steady_clock::now() < until && !c.getState().isDone())
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  return c.getState().isDone();
}

TEST(HostileMessages, NoInputTakesANodeDownAndTheNextGoalIsReached) {
  ros::NodeHandle nh, pnh("~");
  const std::vector<std::string> targets = splitList(pnh.param<std::string>("targets", "odom"));
  const std::vector<std::string> nodes = splitList(pnh.param<std::string>("nodes", "/sim_node,/planner_node"));
  const int cases = pnh.param("cases_per_target", 300);
  const double wall_per_target_s = pnh.param("wall_per_target_s", 20.0);
  const double max_v = pnh.param("max_vel_x", 0.8), max_w = pnh.param("max_vel_theta", 1.0);
  const std::string world = pnh.param<std::string>("world", "obstacle");
  const edwa::Scenario sc = edwa::loadScenario(edwa::scenarioPath(world), edwa::loadSgvConfig(edwa::defaultSgvConfigPath()));

  CommandWatch cmds;
  ros::Subscriber cmd_sub = nh.subscribe("cmd_vel", 200, &CommandWatch::on, &cmds);
  Client client(nh, "move_base", true);
  ASSERT_TRUE(client.waitForServer(ros::Duration(90.0))) << "no move_base action server";
  for (const auto& n : nodes) ASSERT_TRUE(alive(n)) << n << " not running before the test";
  ros::Duration(1.0).sleep();

  move_base_msgs::MoveBaseGoal goal;
  goal.target_pose.header.frame_id = "map";
  goal.target_pose.pose = edwa::ros_conv::toPose(sc.sections.front().goal);
  client.sendGoal(goal);  // driving while the mutants arrive

  Feeder feeder(nh, pnh.param("goal_stamps_beyond_duration", true));
  std::vector<Target> made;
  for (const auto& t : targets) made.push_back(feeder.make(t));
  ros::WallDuration(1.0).sleep();  // subscribers connect
  Mutator mutator(20261219);
  int total = 0, failures = 0;
  for (auto& t : made) {
    const auto start = std::chrono::steady_clock::now();
    int n = 0;
    for (; n < cases && std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() < wall_per_target_s; ++n) {
      t.send(mutator);
      std::this_thread::sleep_for(std::chrono::milliseconds(3));
    }
    ros::WallDuration(0.5).sleep();  // the last mutants processed
    std::string dead;
    for (const auto& node : nodes)
      if (!alive(node)) dead += " " + node;
    total += n;
    failures += !dead.empty();
    std::printf("hostile %-14s %4d cases in %5.1f s wall: %s\n", t.name.c_str(), n,
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
                dead.empty() ? "every node alive" : ("DEAD:" + dead).c_str());
    std::fflush(stdout);
    EXPECT_TRUE(dead.empty()) << "after hostile " << t.name << ":" << dead << "; roslaunch:" << launchDeaths();
  }
  feeder.shutdown();
  {
    std::lock_guard<std::mutex> lock(cmds.m);
    EXPECT_GT(cmds.count, 0) << "no velocity command at all while the mutants arrived";
    EXPECT_EQ(cmds.nonfinite, 0) << "non-finite velocity commands";
    EXPECT_LE(cmds.peak_v, max_v + 1e-6);
    EXPECT_LE(cmds.peak_w, max_w + 1e-6);
    std::printf("hostile messages: %d cases over %zu targets, %d failure(s); %d velocity commands meanwhile, "
                "%d non-finite, peaks |v| %.3f m/s |w| %.3f rad/s\n",
                total, made.size(), failures, cmds.count, cmds.nonfinite, cmds.peak_v, cmds.peak_w);
  }
  if (::testing::Test::HasFailure()) return;

  // What they had: the world's map, the simulator's odometry and scans. From the start again.
  client.cancelAllGoals();
  waitDone(client, 20.0);
  std_srvs::Trigger reset;
  ASSERT_TRUE(ros::service::call("sgv/reset", reset)) << "sgv/reset";
  ASSERT_TRUE(reset.response.success) << reset.response.message;
  ros::Duration(1.0).sleep();
  edm::GetGroundTruth gt0;
  ASSERT_TRUE(ros::service::call("sgv/get_ground_truth", gt0));
  client.sendGoal(goal);
  ASSERT_TRUE(waitDone(client, pnh.param("final_goal_wall_s", 150.0))) << "the goal after the mutants never ended";
  EXPECT_EQ(client.getState(), State::SUCCEEDED) << client.getState().getText();
  edm::GetGroundTruth gt;
  ASSERT_TRUE(ros::service::call("sgv/get_ground_truth", gt));
  const edwa::Pose2D g = sc.sections.front().goal;
  const double off = std::hypot(gt.response.pose.x - g.x_m, gt.response.pose.y - g.y_m);
  const int collisions = gt.response.collisions - gt0.response.collisions;
  std::printf("after the mutants: goal %s, %.2f m from it, %d collision(s), %.1f s of sim time\n",
              client.getState().toString().c_str(), off, collisions, gt.response.sim_time_s - gt0.response.sim_time_s);
  EXPECT_LT(off, 0.5);
  EXPECT_EQ(collisions, 0);
}

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_hostile_messages");
  ros::AsyncSpinner spinner(2);
  spinner.start();
  return RUN_ALL_TESTS();
}
