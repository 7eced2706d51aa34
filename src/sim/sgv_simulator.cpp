#include "energy_dwa_local_planner/sim/sgv_simulator.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>

#include <ode/ode.h>

#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/dynamics/kinematics.hpp"
#include "energy_dwa_local_planner/dynamics/resistance.hpp"
#include "energy_dwa_local_planner/dynamics/support_loads.hpp"
#include "ode_world.hpp"

namespace edwa {
namespace {

using namespace ode_world;

// Adds the time since the previous lap to one stage of a StepProfile; does nothing without one.
class StageClock {
 public:
  explicit StageClock(StepProfile* profile) : profile_(profile) {
    if (profile_) last_ = std::chrono::steady_clock::now();
  }
  void lap(int stage) {
    if (!profile_) return;
    const auto now = std::chrono::steady_clock::now();
    profile_->seconds[static_cast<std::size_t>(stage)] += std::chrono::duration<double>(now - last_).count();
    last_ = now;
  }

 private:
  StepProfile* profile_;
  std::chrono::steady_clock::time_point last_;
};

}  // namespace

using namespace ode_world;

const char* StepProfile::name(int stage) {
  static const char* const names[kStages] = {"forces", "collision", "solver", "contacts", "controller", "lidar"};
  return stage >= 0 && stage < kStages ? names[stage] : "?";
}

double StepProfile::totalS() const {
  double sum = 0.0;
  for (const double s : seconds) sum += s;
  return sum;
}

void SgvSimulator::reset(const Pose2D& pose) {
  if (map_) {
    const std::string problem = map_->bodyProblem(pose, vehicle_.body_length_m, vehicle_.body_width_m);
    if (!problem.empty())
      throw InvalidInput("start pose", "(" + formatNumber(pose.x_m) + ", " + formatNumber(pose.y_m) + ", " +
                                           formatNumber(pose.yaw_rad) + ")",
                         "a pose where the SGV stands on the map's free cells (" + problem + ", map " +
                             map_->source() + ")");
  }
  restart(pose);
}

void SgvSimulator::restart(const Pose2D& pose) {
  rng_.seed(params_.seed);
  ode_seed_ = static_cast<unsigned long>(params_.seed);
  time_s_ = 0.0;
  steps_ = 0;
  command_ = {};
  command_time_s_ = -1e9;
  open_loop_ = false;
  reference_ = {};
  reference_rate_ = {};
  motor_torque_ = applied_torque_ = last_power_w_ = wheel_normal_n_ = {};
  wheels_ = {};
  true_wheel_angle_ = {};
  odometry_ = {};
  collisions_ = {};
  peaks_ = {};
  energy_.reset();
  breakdown_ = {};
  breakdown_.itemised = power_model_.kind() == PowerModelKind::kDcMotor;
  battery_ = Battery(sgv_.battery);
  scan_ = {};
  scan_sequence_ = 0;
  buildVehicle(pose, {});
  controller_.reset();
  if (params_.control.type == "pi") {
    PiGains g = params_.control.pi;
    g.torque_limit_nm = sgv_.motor.torque_limit_nm;
    controller_ = std::make_unique<WheelPiController>(g, vehicle_.drive);
  } else {
    AsmcGains g = params_.control.asmc;
    g.torque_limit_nm = sgv_.motor.torque_limit_nm;
    // Seeded with the unloaded vehicle: the controller is not told the load, it adapts to it.
    const Eigen::Matrix<double, 2, 3> wheel_loads = sgv_.resistance.gravity_mps2 * supportLoadMap(vehicle_).topRows<2>();
    controller_ = std::make_unique<AdaptiveSlidingModeController>(g, vehicle_.own, vehicle_.drive,
                                                                  sgv_.resistance.wheel_speed_smoothing_rps, wheel_loads);
  }
  controller_->setWheelLoad(loaded_.inertial);
  controlTick(control_period_steps_ * params_.physics.step_s);  // readouts and torque for t = 0
}

void SgvSimulator::placeAt(const Pose2D& pose) {
  buildVehicle(pose, {});
  command_ = {};
  command_time_s_ = -1e9;
  reference_ = {};
  reference_rate_ = {};
  motor_torque_ = applied_torque_ = {};
  controller_->reset();
}

void SgvSimulator::setLoads(const std::vector<BoxLoad>& loads) {
  const LoadedVehicle loaded = composeLoads(vehicle_, loads);  // throws before anything changes
  const Pose2D pose = basePose();
  const BodyVelocity velocity = baseVelocity();
  loads_ = loads;
  loaded_ = loaded;
  buildVehicle(pose, velocity);
  // The controller starts from the unloaded vehicle's parameters: it does not know the new load
  // (only the drive's traction control sees the wheels' static loads).
  controller_->reset();
  controller_->setWheelLoad(loaded_.inertial);
}

void SgvSimulator::setSection(const std::string& section) {
  section_ = section;
  std::vector<bool> present(obstacles_.size());
  for (std::size_t i = 0; i < obstacles_.size(); ++i) {
    present[i] = obstacles_[i].presentOn(section);
    if (present[i]) dGeomEnable(ode_->obstacle_geoms[i]);
    else dGeomDisable(ode_->obstacle_geoms[i]);
  }
  // The lidar's octree walks the whole map: rebuild it only when the obstacles present change.
  if (lidar_ && present != present_obstacles_) lidar_->setSection(section);
  present_obstacles_ = present;
}

bool SgvSimulator::commandVelocity(const BodyVelocity& command) {
  // (also false for NaN)
  if (!(std::abs(command.v_mps) <= params_.control.max_speed_mps) ||
      !(std::abs(command.omega_rps) <= params_.control.max_turn_rate_rps)) {
    ++ignored_commands_;
    return false;
  }
  if (open_loop_) {  // bumpless transfer from open loop: start the reference where the vehicle is
    reference_ = bodyVelocity(wheels_.velocity_rps, vehicle_.drive);
    controller_->reset();
    open_loop_ = false;
  }
  command_ = command;
  command_time_s_ = time_s_;
  peaks_.command_v_mps = std::max(peaks_.command_v_mps, std::abs(command.v_mps));
  peaks_.command_omega_rps = std::max(peaks_.command_omega_rps, std::abs(command.omega_rps));
  return true;
}

void SgvSimulator::commandTorques(const WheelPair& torque_nm) {
  if (!std::isfinite(torque_nm.right) || !std::isfinite(torque_nm.left)) {
    ++ignored_commands_;
    return;
  }
  open_loop_ = true;
  open_loop_torque_ = torque_nm;
  motor_torque_ = torque_nm;
}

void SgvSimulator::updateReference(double dt) {
  // Commands older than the timeout bring the vehicle to a controlled stop.
  const bool fresh = time_s_ - command_time_s_ <= params_.control.command_timeout_s;
  const BodyVelocity target = fresh ? command_ : BodyVelocity{};
  const auto approach = [dt](double from, double to, double rate) {
    return from + std::clamp(to - from, -rate * dt, rate * dt);
  };
  const BodyVelocity next{approach(reference_.v_mps, target.v_mps, params_.control.accel_limit_mps2),
                          approach(reference_.omega_rps, target.omega_rps, params_.control.angular_accel_limit_rps2)};
  reference_rate_ = {(next.v_mps - reference_.v_mps) / dt, (next.omega_rps - reference_.omega_rps) / dt};
  reference_ = next;
}

void SgvSimulator::readSensors(double dt) {
  Ode& o = *ode_;
  const NoiseFractions f = noiseFractions(params_.sensors.noise);
  std::normal_distribution<double> unit(0.0, 1.0);
  const double sv = f.velocity * params_.sensors.reference_wheel_speed_std_rps;
  const double st = f.torque * params_.sensors.reference_torque_std_nm;
  double* angle[2] = {&true_wheel_angle_.right, &true_wheel_angle_.left};
  double* pos[2] = {&wheels_.position_rad.right, &wheels_.position_rad.left};
  double* speed[2] = {&wheels_.velocity_rps.right, &wheels_.velocity_rps.left};
  double* effort[2] = {&wheels_.effort_nm.right, &wheels_.effort_nm.left};
  const double applied[2] = {applied_torque_.right, applied_torque_.left};
  for (int k = 0; k < 2; ++k) {
    const double rate = dJointGetHingeAngleRate(o.hinge[k]);
    *speed[k] = rate + (sv > 0 ? sv * unit(rng_) : 0.0);
    *effort[k] = applied[k] + (st > 0 ? st * unit(rng_) : 0.0);
    const int ticks = params_.sensors.encoder_ticks_per_rev;
    *pos[k] = ticks > 0 ? std::floor(*angle[k] / (2 * M_PI) * ticks) * (2 * M_PI) / ticks : *angle[k];
  }
  // Odometry from the (noisy) encoder speeds, midpoint rule.
  const BodyVelocity u = bodyVelocity(wheels_.velocity_rps, vehicle_.drive);
  Pose2D& p = odometry_.pose;
  const double mid = p.yaw_rad + 0.5 * u.omega_rps * dt;
  p.x_m += u.v_mps * std::cos(mid) * dt;
  p.y_m += u.v_mps * std::sin(mid) * dt;
  p.yaw_rad = wrapAngle(p.yaw_rad + u.omega_rps * dt);
  odometry_.velocity = u;
  peaks_.odom_v_mps = std::max(peaks_.odom_v_mps, std::abs(u.v_mps));
  peaks_.odom_omega_rps = std::max(peaks_.odom_omega_rps, std::abs(u.omega_rps));
}

void SgvSimulator::controlTick(double dt) {
  readSensors(dt);
  updateReference(dt);
  if (open_loop_) {
    motor_torque_ = open_loop_torque_;
    return;
  }
  const BodyVelocity measured = bodyVelocity(wheels_.velocity_rps, vehicle_.drive);
  motor_torque_ = controller_->torque(measured, reference_, reference_rate_, dt);
}

void SgvSimulator::step() {
  Ode& o = *ode_;
  StageClock clock(profile_);
  const double h = params_.physics.step_s;
  // Energy breakdown: the state before the step (kinetic energy, each wheel's centre and spin).
  const bool itemise = breakdown_.itemised;
  const double kinetic_before_j = itemise ? kineticEnergyJ() : 0.0;
  std::array<std::array<double, 3>, 2> wheel_pos{}, wheel_spin{};
  for (int k = 0; k < 2 && itemise; ++k) {
    const dReal* c = dBodyGetPosition(o.wheel[k]);
    const dReal* w = dBodyGetAngularVel(o.wheel[k]);
    wheel_pos[k] = {c[0], c[1], c[2]};
    wheel_spin[k] = {w[0], w[1], w[2]};
  }

  // Motors: saturated torque on each hinge, minus drivetrain friction at that wheel.
  const double limit = sgv_.motor.torque_limit_nm;
  applied_torque_ = {std::clamp(motor_torque_.right, -limit, limit), std::clamp(motor_torque_.left, -limit, limit)};
  const ResistanceParams& res = sgv_.resistance;
  WheelPair phi;
  for (int k = 0; k < 2; ++k) {
    const double rate = dJointGetHingeAngleRate(o.hinge[k]);
    (k == 0 ? phi.right : phi.left) = rate;
    const double friction = drivetrainFrictionNm(rate, res.coulomb_nm, res.viscous_nm_s_per_rad, res.wheel_speed_smoothing_rps);
    dJointAddHingeTorque(o.hinge[k], (k == 0 ? applied_torque_.right : applied_torque_.left) - friction);
    if (itemise) (k == 0 ? breakdown_.drivetrain_j.right : breakdown_.drivetrain_j.left) += friction * rate * h;
  }
  // Caster drag: C_rr,c N against each caster's contact-point velocity (last step's N).
  for (std::size_t c = 0; c < o.caster_geoms.size(); ++c) {
    const PlanarPoint& at = vehicle_.casters[c];
    const double rel[3] = {at.x_m - o.com_in_vehicle[0], at.y_m - o.com_in_vehicle[1], -o.com_in_vehicle[2]};
    dVector3 pos, vel;
    dBodyGetRelPointPos(o.chassis, rel[0], rel[1], rel[2], pos);
    dBodyGetRelPointVel(o.chassis, rel[0], rel[1], rel[2], vel);
    const double eps = res.caster_speed_smoothing_mps;
    const double scale = -res.caster_rolling_coeff * o.caster_normal_n[c] / std::sqrt(vel[0] * vel[0] + vel[1] * vel[1] + eps * eps);
    dBodyAddForceAtPos(o.chassis, scale * vel[0], scale * vel[1], 0.0, pos[0], pos[1], pos[2]);
    if (itemise) breakdown_.caster_rolling_j -= scale * (vel[0] * vel[0] + vel[1] * vel[1]) * h;  // −F·v h
  }
  // Energy over this step (power from the held torque and this step's wheel speeds).
  last_power_w_ = power_model_.motorPowerW(applied_torque_, phi);
  energy_.add(last_power_w_, h);
  battery_.draw(last_power_w_.sum() * h);
  addMotorStep(power_model_, applied_torque_, phi, last_power_w_, h, breakdown_);

  clock.lap(StepProfile::kForces);

  o.touching = false;
  o.feedback_used = 0;
  if (indexed_broad_phase_ && static_cast<std::size_t>(dSpaceGetNumGeoms(o.vehicle_space)) < o.broad_phase.size())
    o.broad_phase.collide(o.vehicle_space, &o, &nearCallback);
  else  // (a bare floor) ODE iterates the world's geoms then, and cleans the vehicle space
    dSpaceCollide2(reinterpret_cast<dGeomID>(o.vehicle_space), reinterpret_cast<dGeomID>(o.world_space), &o, &nearCallback);
  clock.lap(StepProfile::kCollision);
  dRandSetSeed(ode_seed_);  // ODE's row shuffling uses its global generator: keep ours per simulator
  if (o.exact_solver)
    dWorldStep(o.world, h);
  else
    dWorldQuickStep(o.world, h);
  ode_seed_ = dRandGetSeed();
  clock.lap(StepProfile::kSolver);
  wheel_normal_n_ = {};
  std::fill(o.caster_normal_n.begin(), o.caster_normal_n.end(), 0.0);
  for (int i = 0; i < o.feedback_used; ++i) {
    const double fz = o.feedback[i].f1[2];
    const int owner = o.feedback_owner[i];
    if (owner == 0) wheel_normal_n_.right += fz;
    else if (owner == 1) wheel_normal_n_.left += fz;
    else o.caster_normal_n[static_cast<std::size_t>(owner - 2)] += fz;
    if (itemise && owner < 2) {
      // Rolling friction of the wheel's ground contact: the contact's torque about the contact
      // point, t1 − (p − c) × f1, times the wheel's mean angular velocity over the step.
      const dJointFeedback& fb = o.feedback[i];
      const std::array<double, 3>& p = o.feedback_pos[i];
      const std::array<double, 3>& c = wheel_pos[owner];
      const double arm[3] = {p[0] - c[0], p[1] - c[1], p[2] - c[2]};
      const double t_roll[3] = {fb.t1[0] - (arm[1] * fb.f1[2] - arm[2] * fb.f1[1]),
                                fb.t1[1] - (arm[2] * fb.f1[0] - arm[0] * fb.f1[2]),
                                fb.t1[2] - (arm[0] * fb.f1[1] - arm[1] * fb.f1[0])};
      const dReal* w = dBodyGetAngularVel(o.wheel[owner]);
      const double power_w = 0.5 * (t_roll[0] * (w[0] + wheel_spin[owner][0]) + t_roll[1] * (w[1] + wheel_spin[owner][1]) +
                                    t_roll[2] * (w[2] + wheel_spin[owner][2]));
      (owner == 0 ? breakdown_.wheel_rolling_j.right : breakdown_.wheel_rolling_j.left) -= power_w * h;
    }
  }
  if (itemise) breakdown_.kinetic_j += kineticEnergyJ() - kinetic_before_j;
  dJointGroupEmpty(o.contact_group);
  for (int k = 0; k < 2; ++k) (k == 0 ? true_wheel_angle_.right : true_wheel_angle_.left) += dJointGetHingeAngleRate(o.hinge[k]) * h;

  if (o.touching && !collisions_.in_contact) {
    ++collisions_.events;
    if (collisions_.first_time_s < 0) collisions_.first_time_s = time_s_;
    collisions_.last_time_s = time_s_;
    collisions_.last_with = o.touch_kind == Kind::kObstacle ? "an unexpected obstacle"
                            : o.touch_kind == Kind::kGround ? "the ground (the chassis tipped)"
                                                             : "a wall of the map";
    collisions_.last_x_m = o.touch_pos[0];
    collisions_.last_y_m = o.touch_pos[1];
  }
  collisions_.in_contact = o.touching;
  const BodyVelocity truth = baseVelocity();
  peaks_.v_mps = std::max(peaks_.v_mps, std::abs(truth.v_mps));
  peaks_.omega_rps = std::max(peaks_.omega_rps, std::abs(truth.omega_rps));
  ++steps_;
  time_s_ = steps_ * h;
  checkFinite();
  // The controller ticks at the end of its period: the readouts it takes are stamped now, and the
  // efforts they report are the torque held over the period just ended.
  clock.lap(StepProfile::kContacts);
  if (steps_ % static_cast<std::uint64_t>(control_period_steps_) == 0) controlTick(control_period_steps_ * h);
  clock.lap(StepProfile::kController);
  if (lidar_ && steps_ % static_cast<std::uint64_t>(lidar_period_steps_) == 0) {
    lidar_->scan(basePose(), time_s_, rng_, scan_);
    ++scan_sequence_;
    if (profile_) ++profile_->scans;
  }
  clock.lap(StepProfile::kLidar);
  if (profile_) ++profile_->steps;
}

void SgvSimulator::run(double duration_s) {
  const auto n = static_cast<std::uint64_t>(std::llround(duration_s / params_.physics.step_s));
  for (std::uint64_t i = 0; i < n; ++i) step();
}

void SgvSimulator::checkFinite() const {
  const Ode& o = *ode_;
  const auto check = [&](dBodyID body, const char* name) {
    const dReal* p = dBodyGetPosition(body);
    const dReal* v = dBodyGetLinearVel(body);
    const dReal* w = dBodyGetAngularVel(body);
    if (!finite3(p) || !finite3(v) || !finite3(w) || dCalcVectorLength3(v) > 100.0 || dCalcVectorLength3(w) > 1000.0)
      throw SimulationDiverged("simulation diverged at t = " + formatNumber(time_s_) + " s: body '" + name +
                               "' has a non-finite or runaway state (position " + formatNumber(p[0]) + ", " +
                               formatNumber(p[1]) + ", " + formatNumber(p[2]) + "; speed " +
                               formatNumber(dCalcVectorLength3(v)) + " m/s)");
  };
  check(o.chassis, "chassis");
  for (int k = 0; k < 2; ++k) check(o.wheel[k], kWheelName[k]);
}

Pose2D SgvSimulator::basePose() const {
  const Ode& o = *ode_;
  const dReal* r = dBodyGetRotation(o.chassis);
  dVector3 p;
  // P sits at (0, 0, r) in V; in the chassis frame that is (−c_x, −c_y, r − c_z).
  dBodyGetRelPointPos(o.chassis, -o.com_in_vehicle[0], -o.com_in_vehicle[1],
                      vehicle_.drive.wheel_radius_m - o.com_in_vehicle[2], p);
  return {p[0], p[1], std::atan2(r[4], r[0])};
}

BodyVelocity SgvSimulator::baseVelocity() const {
  const Ode& o = *ode_;
  const dReal* r = dBodyGetRotation(o.chassis);
  dVector3 vel;
  dBodyGetRelPointVel(o.chassis, -o.com_in_vehicle[0], -o.com_in_vehicle[1],
                      vehicle_.drive.wheel_radius_m - o.com_in_vehicle[2], vel);
  const double yaw = std::atan2(r[4], r[0]);
  return {vel[0] * std::cos(yaw) + vel[1] * std::sin(yaw), dBodyGetAngularVel(o.chassis)[2]};
}

GroundTruth SgvSimulator::groundTruth() const {
  GroundTruth g;
  g.pose = basePose();
  g.velocity = baseVelocity();
  g.wheel_speed_rps = {dJointGetHingeAngleRate(ode_->hinge[0]), dJointGetHingeAngleRate(ode_->hinge[1])};
  g.loaded = loaded_;
  const dReal* r = dBodyGetRotation(ode_->chassis);
  g.pitch_rad = std::asin(std::clamp(-r[8], -1.0, 1.0));
  g.roll_rad = std::atan2(r[9], r[10]);
  return g;
}

double SgvSimulator::kineticEnergyJ() const {
  const Ode& o = *ode_;
  double sum = 0.0;
  const dBodyID bodies[3] = {o.chassis, o.wheel[0], o.wheel[1]};
  for (int k = 0; k < 3; ++k) {
    const dBodyID body = bodies[k];
    const dMass& m = o.masses[static_cast<std::size_t>(k)];  // about the body's CoM, in its own frame
    const dReal* v = dBodyGetLinearVel(body);
    const dReal* w_world = dBodyGetAngularVel(body);
    dVector3 w;
    dBodyVectorFromWorld(body, w_world[0], w_world[1], w_world[2], w);
    double spin = 0.0;
    for (int i = 0; i < 3; ++i) spin += w[i] * (m.I[4 * i] * w[0] + m.I[4 * i + 1] * w[1] + m.I[4 * i + 2] * w[2]);
    sum += 0.5 * m.mass * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) + 0.5 * spin;
  }
  return sum;
}

EnergyBreakdown SgvSimulator::energyBreakdown() const {
  EnergyBreakdown b = breakdown_;
  b.electrical_j = energy_.perMotorJ();
  b.total_j = energy_.totalJ();
  b.residual_j = b.total_j - b.namedSumJ();
  return b;
}

PowerReadout SgvSimulator::power() const {
  PowerReadout p;
  p.power_w = last_power_w_;
  p.current_a = {power_model_.currentA(applied_torque_.right), power_model_.currentA(applied_torque_.left)};
  p.energy_j = energy_.perMotorJ();
  p.total_energy_j = energy_.totalJ();
  p.state_of_charge = battery_.stateOfCharge();
  p.depth_of_discharge = battery_.depthOfDischarge();
  return p;
}

}  // namespace edwa
