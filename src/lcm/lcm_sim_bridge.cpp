#include "energy_dwa_local_planner/lcm/lcm_sim_bridge.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <iostream>

#include "energy_dwa_local_planner/common/invalid_input.hpp"

namespace edwa {
namespace {

std::int64_t wallUtime() {
  using namespace std::chrono;
  return duration_cast<microseconds>(system_clock::now().time_since_epoch()).count();
}

// Physics steps per publication at `rate_hz`, at least one.
std::uint64_t periodSteps(double rate_hz, double step_s) {
  return static_cast<std::uint64_t>(std::max(1L, std::lround(1.0 / (rate_hz * step_s))));
}

// An LCM box as the simulator's BoxLoad (SgvConfig::resolveLoad: a preset supplies the fields left
// at 0, z_m = 0 means standing on the deck). Validation is the simulator's.
BoxLoad toBoxLoad(const edwa_lcm::box_load_t& in, const SgvConfig& sgv, const std::string& field) {
  return sgv.resolveLoad(LoadRequest::fromMessageFields(in.preset, in.mass_kg, in.length_m, in.width_m, in.height_m,
                                                        in.x_m, in.y_m, in.z_m),
                         field);
}

}  // namespace

void LcmSimBridge::Options::validate(double physics_step_s) const {
  const double max_hz = 1.0 / physics_step_s;
  const std::pair<const char*, double> rates[] = {
      {"state_rate_hz", state_rate_hz}, {"torques_rate_hz", torques_rate_hz}, {"power_rate_hz", power_rate_hz}};
  for (const auto& [field, rate] : rates)
    if (!(rate > 0.0 && rate <= max_hz))  // also false for NaN
      throw InvalidInput(field, formatNumber(rate), "a rate in (0, " + formatNumber(max_hz) + "] Hz (at most the physics rate)");
  requireNonNegative(warning_interval_s, "warning_interval_s");
  const std::pair<const char*, const std::string*> names[] = {
      {"channels.state", &channels.state},     {"channels.scan", &channels.scan},
      {"channels.torques", &channels.torques}, {"channels.power", &channels.power},
      {"channels.load_changed", &channels.load_changed}, {"channels.cmd_vel", &channels.cmd_vel},
      {"channels.set_loads", &channels.set_loads}};
  for (const auto& [field, name] : names)
    if (name->empty()) throw InvalidInput(field, "''", "a non-empty LCM channel name");
}

bool LcmSimBridge::Throttle::allow(double interval_s) {
  const auto now = std::chrono::steady_clock::now();
  if (shown && std::chrono::duration<double>(now - last).count() < interval_s) {
    ++suppressed;
    return false;
  }
  shown = true;
  last = now;
  return true;
}

LcmSimBridge::LcmSimBridge(lcm::LCM& lcm, SgvSimulator& sim, const SgvConfig& sgv)
    : LcmSimBridge(lcm, sim, sgv, Options{}, std::cerr) {}

LcmSimBridge::LcmSimBridge(lcm::LCM& lcm, SgvSimulator& sim, const SgvConfig& sgv, const Options& options,
                           std::ostream& log)
    : lcm_(lcm), sim_(sim), sgv_(sgv), options_(options), log_(log) {
  const double step_s = sim_.params().physics.step_s;
  options_.validate(step_s);
  if (!lcm_.good()) throw InvalidInput("lcm", "not initialised", "a working LCM instance (check the LCM URL)");
  state_period_ = periodSteps(options_.state_rate_hz, step_s);
  torques_period_ = periodSteps(options_.torques_rate_hz, step_s);
  power_period_ = periodSteps(options_.power_rate_hz, step_s);
  state_slot_ = sim_.stepCount() / state_period_;
  torques_slot_ = sim_.stepCount() / torques_period_;
  power_slot_ = sim_.stepCount() / power_period_;
  scan_sequence_ = sim_.scanSequence();
  load_presets_.assign(sim_.loads().size(), std::string());

  // Size what the publishing path reuses once, here.
  const LidarParams& lidar = sim_.params().lidar;
  scan_msg_.mount_x_m = lidar.x_m;
  scan_msg_.mount_y_m = lidar.y_m;
  scan_msg_.mount_z_m = lidar.z_m;
  scan_msg_.mount_yaw_rad = lidar.yaw_rad;
  scan_msg_.ranges_m.reserve(static_cast<std::size_t>(std::max(0, lidar.rays)));
  state_msg_.section.reserve(64);
  buffer_.resize(static_cast<std::size_t>(
      std::max({state_msg_.getEncodedSize(), torques_msg_.getEncodedSize(), power_msg_.getEncodedSize(),
                scan_msg_.getEncodedSize() + 4 * std::max(0, lidar.rays)}) + 256));

  subscriptions_.push_back(lcm_.subscribe(options_.channels.cmd_vel, &LcmSimBridge::onCommandPacket, this));
  subscriptions_.push_back(lcm_.subscribe(options_.channels.set_loads, &LcmSimBridge::onLoadSetPacket, this));
}

LcmSimBridge::~LcmSimBridge() {
  for (lcm::Subscription* s : subscriptions_)
    if (s) lcm_.unsubscribe(s);
}

int LcmSimBridge::handleIncoming() {
  // Bounded, so a flood of messages cannot starve the simulation.
  constexpr int kMaxPerCall = 1000;
  int handled = 0;
  while (handled < kMaxPerCall && lcm_.handleTimeout(0) > 0) ++handled;
  return handled;
}

void LcmSimBridge::step() {
  handleIncoming();
  sim_.step();
  publishDue();
}

void LcmSimBridge::publishDue() {
  const std::uint64_t n = sim_.stepCount();
  const bool state = n / state_period_ != state_slot_;
  const bool torques = n / torques_period_ != torques_slot_;
  const bool power = n / power_period_ != power_slot_;
  const bool scan = sim_.scanSequence() != scan_sequence_;
  if (!(state || torques || power || scan)) return;
  const std::int64_t utime = wallUtime();
  if (state) publishState(utime);
  if (torques) publishTorques(utime);
  if (power) publishPower(utime);
  if (scan) publishScan(utime);
}

void LcmSimBridge::publishAll() {
  const std::int64_t utime = wallUtime();
  publishState(utime);
  publishTorques(utime);
  publishPower(utime);
  if (sim_.lidarEnabled() && sim_.scanSequence() > 0) publishScan(utime);
}

template <class Message>
void LcmSimBridge::publish(const std::string& channel, const Message& msg, std::uint64_t& counter) {
  const int size = msg.getEncodedSize();
  if (buffer_.size() < static_cast<std::size_t>(size)) buffer_.resize(static_cast<std::size_t>(size));
  const int encoded = msg.encode(buffer_.data(), 0, size);
  if (encoded < 0 || lcm_.publish(channel, buffer_.data(), static_cast<unsigned int>(encoded)) != 0) {
    ++counters_.publish_errors;
    if (publish_warning_.allow(options_.warning_interval_s))
      log_ << "lcm_sim: warning: publishing on " << channel << " failed (" << counters_.publish_errors
           << " failures so far)" << std::endl;
    return;
  }
  ++counter;
}

void LcmSimBridge::publishState(std::int64_t utime) {
  state_slot_ = sim_.stepCount() / state_period_;
  const GroundTruth g = sim_.groundTruth();
  const Odometry& odom = sim_.odometry();
  const WheelReadout& w = sim_.wheels();
  const BodyVelocity ref = sim_.reference();
  const CollisionReadout& c = sim_.collisions();
  edwa_lcm::sgv_state_t& m = state_msg_;
  m.utime = utime;
  m.sim_time_s = sim_.time();
  m.step_count = static_cast<std::int64_t>(sim_.stepCount());
  m.x_m = g.pose.x_m;
  m.y_m = g.pose.y_m;
  m.yaw_rad = g.pose.yaw_rad;
  m.pitch_rad = g.pitch_rad;
  m.roll_rad = g.roll_rad;
  m.v_mps = g.velocity.v_mps;
  m.omega_rps = g.velocity.omega_rps;
  m.odom_x_m = odom.pose.x_m;
  m.odom_y_m = odom.pose.y_m;
  m.odom_yaw_rad = odom.pose.yaw_rad;
  m.odom_v_mps = odom.velocity.v_mps;
  m.odom_omega_rps = odom.velocity.omega_rps;
  m.wheel_right_position_rad = w.position_rad.right;
  m.wheel_left_position_rad = w.position_rad.left;
  m.wheel_right_velocity_rps = w.velocity_rps.right;
  m.wheel_left_velocity_rps = w.velocity_rps.left;
  m.wheel_right_effort_nm = w.effort_nm.right;
  m.wheel_left_effort_nm = w.effort_nm.left;
  m.reference_v_mps = ref.v_mps;
  m.reference_omega_rps = ref.omega_rps;
  m.total_mass_kg = g.loaded.inertial.mass_kg;
  m.com_x_m = g.loaded.inertial.com_x_m;
  m.com_y_m = g.loaded.inertial.com_y_m;
  m.inertia_z_kgm2 = g.loaded.inertial.inertia_com_kgm2;
  m.load_mass_kg = g.loaded.load_mass_kg;
  m.load_count = static_cast<std::int32_t>(sim_.loads().size());
  m.collision_events = c.events;
  m.in_contact = c.in_contact;
  if (m.section != sim_.section()) m.section = sim_.section();
  publish(options_.channels.state, m, counters_.state);
}

void LcmSimBridge::publishTorques(std::int64_t utime) {
  torques_slot_ = sim_.stepCount() / torques_period_;
  const WheelPair applied = sim_.appliedTorque();
  const WheelPair measured = sim_.wheels().effort_nm;
  const WheelPair normal = sim_.wheelNormalForce();
  edwa_lcm::wheel_torques_t& m = torques_msg_;
  m.utime = utime;
  m.sim_time_s = sim_.time();
  m.right_applied_nm = applied.right;
  m.left_applied_nm = applied.left;
  m.right_measured_nm = measured.right;
  m.left_measured_nm = measured.left;
  m.torque_limit_nm = sgv_.motor.torque_limit_nm;
  m.right_normal_force_n = normal.right;
  m.left_normal_force_n = normal.left;
  publish(options_.channels.torques, m, counters_.torques);
}

void LcmSimBridge::publishPower(std::int64_t utime) {
  power_slot_ = sim_.stepCount() / power_period_;
  const PowerReadout p = sim_.power();
  edwa_lcm::power_t& m = power_msg_;
  m.utime = utime;
  m.sim_time_s = sim_.time();
  m.right_power_w = p.power_w.right;
  m.left_power_w = p.power_w.left;
  m.right_current_a = p.current_a.right;
  m.left_current_a = p.current_a.left;
  m.right_energy_j = p.energy_j.right;
  m.left_energy_j = p.energy_j.left;
  m.total_energy_j = p.total_energy_j;
  m.state_of_charge = p.state_of_charge;
  m.depth_of_discharge = p.depth_of_discharge;
  const EnergyBreakdown b = sim_.energyBreakdown();
  edwa_lcm::energy_breakdown_t& e = m.breakdown;
  e.itemised = b.itemised;
  e.total_j = b.total_j;
  e.idle_j = b.idle_j.sum();
  e.copper_j = b.copper_j.sum();
  e.drivetrain_j = b.drivetrain_j.sum();
  e.wheel_rolling_j = b.wheel_rolling_j.sum();
  e.caster_rolling_j = b.caster_rolling_j;
  e.braking_j = b.braking_j.sum();
  e.kinetic_j = b.kinetic_j;
  e.residual_j = b.residual_j;
  e.turning_j = b.turning_j;
  e.shaft_work_j = b.shaft_work_j.sum();
  const auto pair = [](const WheelPair& w, double out[2]) { out[0] = w.right, out[1] = w.left; };
  pair(b.electrical_j, e.electrical_j);
  pair(b.idle_j, e.motor_idle_j);
  pair(b.copper_j, e.motor_copper_j);
  pair(b.drivetrain_j, e.motor_drivetrain_j);
  pair(b.wheel_rolling_j, e.motor_wheel_rolling_j);
  pair(b.braking_j, e.motor_braking_j);
  pair(b.shaft_work_j, e.motor_shaft_work_j);
  publish(options_.channels.power, m, counters_.power);
}

void LcmSimBridge::publishScan(std::int64_t utime) {
  scan_sequence_ = sim_.scanSequence();
  const LaserScanData& s = sim_.scan();
  edwa_lcm::laser_scan_t& m = scan_msg_;
  m.utime = utime;
  m.sim_time_s = s.stamp_s;
  m.seq = static_cast<std::int64_t>(scan_sequence_);
  m.angle_min_rad = s.angle_min_rad;
  m.angle_increment_rad = s.angle_increment_rad;
  m.range_min_m = s.range_min_m;
  m.range_max_m = s.range_max_m;
  m.ranges_m.assign(s.ranges.begin(), s.ranges.end());  // within the capacity reserved up front
  m.num_ranges = static_cast<std::int32_t>(m.ranges_m.size());
  publish(options_.channels.scan, m, counters_.scan);
}

void LcmSimBridge::setLoads(const std::vector<BoxLoad>& loads, const std::string& station) {
  sim_.setLoads(loads);
  load_presets_.assign(loads.size(), std::string());
  publishLoadChanged(-1, station);
}

void LcmSimBridge::publishLoadChanged(std::int32_t request_id, const std::string& station) {
  const Pose2D pose = sim_.groundTruth().pose;
  const LoadedVehicle& lv = sim_.loadedVehicle();
  const std::vector<BoxLoad>& loads = sim_.loads();
  edwa_lcm::load_changed_t& m = load_changed_msg_;
  m.utime = wallUtime();
  m.sim_time_s = sim_.time();
  m.request_id = request_id;
  m.station = station;
  m.x_m = pose.x_m;
  m.y_m = pose.y_m;
  m.yaw_rad = pose.yaw_rad;
  m.total_mass_kg = lv.inertial.mass_kg;
  m.com_x_m = lv.inertial.com_x_m;
  m.com_y_m = lv.inertial.com_y_m;
  m.inertia_z_kgm2 = lv.inertial.inertia_com_kgm2;
  m.load_mass_kg = lv.load_mass_kg;
  m.load_com_x_m = lv.load_com_x_m;
  m.load_com_y_m = lv.load_com_y_m;
  m.loads.resize(loads.size());
  for (std::size_t i = 0; i < loads.size(); ++i) {
    edwa_lcm::box_load_t& b = m.loads[i];
    b.preset = i < load_presets_.size() ? load_presets_[i] : std::string();
    b.mass_kg = loads[i].mass_kg;
    b.length_m = loads[i].length_m;
    b.width_m = loads[i].width_m;
    b.height_m = loads[i].height_m;
    b.x_m = loads[i].x_m;
    b.y_m = loads[i].y_m;
    b.z_m = loads[i].z_m;
  }
  m.num_loads = static_cast<std::int32_t>(m.loads.size());
  publish(options_.channels.load_changed, m, counters_.load_changed);
}

void LcmSimBridge::rejectPacket(const std::string& channel, const std::string& why) {
  ++counters_.bad_packets;
  if (!packet_warning_.allow(options_.warning_interval_s)) return;
  log_ << "lcm_sim: warning: dropped a packet on " << channel << ": " << why << "; " << counters_.bad_packets
       << " dropped so far";
  if (packet_warning_.suppressed > 0) log_ << ", " << packet_warning_.suppressed << " not shown";
  log_ << std::endl;
  packet_warning_.suppressed = 0;
}

void LcmSimBridge::onCommandPacket(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
  edwa_lcm::velocity_command_t msg;
  if (msg.decode(rbuf->data, 0, static_cast<int>(rbuf->data_size)) < 0)
    return rejectPacket(channel, std::to_string(rbuf->data_size) + " bytes that are not an edwa_lcm.velocity_command_t");
  onCommand(channel, msg);
}

void LcmSimBridge::onLoadSetPacket(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
  // lcm-gen's decoder trusts the sizes it reads: num_loads (resize(-1), resize(2e9)) and each
  // string's length (a length of INT_MIN copies 2 GB past the packet). So the packet's framing is
  // walked first: the station, num_loads, then each box's preset string and its 7 doubles. Each
  // box takes at least 61 bytes (an empty preset and 7 doubles).
  const auto* data = static_cast<const std::uint8_t*>(rbuf->data);
  const int size = static_cast<int>(rbuf->data_size);
  const auto int32At = [&](int pos, std::int32_t& out) {
    return __int32_t_decode_array(data, pos, size - pos, &out, 1) == 4;
  };
  constexpr int kHeader = 8 + 8 + 4;  // fingerprint, utime, request_id
  std::int32_t station_bytes = 0, count = 0;
  const bool framed = size >= kHeader + 4 && int32At(kHeader, station_bytes) && station_bytes >= 1 &&
                      station_bytes <= size - kHeader - 8 && int32At(kHeader + 4 + station_bytes, count);
  if (!framed) return rejectPacket(channel, std::to_string(size) + " bytes that are not an edwa_lcm.load_set_t");
  constexpr int kMinBoxBytes = 4 + 1 + 7 * 8;
  const int room = (size - kHeader - 8 - station_bytes) / kMinBoxBytes;
  if (count < 0 || count > kMaxLoadsPerSet || count > room)
    return rejectPacket(channel, "load set num_loads = " + std::to_string(count) + ": expected 0 to " +
                                     std::to_string(std::min(kMaxLoadsPerSet, std::max(room, 0))) +
                                     " (at most " + std::to_string(kMaxLoadsPerSet) + " boxes, and what its " +
                                     std::to_string(size) + " bytes hold)");
  int pos = kHeader + 4 + station_bytes + 4;
  for (std::int32_t i = 0; i < count; ++i) {
    std::int32_t preset_bytes = 0;
    if (!int32At(pos, preset_bytes) || preset_bytes < 1 || preset_bytes > size - pos - 4 - 7 * 8)
      return rejectPacket(channel, "load set loads[" + std::to_string(i) + "].preset length = " +
                                       std::to_string(preset_bytes) + ": expected 1 to what the packet holds");
    pos += 4 + preset_bytes + 7 * 8;
  }
  edwa_lcm::load_set_t msg;
  int decoded = -1;
  try {  // a string length of 0 (no room for its NUL) makes the decoder's assign() throw
    decoded = msg.decode(rbuf->data, 0, size);
  } catch (const std::exception&) {
    decoded = -1;
  }
  if (decoded < 0) return rejectPacket(channel, std::to_string(size) + " bytes that are not an edwa_lcm.load_set_t");
  onLoadSet(channel, msg);
}

void LcmSimBridge::onCommand(const std::string& channel, const edwa_lcm::velocity_command_t& msg) {
  ++counters_.commands;
  if (sim_.commandVelocity({msg.v_mps, msg.omega_rps})) return;
  ++counters_.ignored_commands;
  if (!command_warning_.allow(options_.warning_interval_s)) return;
  log_ << "lcm_sim: warning: ignored a velocity command on " << channel << " (v_mps = " << formatNumber(msg.v_mps)
       << ", omega_rps = " << formatNumber(msg.omega_rps) << "): expected finite values within controller.max_speed_mps "
       << formatNumber(sim_.params().control.max_speed_mps) << " and max_turn_rate_rps "
       << formatNumber(sim_.params().control.max_turn_rate_rps) << "; " << counters_.ignored_commands << " ignored so far";
  if (command_warning_.suppressed > 0) log_ << ", " << command_warning_.suppressed << " not shown";
  log_ << std::endl;
  command_warning_.suppressed = 0;
}

void LcmSimBridge::onLoadSet(const std::string& channel, const edwa_lcm::load_set_t& load_set) {
  const edwa_lcm::load_set_t* msg = &load_set;
  ++counters_.load_sets;
  try {
    std::vector<BoxLoad> loads;
    std::vector<std::string> presets;
    loads.reserve(msg->loads.size());
    for (std::size_t i = 0; i < msg->loads.size(); ++i) {
      loads.push_back(toBoxLoad(msg->loads[i], sgv_, "loads[" + std::to_string(i) + "]"));
      presets.push_back(msg->loads[i].preset);
    }
    sim_.setLoads(loads);  // validates first: on InvalidInput nothing has changed
    load_presets_ = std::move(presets);
  } catch (const InvalidInput& err) {
    ++counters_.rejected_load_sets;
    last_rejection_ = err.what();
    if (!load_set_warning_.allow(options_.warning_interval_s)) return;
    log_ << "lcm_sim: rejected load set " << msg->request_id << " on " << channel
         << (msg->station.empty() ? "" : " (" + msg->station + ")") << ": " << err.what()
         << "; the load set is unchanged";
    if (load_set_warning_.suppressed > 0) log_ << " (" << load_set_warning_.suppressed << " rejections not shown)";
    log_ << std::endl;
    load_set_warning_.suppressed = 0;
    return;
  }
  publishLoadChanged(msg->request_id, msg->station);
}

}  // namespace edwa
