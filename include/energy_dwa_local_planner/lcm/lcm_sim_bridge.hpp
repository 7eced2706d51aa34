// LcmSimBridge: an SgvSimulator on LCM, without ROS (DESIGN.md §2, "LCM front end").
//
// Publishes (rates in simulated time, rounded to whole physics steps):
//   EDWA_STATE         edwa_lcm.sgv_state_t      state_rate_hz (50 Hz)
//   EDWA_TORQUES       edwa_lcm.wheel_torques_t  torques_rate_hz (50 Hz)
//   EDWA_POWER         edwa_lcm.power_t          power_rate_hz (10 Hz)
//   EDWA_SCAN          edwa_lcm.laser_scan_t     whenever the simulator has a new scan
//   EDWA_LOAD_CHANGED  edwa_lcm.load_changed_t   after every change of the load set
// Subscribes:
//   EDWA_CMD_VEL       edwa_lcm.velocity_command_t  → SgvSimulator::commandVelocity
//   EDWA_SET_LOADS     edwa_lcm.load_set_t          → SgvSimulator::setLoads (at most kMaxLoadsPerSet)
// A packet that does not decode, or a load set announcing a negative count, more than
// kMaxLoadsPerSet boxes or more than its bytes can hold, is dropped and counted (bad_packets); the
// warnings about them are rate-limited to one per warning_interval_s, with the number not shown.
//
// Single-threaded: incoming messages are handled (and act on the simulator) inside
// handleIncoming(), between physics steps. The publishing path reuses its messages and encode
// buffer, so after the first publication of each kind it does not allocate.
#pragma once

#include <chrono>
#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "edwa_lcm/laser_scan_t.hpp"
#include "edwa_lcm/load_changed_t.hpp"
#include "edwa_lcm/load_set_t.hpp"
#include "edwa_lcm/power_t.hpp"
#include "edwa_lcm/sgv_state_t.hpp"
#include "edwa_lcm/velocity_command_t.hpp"
#include "edwa_lcm/wheel_torques_t.hpp"
#include "energy_dwa_local_planner/sgv_config.hpp"
#include "energy_dwa_local_planner/sim/sgv_simulator.hpp"

namespace edwa {

class LcmSimBridge {
 public:
  // Boxes one load set may carry (a deck of 1.65 x 0.76 m holds far fewer real ones).
  static constexpr std::int32_t kMaxLoadsPerSet = 64;

  struct Channels {
    std::string state = "EDWA_STATE";
    std::string scan = "EDWA_SCAN";
    std::string torques = "EDWA_TORQUES";
    std::string power = "EDWA_POWER";
    std::string load_changed = "EDWA_LOAD_CHANGED";
    std::string cmd_vel = "EDWA_CMD_VEL";
    std::string set_loads = "EDWA_SET_LOADS";
  };

  struct Options {
    Channels channels;
    double state_rate_hz = 50.0;    // sim time; at most the physics rate
    double torques_rate_hz = 50.0;  // the controller's rate
    double power_rate_hz = 10.0;
    double warning_interval_s = 1.0;  // wall time between repeated warnings of one kind
    // InvalidInput naming the option when a rate is not in (0, 1/physics_step_s].
    void validate(double physics_step_s) const;
  };

  // What went through the bridge since it was made.
  struct Counters {
    std::uint64_t state = 0;
    std::uint64_t torques = 0;
    std::uint64_t power = 0;
    std::uint64_t scan = 0;
    std::uint64_t load_changed = 0;
    std::uint64_t commands = 0;          // velocity commands received
    std::uint64_t ignored_commands = 0;  // of those, non-finite ones the simulator ignored
    std::uint64_t load_sets = 0;         // load sets received
    std::uint64_t rejected_load_sets = 0;
    std::uint64_t publish_errors = 0;    // lcm publish() failures
    std::uint64_t bad_packets = 0;       // packets that did not decode (or announced too many loads)
  };

