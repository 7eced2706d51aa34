#include "energy_dwa_local_planner/sim/sgv_simulator.hpp"

#include "energy_dwa_local_planner/dynamics/support_loads.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <mutex>

#include <ode/ode.h>

#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/dynamics/kinematics.hpp"
#include "energy_dwa_local_planner/dynamics/resistance.hpp"

namespace edwa {
namespace {

// What a geom is, stored as its user data.
enum class Kind : int { kGround, kWall, kObstacle, kWheelRight, kWheelLeft, kCaster, kBody };
Kind kinds[] = {Kind::kGround, Kind::kWall, Kind::kObstacle, Kind::kWheelRight, Kind::kWheelLeft, Kind::kCaster, Kind::kBody};
void tag(dGeomID g, Kind k) { dGeomSetData(g, &kinds[static_cast<int>(k)]); }
Kind kindOf(dGeomID g) { return *static_cast<Kind*>(dGeomGetData(g)); }
bool isVehicle(Kind k) { return k == Kind::kWheelRight || k == Kind::kWheelLeft || k == Kind::kCaster || k == Kind::kBody; }

void initOdeOnce() {
  static std::once_flag once;
  std::call_once(once, [] { dInitODE2(0); });
}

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

// The broad phase of dSpaceCollide2(vehicle_space, world_space), done with an index. ODE 0.16's
// dxHashSpace::collide2 does not use its hash: it tests every geom of the world (each merged
// rectangle of map cells) against each vehicle geom, a cost that grows with the map (a fifth of
// the collision stage on the warehouse, sim_bench). This grid over the world's static AABBs
// finds the few that can overlap and calls the near callback
// for exactly the pairs ODE would, in ODE's order (vehicle geoms in their space's list order,
// world geoms in theirs) and after the same tests (enabled, body, category and collide bits,
// AABB overlap), so the contacts, their order and everything after them are unchanged.
// Only for the case ODE handles that way: fewer vehicle geoms than world geoms.
class WorldBroadPhase {
 public:
  static constexpr double kCellM = 1.0;

  // Indexes `world` (static from here on: its geoms never move or change list order).
  void build(dSpaceID world) {
    dSpaceClean(world);  // what the first collide2 would do: the AABBs computed, dirty flags cleared
    const int n = dSpaceGetNumGeoms(world);
    geoms_.clear();
    aabb_.clear();
    unbounded_.clear();
    double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
    for (int i = 0; i < n; ++i) {
      const dGeomID g = dSpaceGetGeom(world, i);
      std::array<dReal, 6> b;
      dGeomGetAABB(g, b.data());
      geoms_.push_back(g);
      aabb_.push_back(b);
      if (!bounded(b)) continue;
      lo[0] = std::min(lo[0], b[0]), hi[0] = std::max(hi[0], b[1]);
      lo[1] = std::min(lo[1], b[2]), hi[1] = std::max(hi[1], b[3]);
    }
    x0_ = lo[0], y0_ = lo[1];
    nx_ = hi[0] >= lo[0] ? static_cast<int>(std::floor((hi[0] - lo[0]) / kCellM)) + 1 : 1;
    ny_ = hi[1] >= lo[1] ? static_cast<int>(std::floor((hi[1] - lo[1]) / kCellM)) + 1 : 1;
    cells_.assign(static_cast<std::size_t>(nx_) * ny_, {});
    for (int i = 0; i < n; ++i) {
      const std::array<dReal, 6>& b = aabb_[static_cast<std::size_t>(i)];
      if (!bounded(b)) {
        unbounded_.push_back(i);
        continue;
      }
      for (int cy = cellY(b[2]); cy <= cellY(b[3]); ++cy)
        for (int cx = cellX(b[0]); cx <= cellX(b[1]); ++cx) cells_[static_cast<std::size_t>(cy) * nx_ + cx].push_back(i);
    }
    seen_.assign(static_cast<std::size_t>(n), 0);
    stamp_ = 0;
    candidates_.clear();
    candidates_.reserve(static_cast<std::size_t>(n));
  }

  std::size_t size() const { return geoms_.size(); }

