// Building the simulator's ODE world (ground, the map's occupied rectangles as boxes, the
// unexpected obstacles) and its vehicle (chassis with its load set, wheels on hinges, casters).
#include "energy_dwa_local_planner/sim/sgv_simulator.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include <ode/ode.h>

#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/dynamics/kinematics.hpp"
#include "energy_dwa_local_planner/dynamics/resistance.hpp"
#include "energy_dwa_local_planner/dynamics/support_loads.hpp"
#include "ode_world.hpp"

namespace edwa {

using namespace ode_world;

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

}  // namespace edwa
