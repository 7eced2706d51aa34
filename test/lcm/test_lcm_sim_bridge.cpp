// LcmSimBridge over LCM's in-process provider (memq://): no network, no ROS master.
// With memq, whoever calls handle() on the shared lcm::LCM dispatches every queued message; here
// the bridge's handleIncoming() delivers both the commands to the bridge and the bridge's own
// publications to the test's inbox.
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <new>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>

#include "../support/test_config.hpp"
// lcm-gen's decode() reads its hash through an out-parameter GCC cannot follow once inlined here.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include "edwa_lcm/box_load_t.hpp"
#include "edwa_lcm/laser_scan_t.hpp"
#include "edwa_lcm/load_changed_t.hpp"
#include "edwa_lcm/load_set_t.hpp"
#include "edwa_lcm/power_t.hpp"
#include "edwa_lcm/sgv_state_t.hpp"
#include "edwa_lcm/velocity_command_t.hpp"
#include "edwa_lcm/wheel_torques_t.hpp"
#pragma GCC diagnostic pop
#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/lcm/lcm_sim_bridge.hpp"

// Counts C++ heap allocations while `g_count_allocations` is set (the publishing-path test).
namespace {
std::atomic<bool> g_count_allocations{false};
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  if (g_count_allocations) ++g_allocations;
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
// noinline: inlined into a new-expression's cleanup, GCC would see free() on new's pointer.
__attribute__((noinline)) void operator delete(void* p) noexcept { std::free(p); }
__attribute__((noinline)) void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace edwa {
namespace {

const SgvConfig& cfg() { return test::shippedConfig(); }

bool fileExists(const std::string& path) { return std::ifstream(path).good(); }

// What the bridge published, as the test's subscribers decoded it.
struct Inbox {
  std::vector<edwa_lcm::sgv_state_t> states;
  std::vector<edwa_lcm::wheel_torques_t> torques;
  std::vector<edwa_lcm::power_t> powers;
  std::vector<edwa_lcm::laser_scan_t> scans;
  std::vector<edwa_lcm::load_changed_t> load_changes;
  void onState(const lcm::ReceiveBuffer*, const std::string&, const edwa_lcm::sgv_state_t* m) { states.push_back(*m); }
  void onTorques(const lcm::ReceiveBuffer*, const std::string&, const edwa_lcm::wheel_torques_t* m) { torques.push_back(*m); }
  void onPower(const lcm::ReceiveBuffer*, const std::string&, const edwa_lcm::power_t* m) { powers.push_back(*m); }
  void onScan(const lcm::ReceiveBuffer*, const std::string&, const edwa_lcm::laser_scan_t* m) { scans.push_back(*m); }
  void onLoadChanged(const lcm::ReceiveBuffer*, const std::string&, const edwa_lcm::load_changed_t* m) {
    load_changes.push_back(*m);
  }
};

edwa_lcm::box_load_t container(double x, double y, double z) {
  edwa_lcm::box_load_t b{};
  b.preset = "table5_container";  // mass and size from config/sgv.yaml
  b.x_m = x;
  b.y_m = y;
  b.z_m = z;
  return b;
}

edwa_lcm::load_set_t loadSet(int request_id, std::vector<edwa_lcm::box_load_t> loads) {
  edwa_lcm::load_set_t s{};
  s.request_id = request_id;
  s.station = "station " + std::to_string(request_id);
  s.loads = std::move(loads);
  s.num_loads = static_cast<std::int32_t>(s.loads.size());
  return s;
}

class LcmSimBridgeTest : public ::testing::Test {
 protected:
  explicit LcmSimBridgeTest(bool subscribe_inbox = true) : lcm_("memq://") {
    SimParams p = loadSimParams(test::sourcePath("config/sim.yaml"));
    p.lidar.enabled = true;
    Obstacle wall;  // something ahead for the lidar to see
    wall.x_m = 4.0;
    wall.length_m = 0.5;
    wall.width_m = 3.0;
    sim_ = std::make_unique<SgvSimulator>(cfg(), p, cfg().vehicle(), nullptr, std::vector<Obstacle>{wall});
    if (subscribe_inbox) {
      const LcmSimBridge::Channels c;
      lcm_.subscribe(c.state, &Inbox::onState, &inbox_);
      lcm_.subscribe(c.torques, &Inbox::onTorques, &inbox_);
      lcm_.subscribe(c.power, &Inbox::onPower, &inbox_);
      lcm_.subscribe(c.scan, &Inbox::onScan, &inbox_);
      lcm_.subscribe(c.load_changed, &Inbox::onLoadChanged, &inbox_);
    }
    bridge_ = std::make_unique<LcmSimBridge>(lcm_, *sim_, cfg(), LcmSimBridge::Options{}, log_);
  }

  // Steps the bridge for `duration_s` of sim time, then delivers what is still queued.
  void run(double duration_s) {
    const auto n = static_cast<int>(std::lround(duration_s / sim_->params().physics.step_s));
    for (int k = 0; k < n; ++k) bridge_->step();
    bridge_->handleIncoming();
  }
  void command(double v, double omega) {
    edwa_lcm::velocity_command_t c{};
    c.v_mps = v;
    c.omega_rps = omega;
    lcm_.publish(bridge_->options().channels.cmd_vel, &c);
  }
  // Drives at (v, omega) for `duration_s`, re-sending the command every 0.1 s like a planner.
  void drive(double v, double omega, double duration_s) {
    for (double t = 0.0; t < duration_s - 1e-9; t += 0.1) {
      command(v, omega);
      run(0.1);
    }
  }
  void sendLoads(const edwa_lcm::load_set_t& set) {
    lcm_.publish(bridge_->options().channels.set_loads, &set);
    bridge_->handleIncoming();
  }
  static int countLines(const std::string& text, const std::string& needle) {
    int n = 0;
    for (std::size_t at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) ++n;
    return n;
  }

  lcm::LCM lcm_;
  std::unique_ptr<SgvSimulator> sim_;
  Inbox inbox_;
  std::ostringstream log_;
  std::unique_ptr<LcmSimBridge> bridge_;
};

TEST(LcmTypes, AreGeneratedIntoTheBuildTreeNotTheSources) {
  const std::string gen = EDWA_LCM_GEN_DIR;
  EXPECT_EQ(0u, gen.rfind(EDWA_BINARY_DIR, 0)) << gen;
  for (const char* type : {"box_load_t", "energy_breakdown_t", "laser_scan_t", "load_changed_t", "load_set_t", "power_t", "sgv_state_t",
                           "velocity_command_t", "wheel_torques_t"}) {
    EXPECT_TRUE(fileExists(gen + "/edwa_lcm/" + type + ".hpp")) << type;
    EXPECT_FALSE(fileExists(test::sourcePath(std::string("lcm/") + type + ".hpp"))) << type;
    EXPECT_FALSE(fileExists(test::sourcePath(std::string("lcm/edwa_lcm/") + type + ".hpp"))) << type;
  }
  EXPECT_STREQ("sgv_state_t", edwa_lcm::sgv_state_t::getTypeName());
}

TEST(LcmTypes, LoadSetRoundTripsWithItsNestedBoxes) {
  const edwa_lcm::load_set_t in = loadSet(7, {container(0.3, 0.15, 0.0), container(-0.3, -0.15, 0.09)});
  std::vector<std::uint8_t> buf(static_cast<std::size_t>(in.getEncodedSize()));
  ASSERT_EQ(static_cast<int>(buf.size()), in.encode(buf.data(), 0, static_cast<int>(buf.size())));
  edwa_lcm::load_set_t out;
  ASSERT_EQ(static_cast<int>(buf.size()), out.decode(buf.data(), 0, static_cast<int>(buf.size())));
  EXPECT_EQ(7, out.request_id);
  ASSERT_EQ(2, out.num_loads);
  EXPECT_EQ("table5_container", out.loads[1].preset);
  EXPECT_DOUBLE_EQ(-0.15, out.loads[1].y_m);
}

TEST_F(LcmSimBridgeTest, PublishesStateTorquesPowerAndScanAtTheirRates) {
  run(1.0);
  EXPECT_EQ(50u, inbox_.states.size());   // 50 Hz
  EXPECT_EQ(50u, inbox_.torques.size());  // 50 Hz
  EXPECT_EQ(10u, inbox_.powers.size());   // 10 Hz
  EXPECT_EQ(10u, inbox_.scans.size());    // every new scan, lidar at 10 Hz
  ASSERT_FALSE(inbox_.states.empty());
  EXPECT_NEAR(0.02, inbox_.states.front().sim_time_s, 1e-9);
  EXPECT_NEAR(1.0, inbox_.states.back().sim_time_s, 1e-9);
  EXPECT_EQ(1000, inbox_.states.back().step_count);
  EXPECT_NEAR(1.0, inbox_.powers.back().sim_time_s, 1e-9);
  EXPECT_GT(inbox_.powers.back().total_energy_j, 0.0);  // idle power of the enabled drives
  EXPECT_NEAR(inbox_.powers.back().total_energy_j,
              inbox_.powers.back().right_energy_j + inbox_.powers.back().left_energy_j, 1e-9);
  const edwa_lcm::energy_breakdown_t& bd = inbox_.powers.back().breakdown;  // the simulator's, decoded
  const EnergyBreakdown sb = sim_->energyBreakdown();
  EXPECT_TRUE(bd.itemised);
  EXPECT_EQ(bd.total_j, inbox_.powers.back().total_energy_j);
  EXPECT_EQ(bd.idle_j, sb.idle_j.sum());
  EXPECT_EQ(bd.motor_idle_j[0], sb.idle_j.right);
  EXPECT_EQ(bd.caster_rolling_j, sb.caster_rolling_j);
  EXPECT_EQ(bd.residual_j, sb.residual_j);
  EXPECT_NEAR(bd.idle_j, 2 * cfg().motor.idle_power_w * 1.0, 1e-6);  // standing: idle for 1 s
  EXPECT_DOUBLE_EQ(cfg().motor.torque_limit_nm, inbox_.torques.back().torque_limit_nm);
  EXPECT_GT(inbox_.torques.back().right_normal_force_n, 100.0);  // it stands on its wheels
  for (std::size_t k = 0; k < inbox_.scans.size(); ++k) EXPECT_EQ(static_cast<std::int64_t>(k + 1), inbox_.scans[k].seq);
  ASSERT_FALSE(inbox_.scans.empty());
  const edwa_lcm::laser_scan_t& scan = inbox_.scans.back();
  ASSERT_EQ(sim_->params().lidar.rays, scan.num_ranges);
  ASSERT_EQ(static_cast<std::size_t>(scan.num_ranges), scan.ranges_m.size());
  // The ray straight ahead sees the wall: its face at 3.75 m, the lidar mounted 0.8 m ahead of P.
  EXPECT_NEAR(3.75 - sim_->params().lidar.x_m, scan.ranges_m[scan.ranges_m.size() / 2], 0.06);
  EXPECT_EQ(0u, bridge_->counters().publish_errors);
}

TEST_F(LcmSimBridgeTest, VelocityCommandOnTheCommandChannelMovesTheVehicle) {
  drive(0.6, 0.0, 1.0);
  ASSERT_FALSE(inbox_.states.empty());
  EXPECT_GT(inbox_.states.back().v_mps, 0.3);
  EXPECT_GT(inbox_.states.back().x_m, 0.1);
  EXPECT_GT(inbox_.states.back().odom_v_mps, 0.3);
  EXPECT_GT(sim_->groundTruth().velocity.v_mps, 0.3);
  EXPECT_EQ(10u, bridge_->counters().commands);
  EXPECT_EQ(0u, bridge_->counters().ignored_commands);
  EXPECT_GT(inbox_.torques.back().right_applied_nm, 0.0);  // driving forward
}

TEST_F(LcmSimBridgeTest, LoadSetChangesThePublishedTotalMass) {
  const double own_kg = cfg().vehicle().own.mass_kg;
  run(0.1);
  EXPECT_NEAR(own_kg, inbox_.states.back().total_mass_kg, 1e-9);
  sendLoads(loadSet(3, {container(0.3, 0.15, 0.0), container(0.3, 0.15, 0.27)}));  // two stacked, on the left
  run(0.1);
  const double load_kg = 2 * cfg().load_presets.at("table5_container").mass_kg;
  EXPECT_NEAR(own_kg + load_kg, inbox_.states.back().total_mass_kg, 1e-9);
  EXPECT_NEAR(load_kg, inbox_.states.back().load_mass_kg, 1e-9);
  EXPECT_EQ(2, inbox_.states.back().load_count);
  EXPECT_GT(inbox_.states.back().com_y_m, sim_->vehicle().own.com_y_m);  // the CoM moved left
  ASSERT_EQ(1u, inbox_.load_changes.size());
  const edwa_lcm::load_changed_t& ev = inbox_.load_changes.front();
  EXPECT_EQ(3, ev.request_id);
  EXPECT_EQ("station 3", ev.station);
  EXPECT_NEAR(own_kg + load_kg, ev.total_mass_kg, 1e-9);
  EXPECT_NEAR(0.15, ev.load_com_y_m, 1e-9);
  ASSERT_EQ(2, ev.num_loads);
  EXPECT_EQ("table5_container", ev.loads[0].preset);
  EXPECT_DOUBLE_EQ(0.09, ev.loads[0].z_m);  // z_m = 0: standing on the deck
  EXPECT_DOUBLE_EQ(0.27, ev.loads[1].z_m);
  EXPECT_DOUBLE_EQ(cfg().load_presets.at("table5_container").length_m, ev.loads[1].length_m);
  EXPECT_EQ(0u, bridge_->counters().rejected_load_sets);
}

TEST_F(LcmSimBridgeTest, InvalidLoadSetIsRejectedAndNothingChanges) {
  sendLoads(loadSet(1, {container(0.3, 0.15, 0.0)}));
  run(0.1);
  ASSERT_EQ(1u, inbox_.load_changes.size());
  const double mass_before = inbox_.states.back().total_mass_kg;
  const std::vector<BoxLoad> loads_before = sim_->loads();

  edwa_lcm::box_load_t negative = container(-0.3, -0.15, 0.0);
  negative.mass_kg = -5.0;
  sendLoads(loadSet(2, {container(0.3, 0.15, 0.0), negative}));
  EXPECT_NE(std::string::npos, bridge_->lastRejection().find("loads[1].mass_kg")) << bridge_->lastRejection();
  EXPECT_NE(std::string::npos, log_.str().find("rejected load set 2")) << log_.str();

  edwa_lcm::box_load_t unknown = container(0.0, 0.0, 0.0);
  unknown.preset = "piano";
  sendLoads(loadSet(3, {unknown}));
  EXPECT_NE(std::string::npos, bridge_->lastRejection().find("loads[0].preset = 'piano'")) << bridge_->lastRejection();

  sendLoads(loadSet(4, {container(2.0, 0.0, 0.0)}));  // off the 1.65 m deck
  EXPECT_NE(std::string::npos, bridge_->lastRejection().find("loads[0]")) << bridge_->lastRejection();

  run(0.1);
  EXPECT_EQ(4u, bridge_->counters().load_sets);
  EXPECT_EQ(3u, bridge_->counters().rejected_load_sets);
  EXPECT_EQ(1u, inbox_.load_changes.size());  // no event for the rejected sets
  EXPECT_DOUBLE_EQ(mass_before, inbox_.states.back().total_mass_kg);
  ASSERT_EQ(loads_before.size(), sim_->loads().size());
  EXPECT_DOUBLE_EQ(loads_before[0].mass_kg, sim_->loads()[0].mass_kg);
  EXPECT_DOUBLE_EQ(loads_before[0].x_m, sim_->loads()[0].x_m);
}

TEST_F(LcmSimBridgeTest, MalformedPacketsAreDroppedWithOneThrottledWarningAndTheBridgeKeepsRunning) {
  // A valid one-box set, then the same bytes with num_loads patched (big-endian int32 after the
  // fingerprint, utime, request_id and the station string).
  const edwa_lcm::load_set_t good = loadSet(7, {container(0.3, 0.15, 0.0)});
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(good.getEncodedSize()));
  ASSERT_EQ(good.encode(bytes.data(), 0, static_cast<int>(bytes.size())), static_cast<int>(bytes.size()));
  const std::size_t count_at = 8 + 8 + 4 + 4 + good.station.size() + 1;
  const auto withCount = [&](std::int32_t n) {
    std::vector<std::uint8_t> b = bytes;
    const auto u = static_cast<std::uint32_t>(n);
    for (int k = 0; k < 4; ++k) b[count_at + k] = static_cast<std::uint8_t>(u >> (24 - 8 * k));
    return b;
  };
  const std::string& channel = bridge_->options().channels.set_loads;
  const auto send = [&](const std::vector<std::uint8_t>& b) {
    lcm_.publish(channel, b.data(), static_cast<unsigned int>(b.size()));
  };
  send(withCount(-1));  // was vector::_M_default_append, exit 1
  bridge_->handleIncoming();
  EXPECT_NE(std::string::npos, log_.str().find("num_loads = -1: expected 0 to 1")) << log_.str();
  send(withCount(2000000000));  // was std::bad_alloc
  send(withCount(2));           // more boxes than the bytes hold
  send(std::vector<std::uint8_t>(bytes.begin(), bytes.begin() + 10));  // truncated
  std::vector<std::uint8_t> no_nul = bytes;  // the preset's length 0: the decoder would assign(-1 chars)
  for (int k = 0; k < 4; ++k) no_nul[count_at + 4 + k] = 0;
  std::vector<std::uint8_t> garbage(300, 0xff);
  send(no_nul);
  for (int k = 0; k < 1000; ++k) send(garbage);  // a burst
  edwa_lcm::velocity_command_t c{};
  std::vector<std::uint8_t> cmd(static_cast<std::size_t>(c.getEncodedSize()));
  c.encode(cmd.data(), 0, static_cast<int>(cmd.size()));
  cmd[0] ^= 0x55;  // another type's fingerprint
  lcm_.publish(bridge_->options().channels.cmd_vel, cmd.data(), static_cast<unsigned int>(cmd.size()));
  run(0.1);
  EXPECT_EQ(1006u, bridge_->counters().bad_packets);
  EXPECT_EQ(0u, bridge_->counters().load_sets);
  EXPECT_EQ(0u, bridge_->counters().commands);
  EXPECT_EQ(1, countLines(log_.str(), "dropped a packet")) << log_.str();
  EXPECT_TRUE(sim_->loads().empty());
  // Still running: the well-formed set is taken, and after the warning interval the next bad
  // packet is reported with the count of those not shown.
  send(bytes);
  run(0.1);
  EXPECT_EQ(1u, bridge_->counters().load_sets);
  ASSERT_EQ(1u, sim_->loads().size());
  ASSERT_EQ(1u, inbox_.load_changes.size());
  EXPECT_EQ(7, inbox_.load_changes.back().request_id);
}

// Fuzz (issue 16, Deliver 4): seeded random mutations of well-formed load sets and commands
// (bytes flipped, cut, repeated; int32 fields set to hostile counts). Every packet is either
// taken, dropped as malformed or rejected as invalid; the bridge keeps running and accepts a good
// set afterwards.
TEST_F(LcmSimBridgeTest, FuzzedPacketsNeverStopTheBridge) {
  std::mt19937_64 rng(16);
  const edwa_lcm::load_set_t set = loadSet(5, {container(0.3, 0.15, 0.0), container(0.3, 0.15, 0.27), container(-0.3, -0.15, 0.0)});
  std::vector<std::uint8_t> good(static_cast<std::size_t>(set.getEncodedSize()));
  set.encode(good.data(), 0, static_cast<int>(good.size()));
  edwa_lcm::velocity_command_t c{0, 0.4, 0.1};
  std::vector<std::uint8_t> cmd(static_cast<std::size_t>(c.getEncodedSize()));
  c.encode(cmd.data(), 0, static_cast<int>(cmd.size()));
  const std::int32_t hostile[] = {-1, 0, 1, 2, 64, 65, 1000, 2000000000, -2147483647 - 1, 2147483647};
  const auto pick = [&](std::size_t n) { return static_cast<std::size_t>(rng() % n); };
  int cases = 0;
  for (int k = 0; k < 3000; ++k) {
    const bool load_set = k % 3 != 2;
    std::vector<std::uint8_t> b = load_set ? good : cmd;
    const int edits = 1 + static_cast<int>(rng() % 4);
    for (int e = 0; e < edits && !b.empty(); ++e) {
      const std::size_t at = pick(b.size());
      switch (rng() % 5) {
        case 0: b[at] = static_cast<std::uint8_t>(rng()); break;
        case 1: b.erase(b.begin() + static_cast<long>(at), b.begin() + static_cast<long>(std::min(b.size(), at + 1 + pick(16)))); break;
        case 2: b.insert(b.begin() + static_cast<long>(at), b.begin(), b.begin() + static_cast<long>(std::min(b.size(), 1 + pick(32)))); break;
        case 3: b.resize(at); break;
        default:
          if (at + 4 <= b.size()) {
            const auto u = static_cast<std::uint32_t>(hostile[pick(std::size(hostile))]);
            for (int i = 0; i < 4; ++i) b[at + i] = static_cast<std::uint8_t>(u >> (24 - 8 * i));
          }
      }
    }
    lcm_.publish(load_set ? bridge_->options().channels.set_loads : bridge_->options().channels.cmd_vel, b.data(),
                 static_cast<unsigned int>(b.size()));
    ++cases;
    if (k % 50 == 0) run(0.01);
  }
  run(0.1);
  const LcmSimBridge::Counters& n = bridge_->counters();
  std::printf("fuzz lcm packets: %d cases: %lu dropped as malformed, %lu load sets (%lu rejected), %lu commands (%lu ignored)\n",
              cases, static_cast<unsigned long>(n.bad_packets), static_cast<unsigned long>(n.load_sets),
              static_cast<unsigned long>(n.rejected_load_sets), static_cast<unsigned long>(n.commands),
              static_cast<unsigned long>(n.ignored_commands));
  EXPECT_EQ(static_cast<std::uint64_t>(cases), n.bad_packets + n.load_sets + n.commands);
  EXPECT_TRUE(std::isfinite(sim_->groundTruth().pose.x_m));
  sendLoads(loadSet(77, {container(0.3, 0.15, 0.0)}));
  run(0.05);
  ASSERT_FALSE(inbox_.load_changes.empty());
  EXPECT_EQ(77, inbox_.load_changes.back().request_id);
}

TEST_F(LcmSimBridgeTest, ABurstOfInvalidLoadSetsIsReportedOncePerInterval) {
  edwa_lcm::box_load_t heavy = container(0.3, 0.15, 0.0);
  heavy.mass_kg = -1.0;
  for (int k = 0; k < 200; ++k) sendLoads(loadSet(k, {heavy}));
  EXPECT_EQ(200u, bridge_->counters().rejected_load_sets);
  EXPECT_EQ(1, countLines(log_.str(), "rejected load set")) << log_.str();
}

TEST_F(LcmSimBridgeTest, NonFiniteCommandIsIgnoredWithOneThrottledWarning) {
  drive(0.5, 0.0, 0.5);
  for (int k = 0; k < 10; ++k) {  // a burst of bad commands, one per step
    command(std::numeric_limits<double>::quiet_NaN(), 0.0);
    run(0.001);
  }
  command(0.5, std::numeric_limits<double>::infinity());
  run(0.1);
  EXPECT_EQ(11u, bridge_->counters().ignored_commands);
  EXPECT_EQ(11u, sim_->ignoredCommands());
  EXPECT_EQ(1, countLines(log_.str(), "ignored a velocity command")) << log_.str();
  EXPECT_NE(std::string::npos, log_.str().find("v_mps = nan")) << log_.str();
  // The last good command still holds: the reference did not become NaN or drop to 0.
  EXPECT_NEAR(0.5, inbox_.states.back().reference_v_mps, 1e-9);
  EXPECT_TRUE(std::isfinite(inbox_.states.back().v_mps));
  EXPECT_GT(inbox_.states.back().v_mps, 0.2);
}

TEST_F(LcmSimBridgeTest, ACommandBeyondTheSpeedLimitsIsIgnoredAndTheLastGoodOneHolds) {
  drive(0.5, 0.0, 0.5);
  command(1e300, 0.0);  // was followed: the SGV accelerated at its torque limit into the wall
  run(0.2);
  command(0.5, -50.0);
  run(0.2);
  EXPECT_EQ(2u, bridge_->counters().ignored_commands);
  EXPECT_NE(std::string::npos, log_.str().find("v_mps = 1e+300, omega_rps = 0): expected finite values within "
                                               "controller.max_speed_mps 2 and max_turn_rate_rps 4"))
      << log_.str();
  EXPECT_NEAR(0.5, inbox_.states.back().reference_v_mps, 1e-9);
  EXPECT_LT(inbox_.states.back().v_mps, 0.7);
  EXPECT_LT(sim_->speedPeaks().command_v_mps, 0.51);
}

TEST_F(LcmSimBridgeTest, MissedPeriodsArePublishedOnceNotRepeated) {
  sim_->run(0.1);  // stepped behind the bridge's back: five state periods pass unseen
  bridge_->publishDue();
  bridge_->handleIncoming();
  EXPECT_EQ(1u, inbox_.states.size());
  EXPECT_EQ(1u, inbox_.powers.size());
  EXPECT_EQ(1u, inbox_.scans.size());
  EXPECT_NEAR(0.1, inbox_.states.back().sim_time_s, 1e-9);
}

TEST(LcmSimBridge, RejectsRatesAboveThePhysicsRate) {
  lcm::LCM lcm("memq://");
  SimParams p = loadSimParams(test::sourcePath("config/sim.yaml"));
  p.lidar.enabled = false;
  SgvSimulator sim(cfg(), p, cfg().vehicle(), nullptr, {});
  LcmSimBridge::Options o;
  o.state_rate_hz = 2000.0;
  std::ostringstream log;
  try {
    LcmSimBridge bridge(lcm, sim, cfg(), o, log);
    FAIL() << "expected InvalidInput";
  } catch (const InvalidInput& err) {
    EXPECT_NE(std::string::npos, std::string(err.what()).find("state_rate_hz = 2000")) << err.what();
  }
}

// The control loop reuses its messages and encode buffer: after the first publication of each
// kind, a second of stepping and publishing (and handling commands) allocates nothing in C++.
class LcmSimBridgeNoInboxTest : public LcmSimBridgeTest {
 protected:
  LcmSimBridgeNoInboxTest() : LcmSimBridgeTest(false) {}
};

TEST_F(LcmSimBridgeNoInboxTest, PublishingPathAllocatesNothingAfterWarmUp) {
  drive(0.5, 0.0, 0.3);  // every message kind published at least once
  const edwa_lcm::velocity_command_t c{0, 0.5, 0.1};
  std::vector<std::uint8_t> buf(static_cast<std::size_t>(c.getEncodedSize()));
  c.encode(buf.data(), 0, static_cast<int>(buf.size()));
  g_allocations = 0;
  g_count_allocations = true;
  for (int k = 0; k < 1000; ++k) {
    if (k % 100 == 0) lcm_.publish(bridge_->options().channels.cmd_vel, buf.data(), static_cast<unsigned int>(buf.size()));
    bridge_->step();
  }
  g_count_allocations = false;
  EXPECT_EQ(0, g_allocations.load());
  g_count_allocations = true;  // the counter itself works
  std::vector<double> probe(16);
  g_count_allocations = false;
  EXPECT_EQ(1, g_allocations.load());
  EXPECT_EQ(3u + 10u, bridge_->counters().commands);
  EXPECT_GE(bridge_->counters().state, 65u);
}

}  // namespace
}  // namespace edwa