  // dSpaceCollide2(vehicle, world) for a vehicle space with fewer geoms than the world's.
  void collide(dSpaceID vehicle, void* data, dNearCallback* callback) {
    const int n = dSpaceGetNumGeoms(vehicle);
    for (int k = 0; k < n; ++k) {
      const dGeomID v = dSpaceGetGeom(vehicle, k);
      dReal b[6];
      dGeomGetAABB(v, b);  // recomputed, as collide2 does
      if (++stamp_ == 0) std::fill(seen_.begin(), seen_.end(), 0), stamp_ = 1;
      candidates_.clear();
      for (const int i : unbounded_) candidates_.push_back(i);
      const int x1 = cellX(b[1]), y1 = cellY(b[3]);
      for (int cy = cellY(b[2]); cy <= y1; ++cy)
        for (int cx = cellX(b[0]); cx <= x1; ++cx)
          for (const int i : cells_[static_cast<std::size_t>(cy) * nx_ + cx])
            if (seen_[static_cast<std::size_t>(i)] != stamp_) {
              seen_[static_cast<std::size_t>(i)] = stamp_;
              candidates_.push_back(i);
            }
      std::sort(candidates_.begin(), candidates_.end());  // the world space's list order
      const dBodyID vb = dGeomGetBody(v);
      const unsigned long v_category = dGeomGetCategoryBits(v), v_collide = dGeomGetCollideBits(v);
      for (const int i : candidates_) {
        const dGeomID w = geoms_[static_cast<std::size_t>(i)];
        if (!dGeomIsEnabled(w)) continue;
        const dBodyID wb = dGeomGetBody(w);
        if (wb == vb && wb) continue;
        if (((dGeomGetCategoryBits(w) & v_collide) || (v_category & dGeomGetCollideBits(w))) == 0) continue;
        const dReal* a = aabb_[static_cast<std::size_t>(i)].data();  // collideAABBs(world, vehicle)
        if (a[0] > b[1] || a[1] < b[0] || a[2] > b[3] || a[3] < b[2] || a[4] > b[5] || a[5] < b[4]) continue;
        callback(data, v, w);  // as dSpaceCollide2's swap_callback passes them
      }
    }
  }

 private:
  static bool bounded(const std::array<dReal, 6>& b) {
    return std::isfinite(b[0]) && std::isfinite(b[1]) && std::isfinite(b[2]) && std::isfinite(b[3]);
  }
  int cellX(double x) const { return std::clamp(static_cast<int>(std::floor((x - x0_) / kCellM)), 0, nx_ - 1); }
  int cellY(double y) const { return std::clamp(static_cast<int>(std::floor((y - y0_) / kCellM)), 0, ny_ - 1); }