  // References `lcm`, `sim` and `sgv` (for load presets), which must outlive the bridge.
  // Subscribes to the command and load channels. Warnings and rejections go to `log`.
  // Throws InvalidInput for bad options.
  LcmSimBridge(lcm::LCM& lcm, SgvSimulator& sim, const SgvConfig& sgv, const Options& options,
               std::ostream& log);
  LcmSimBridge(lcm::LCM& lcm, SgvSimulator& sim, const SgvConfig& sgv);  // defaults, std::cerr
  ~LcmSimBridge();
  LcmSimBridge(const LcmSimBridge&) = delete;
  LcmSimBridge& operator=(const LcmSimBridge&) = delete;

  // Handles every message already waiting, without blocking. Returns how many were handled.
  int handleIncoming();
  // Publishes what is due at the simulator's current step: state, torques and power once per
  // period (a period whose publication was missed is published once, late, not repeated), the
  // scan when the simulator's scan counter moved.
  void publishDue();
  // handleIncoming(), one physics step, publishDue(). Throws SimulationDiverged.
  void step();
  // Publishes state, torques, power and (if there is one) the current scan now, off schedule.
  void publishAll();
  // Replaces the load set from code (e.g. the scenario's loads at start) and announces it on
  // EDWA_LOAD_CHANGED with request_id −1. Throws InvalidInput, like SgvSimulator::setLoads.
  void setLoads(const std::vector<BoxLoad>& loads, const std::string& station);

  const Counters& counters() const { return counters_; }
  const Options& options() const { return options_; }
  // The reason the last load set was rejected ("" if none was).
  const std::string& lastRejection() const { return last_rejection_; }

 private:
  // Repeats of one warning within `interval` are counted and summarised in the next one shown.
  struct Throttle {
    std::chrono::steady_clock::time_point last{};
    bool shown = false;
    std::uint64_t suppressed = 0;
    bool allow(double interval_s);
  };

  // Raw subscriptions: the bridge decodes itself, so a malformed packet is counted and reported
  // (rate-limited) instead of reaching lcm-gen's decoder unchecked (it resizes `loads` to any
  // num_loads it reads: -1 or 2e9 ended lcm_sim in std::bad_alloc).
  void onCommandPacket(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
  void onLoadSetPacket(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
  void onCommand(const std::string& channel, const edwa_lcm::velocity_command_t& msg);
  void onLoadSet(const std::string& channel, const edwa_lcm::load_set_t& msg);
  void rejectPacket(const std::string& channel, const std::string& why);
  void publishState(std::int64_t utime);
  void publishTorques(std::int64_t utime);
  void publishPower(std::int64_t utime);
  void publishScan(std::int64_t utime);
  void publishLoadChanged(std::int32_t request_id, const std::string& station);
  template <class Message>
  void publish(const std::string& channel, const Message& msg, std::uint64_t& counter);

  lcm::LCM& lcm_;
  SgvSimulator& sim_;
  const SgvConfig& sgv_;
  Options options_;
  std::ostream& log_;
  std::vector<lcm::Subscription*> subscriptions_;

  // Publication periods in physics steps, and the period index last published.
  std::uint64_t state_period_ = 20, torques_period_ = 20, power_period_ = 100;
  std::uint64_t state_slot_ = 0, torques_slot_ = 0, power_slot_ = 0;
  std::uint64_t scan_sequence_ = 0;

  // Reused messages and encode buffer (no allocation on the publishing path).
  edwa_lcm::sgv_state_t state_msg_{};
  edwa_lcm::wheel_torques_t torques_msg_{};
  edwa_lcm::power_t power_msg_{};
  edwa_lcm::laser_scan_t scan_msg_{};
  edwa_lcm::load_changed_t load_changed_msg_{};
  std::vector<std::uint8_t> buffer_;
  // Preset names of the current loads (parallel to sim.loads(); "" where none was given).
  std::vector<std::string> load_presets_;

  Counters counters_;
  std::string last_rejection_;
  Throttle command_warning_;
  Throttle publish_warning_;
  Throttle packet_warning_;
  Throttle load_set_warning_;
};

}  // namespace edwa