  std::vector<dGeomID> geoms_;  // the world space's list order
  std::vector<std::array<dReal, 6>> aabb_;
  std::vector<int> unbounded_;  // infinite AABBs (the ground plane): candidates everywhere
  double x0_ = 0.0, y0_ = 0.0;
  int nx_ = 1, ny_ = 1;
  std::vector<std::vector<int>> cells_;  // ascending geom indices per cell
  std::vector<std::uint32_t> seen_;
  std::uint32_t stamp_ = 0;
  std::vector<int> candidates_;
};

constexpr int kMaxContactsPerPair = 8;
constexpr int kFeedbackPool = 32;
constexpr const char* kWheelName[2] = {"wheel_right", "wheel_left"};

}  // namespace

const char* StepProfile::name(int stage) {
  static const char* const names[kStages] = {"forces", "collision", "solver", "contacts", "controller", "lidar"};
  return stage >= 0 && stage < kStages ? names[stage] : "?";
}

double StepProfile::totalS() const {
  double sum = 0.0;
  for (const double s : seconds) sum += s;
  return sum;
}

struct SgvSimulator::Ode {
  dWorldID world = nullptr;
  dSpaceID world_space = nullptr;
  dSpaceID vehicle_space = nullptr;
  dJointGroupID contact_group = nullptr;
  std::vector<dGeomID> obstacle_geoms;  // parallel to obstacles_
  WorldBroadPhase broad_phase;           // over world_space, built once it is complete
  // Vehicle (rebuilt when the load set changes).
  dBodyID chassis = nullptr;
  std::array<double, 3> com_in_vehicle{};  // chassis CoM in the vehicle frame V (ground under P)
  std::array<dBodyID, 2> wheel{};          // right, left
  std::array<dJointID, 2> hinge{};
  std::vector<dGeomID> caster_geoms;        // spheres fixed to the chassis
  std::vector<double> caster_normal_n;       // from the last step's contacts
  std::vector<dGeomID> vehicle_geoms;
  // Contact bookkeeping of one step.
  double erp = 0.2, cfm = 1e-5;
  bool exact_solver = true;  // physics.solver == "step": dWorldStep, else dWorldQuickStep
  std::array<dMass, 3> masses{};  // chassis, right and left wheel (kineticEnergyJ), set with the bodies
  double wheel_rho = 0.0;
  const PhysicsParams* physics = nullptr;
  bool touching = false;
  Kind touch_kind = Kind::kWall;
  double touch_pos[2] = {0.0, 0.0};
  std::array<dJointFeedback, kFeedbackPool> feedback{};
  std::array<int, kFeedbackPool> feedback_owner{};  // 0, 1: wheels; 2 + i: caster i
  std::array<std::array<double, 3>, kFeedbackPool> feedback_pos{};  // the contact point (energy breakdown)
  int feedback_used = 0;
};

namespace {

void nearCallback(void* data, dGeomID a, dGeomID b) {
  if (dGeomIsSpace(a) || dGeomIsSpace(b)) {
    dSpaceCollide2(a, b, data, &nearCallback);
    return;
  }
  auto* ode = static_cast<SgvSimulator::Ode*>(data);
  if (!isVehicle(kindOf(a))) std::swap(a, b);  // vehicle geom first
  const Kind ka = kindOf(a), kb = kindOf(b);
  if (!isVehicle(ka) || isVehicle(kb) || !dGeomIsEnabled(b)) return;  // absent obstacles are disabled
  // Wheels and casters are supports: they meet the ground only. The vehicle's outline against walls
  // and obstacles is its body box (and the loads), the footprint the planners and the floor know; a
  // wheel's contact sphere reaches r past its axle and would make the SGV 2 (b + r) wide.
  if (ka != Kind::kBody && kb != Kind::kGround) return;
  dContact contact[kMaxContactsPerPair];
  const int n = dCollide(a, b, kMaxContactsPerPair, &contact[0].geom, sizeof(dContact));
  if (n == 0) return;
  const PhysicsParams& p = *ode->physics;
  const bool support = kb == Kind::kGround && ka != Kind::kBody;
  if (!support) {
    ode->touching = true;
    ode->touch_kind = kb;
    ode->touch_pos[0] = contact[0].geom.pos[0];
    ode->touch_pos[1] = contact[0].geom.pos[1];
  }
  for (int i = 0; i < n; ++i) {
    dSurfaceParameters& s = contact[i].surface;
    s.mode = dContactSoftERP | dContactSoftCFM | dContactApprox1;
    s.soft_erp = ode->erp;
    s.soft_cfm = ode->cfm;
    if (support && ka == Kind::kCaster) {
      // A ball caster rolls freely in every direction: a frictionless support here; its rolling
      // drag, C_rr,c N against its direction of travel, is applied as a force in step().
      s.mu = 0.0;
    } else if (support) {
      // Driven wheel: friction, and ODE's rolling friction about the axle bounded by ρN
      // (Approx1). t1 = axle: ODE bounds each tangent axis separately, so arbitrary tangent axes
      // would let the resistance reach √2 ρN; rolling about the other tangent axis is the hinge's.
      s.mode |= dContactRolling | dContactAxisDep | dContactFDir1;
      s.mu = s.mu2 = p.wheel_friction_mu;
      const dReal* r = dBodyGetRotation(ode->chassis);
      contact[i].fdir1[0] = r[1];
      contact[i].fdir1[1] = r[5];
      contact[i].fdir1[2] = r[9];
      s.rho = ode->wheel_rho;
      s.rho2 = 0.0;
      s.rhoN = 0.0;  // no spinning friction
    } else {
      s.mu = p.obstacle_friction_mu;
    }
    dJointID j = dJointCreateContact(ode->world, ode->contact_group, &contact[i]);
    dJointAttach(j, dGeomGetBody(a), dGeomGetBody(b));
    if (support && ode->feedback_used < kFeedbackPool) {
      int owner = ka == Kind::kWheelRight ? 0 : 1;
      if (ka == Kind::kCaster)
        for (std::size_t c = 0; c < ode->caster_geoms.size(); ++c)
          if (ode->caster_geoms[c] == a) owner = 2 + static_cast<int>(c);
      dJointSetFeedback(j, &ode->feedback[ode->feedback_used]);
      ode->feedback_pos[ode->feedback_used] = {contact[i].geom.pos[0], contact[i].geom.pos[1], contact[i].geom.pos[2]};
      ode->feedback_owner[ode->feedback_used++] = owner;
    }
  }
}

// Yaw rotation matrix for ODE.
void yawMatrix(double yaw, dMatrix3 r) { dRFromAxisAndAngle(r, 0, 0, 1, yaw); }

bool finite3(const dReal* v) { return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]); }

}  // namespace

SgvSimulator::SgvSimulator(const SgvConfig& sgv, const SimParams& params, const VehicleSpec& vehicle,
                           std::shared_ptr<const OccupancyMap> map, std::vector<Obstacle> obstacles)
    : sgv_(sgv), params_(params), vehicle_(vehicle), map_(std::move(map)), obstacles_(std::move(obstacles)),
      ode_(std::make_unique<Ode>()), power_model_(sgv.power_model, sgv.motor), battery_(sgv.battery),
      rng_(params.seed), ode_seed_(static_cast<unsigned long>(params.seed)) {
  params_.physics.validate();
  params_.control.validate();
  params_.sensors.validate();
  vehicle_.validate();
  if (2 * params_.physics.wheel_mass_kg >= 0.5 * vehicle_.own.mass_kg)
    throw InvalidInput("physics.wheel_mass_kg", formatNumber(params_.physics.wheel_mass_kg),
                       "wheels lighter than a quarter of the vehicle (" + formatNumber(vehicle_.own.mass_kg) + " kg)");
  control_period_steps_ = std::max(1, static_cast<int>(std::lround(1.0 / (params_.control.rate_hz * params_.physics.step_s))));
  loaded_ = composeLoads(vehicle_, loads_);

  initOdeOnce();
  Ode& o = *ode_;
  o.physics = &params_.physics;
  o.exact_solver = params_.physics.solver == "step";
  const double h = params_.physics.step_s, k = params_.physics.contact_stiffness_n_per_m,
               c = params_.physics.contact_damping_n_s_per_m;
  o.erp = h * k / (h * k + c);  // spring-damper contact expressed as ODE's ERP/CFM
  o.cfm = 1.0 / (h * k + c);
  o.wheel_rho = sgv_.resistance.wheel_rolling_coeff * vehicle_.drive.wheel_radius_m;  // torque = C_rr N r
  o.world = dWorldCreate();
  dWorldSetGravity(o.world, 0, 0, -sgv_.resistance.gravity_mps2);
  dWorldSetQuickStepNumIterations(o.world, params_.physics.solver_iterations);
  dWorldSetContactSurfaceLayer(o.world, 1e-4);
  dWorldSetContactMaxCorrectingVel(o.world, 0.5);
  o.world_space = dHashSpaceCreate(nullptr);
  dHashSpaceSetLevels(o.world_space, -3, 6);
  o.vehicle_space = dSimpleSpaceCreate(nullptr);
  o.contact_group = dJointGroupCreate(0);
  tag(dCreatePlane(o.world_space, 0, 0, 1, 0), Kind::kGround);
  if (map_) {
    const double res = map_->resolution();
    for (const OccupancyMap::CellRect& r : map_->occupiedRectangles()) {
      dGeomID g = dCreateBox(o.world_space, (r.i1 - r.i0 + 1) * res, (r.j1 - r.j0 + 1) * res, params_.physics.wall_height_m);
      dGeomSetPosition(g, map_->originX() + 0.5 * (r.i0 + r.i1 + 1) * res, map_->originY() + 0.5 * (r.j0 + r.j1 + 1) * res,
                       0.5 * params_.physics.wall_height_m);
      tag(g, Kind::kWall);
    }
  }
  for (const Obstacle& ob : obstacles_) {
    dGeomID g = ob.shape == Obstacle::Shape::kBox ? dCreateBox(o.world_space, ob.length_m, ob.width_m, ob.height_m)
                                                   : dCreateCylinder(o.world_space, ob.radius_m, ob.height_m);
    dGeomSetPosition(g, ob.x_m, ob.y_m, 0.5 * ob.height_m);
    dMatrix3 r;
    yawMatrix(ob.yaw_rad, r);
    dGeomSetRotation(g, r);
    tag(g, Kind::kObstacle);
    o.obstacle_geoms.push_back(g);
  }
  o.broad_phase.build(o.world_space);
  if (params_.lidar.enabled) {
    lidar_ = std::make_unique<Lidar>(params_.lidar, map_.get(), obstacles_);  // built for section ""
    for (const Obstacle& ob : obstacles_) present_obstacles_.push_back(ob.presentOn(""));
    lidar_period_steps_ = std::max(1, static_cast<int>(std::lround(1.0 / (params_.lidar.rate_hz * params_.physics.step_s))));
  }
  setSection("");
  restart(Pose2D{});  // unchecked: hosts reset() to their start pose next
}

SgvSimulator::~SgvSimulator() {
  destroyVehicle();
  Ode& o = *ode_;
  if (o.contact_group) dJointGroupDestroy(o.contact_group);
  if (o.vehicle_space) dSpaceDestroy(o.vehicle_space);
  if (o.world_space) dSpaceDestroy(o.world_space);  // destroys the static geoms it holds
  if (o.world) dWorldDestroy(o.world);
}

void SgvSimulator::destroyVehicle() {
  Ode& o = *ode_;
  for (dGeomID g : o.vehicle_geoms) dGeomDestroy(g);
  o.vehicle_geoms.clear();
  for (dJointID j : o.hinge)
    if (j) dJointDestroy(j);
  o.hinge = {};
  o.caster_geoms.clear();  // destroyed with vehicle_geoms
  for (dBodyID& b : o.wheel)
    if (b) dBodyDestroy(b), b = nullptr;
  if (o.chassis) dBodyDestroy(o.chassis), o.chassis = nullptr;
}

void SgvSimulator::buildVehicle(const Pose2D& pose, const BodyVelocity& velocity) {
  destroyVehicle();
  Ode& o = *ode_;
  const PhysicsParams& ph = params_.physics;
  const VehicleSpec& v = vehicle_;
  const double r = v.drive.wheel_radius_m, b = v.drive.half_track_m, rc = ph.caster_radius_m;
  // Vehicle frame V: origin on the ground under P, x forward, z up. Part positions in V:
  struct Part { double m, x, y, z, izz; };
  std::vector<Part> parts;
  const double wheel_izz = ph.wheel_mass_kg * (3 * r * r + ph.wheel_width_m * ph.wheel_width_m) / 12.0;
  parts.push_back({ph.wheel_mass_kg, 0.0, -b, r, wheel_izz});
  parts.push_back({ph.wheel_mass_kg, 0.0, b, r, wheel_izz});
  // The SGV's own mass without its wheels, placed so that with them it has Table 4's
  // CoM_i and I_z (the 2-D model's parameters).
  double m_rest = v.own.mass_kg, mx = v.own.mass_kg * v.own.com_x_m, my = v.own.mass_kg * v.own.com_y_m,
         mz = v.own.mass_kg * v.com_height_m;
  for (const Part& p : parts) m_rest -= p.m, mx -= p.m * p.x, my -= p.m * p.y, mz -= p.m * p.z;
  const double rx = mx / m_rest, ry = my / m_rest, rz = mz / m_rest;
  double izz_rest = v.own.inertia_com_kgm2 - m_rest * (std::pow(rx - v.own.com_x_m, 2) + std::pow(ry - v.own.com_y_m, 2));
  for (const Part& p : parts) izz_rest -= p.izz + p.m * (std::pow(p.x - v.own.com_x_m, 2) + std::pow(p.y - v.own.com_y_m, 2));
  if (izz_rest <= 0.0)
    throw InvalidInput("vehicle.inertia_z_kgm2", formatNumber(v.own.inertia_com_kgm2),
                       "more than the wheels' share of the yaw inertia");
  // Roll and pitch: a box of the body's proportions scaled to that yaw inertia.
  const double L = v.body_length_m, W = v.body_width_m, H = v.body_height_m;
  const double scale = izz_rest / (m_rest * (L * L + W * W) / 12.0);
  dMass mass, piece;
  dMassSetParameters(&mass, m_rest, 0, 0, 0, scale * m_rest * (W * W + H * H) / 12.0,
                     scale * m_rest * (L * L + H * H) / 12.0, izz_rest, 0, 0, 0);
  dMassTranslate(&mass, rx, ry, rz);
  for (const BoxLoad& load : loads_) {
    dMassSetBoxTotal(&piece, load.mass_kg, load.length_m, load.width_m, load.height_m);
    dMassTranslate(&piece, load.x_m, load.y_m, v.deck_height_m + load.z_m);
    dMassAdd(&mass, &piece);
  }
  o.com_in_vehicle = {mass.c[0], mass.c[1], mass.c[2]};
  dMassTranslate(&mass, -mass.c[0], -mass.c[1], -mass.c[2]);

  const double cy = std::cos(pose.yaw_rad), sy = std::sin(pose.yaw_rad);
  const auto world = [&](double x, double y, double z, dReal out[3]) {
    out[0] = pose.x_m + cy * x - sy * y;
    out[1] = pose.y_m + sy * x + cy * y;
    out[2] = z;
  };
  // Velocity of a point of V at (x, y) for body velocity (v, ω) of P.
  const auto pointVel = [&](double x, double y, dReal out[3]) {
    const double vx = velocity.v_mps - velocity.omega_rps * y, vy = velocity.omega_rps * x;
    out[0] = cy * vx - sy * vy;
    out[1] = sy * vx + cy * vy;
    out[2] = 0.0;
  };
  dMatrix3 yaw;
  yawMatrix(pose.yaw_rad, yaw);
  dReal at[3], vel[3];

  o.chassis = dBodyCreate(o.world);
  dBodySetMass(o.chassis, &mass);
  world(o.com_in_vehicle[0], o.com_in_vehicle[1], o.com_in_vehicle[2], at);
  dBodySetPosition(o.chassis, at[0], at[1], at[2]);
  dBodySetRotation(o.chassis, yaw);
  pointVel(o.com_in_vehicle[0], o.com_in_vehicle[1], vel);
  dBodySetLinearVel(o.chassis, vel[0], vel[1], 0);
  dBodySetAngularVel(o.chassis, 0, 0, velocity.omega_rps);
  const auto attach = [&](dGeomID g, double x, double y, double z) {
    dGeomSetBody(g, o.chassis);
    dGeomSetOffsetPosition(g, x - o.com_in_vehicle[0], y - o.com_in_vehicle[1], z - o.com_in_vehicle[2]);
    tag(g, Kind::kBody);
    o.vehicle_geoms.push_back(g);
  };
  attach(dCreateBox(o.vehicle_space, L, W, H), 0.0, 0.0, v.deck_height_m - 0.5 * H);
  for (const BoxLoad& load : loads_)
    attach(dCreateBox(o.vehicle_space, load.length_m, load.width_m, load.height_m), load.x_m, load.y_m,
           v.deck_height_m + load.z_m);

  dMatrix3 tilt, wheel_rot;  // cylinder axis (local z) along the body's y
  dRFromAxisAndAngle(tilt, 1, 0, 0, M_PI / 2);
  dMultiply0_333(wheel_rot, yaw, tilt);
  const WheelPair phi = wheelSpeeds(velocity, v.drive);
  for (int k = 0; k < 2; ++k) {
    const double y = k == 0 ? -b : b;
    dBodyID w = dBodyCreate(o.world);
    dMassSetCylinderTotal(&piece, ph.wheel_mass_kg, 3, r, ph.wheel_width_m);
    dBodySetMass(w, &piece);
    world(0, y, r, at);
    dBodySetPosition(w, at[0], at[1], at[2]);
    dBodySetRotation(w, wheel_rot);
    pointVel(0, y, vel);
    dBodySetLinearVel(w, vel[0], vel[1], 0);
    const double spin = k == 0 ? phi.right : phi.left;  // about the body's +y axis
    dBodySetAngularVel(w, -sy * spin, cy * spin, velocity.omega_rps);
    // A sphere of the wheel's radius touches the floor at one point under the axle: one contact
    // (like every other support, so all have the same stiffness) and no scrub between two rims.
    dGeomID g = dCreateSphere(o.vehicle_space, r);
    dGeomSetBody(g, w);
    tag(g, k == 0 ? Kind::kWheelRight : Kind::kWheelLeft);
    o.vehicle_geoms.push_back(g);
    dJointID j = dJointCreateHinge(o.world, nullptr);
    dJointAttach(j, w, o.chassis);  // body 1 = wheel: positive hinge torque drives it forward
    dJointSetHingeAnchor(j, at[0], at[1], at[2]);
    dJointSetHingeAxis(j, -sy, cy, 0);
    o.wheel[k] = w;
    o.hinge[k] = j;
  }
  for (const PlanarPoint& c : v.casters) {
    dGeomID g = dCreateSphere(o.vehicle_space, rc);
    dGeomSetBody(g, o.chassis);
    dGeomSetOffsetPosition(g, c.x_m - o.com_in_vehicle[0], c.y_m - o.com_in_vehicle[1], rc - o.com_in_vehicle[2]);
    tag(g, Kind::kCaster);
    o.vehicle_geoms.push_back(g);
    o.caster_geoms.push_back(g);
  }
  o.caster_normal_n.assign(v.casters.size(), 0.0);
  dBodyGetMass(o.chassis, &o.masses[0]);  // as ODE keeps them: fixed until the vehicle is rebuilt
  for (int k = 0; k < 2; ++k) dBodyGetMass(o.wheel[k], &o.masses[static_cast<std::size_t>(k) + 1]);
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
