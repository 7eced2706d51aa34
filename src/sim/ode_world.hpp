// The simulator's ODE world, shared by its three translation units (private to src/sim): what each
// geom is (its user data), the indexed broad phase, SgvSimulator::Ode (every ODE handle and the
// contact bookkeeping of one step) and the near callback that makes the contacts
// (ode_contacts.cpp). sgv_vehicle.cpp builds the world and the vehicle; sgv_simulator.cpp steps
// them and reads the sensors.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <mutex>
#include <vector>

#include <ode/ode.h>

#include "energy_dwa_local_planner/sim/sgv_simulator.hpp"

namespace edwa {
namespace ode_world {

// What a geom is, stored as its user data.
enum class Kind : int { kGround, kWall, kObstacle, kWheelRight, kWheelLeft, kCaster, kBody };
inline Kind kinds[] = {Kind::kGround, Kind::kWall, Kind::kObstacle, Kind::kWheelRight, Kind::kWheelLeft, Kind::kCaster, Kind::kBody};
inline void tag(dGeomID g, Kind k) { dGeomSetData(g, &kinds[static_cast<int>(k)]); }
inline Kind kindOf(dGeomID g) { return *static_cast<Kind*>(dGeomGetData(g)); }
inline bool isVehicle(Kind k) { return k == Kind::kWheelRight || k == Kind::kWheelLeft || k == Kind::kCaster || k == Kind::kBody; }

inline void initOdeOnce() {
  static std::once_flag once;
  std::call_once(once, [] { dInitODE2(0); });
}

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

inline constexpr int kMaxContactsPerPair = 8;
inline constexpr int kFeedbackPool = 32;
inline constexpr const char* kWheelName[2] = {"wheel_right", "wheel_left"};

// Makes the contact joints of one pair (or recurses into two spaces); `data` is the SgvSimulator::Ode.
void nearCallback(void* data, dGeomID a, dGeomID b);

// Yaw rotation matrix for ODE.
inline void yawMatrix(double yaw, dMatrix3 r) { dRFromAxisAndAngle(r, 0, 0, 1, yaw); }

inline bool finite3(const dReal* v) { return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]); }

}  // namespace ode_world

struct SgvSimulator::Ode {
  dWorldID world = nullptr;
  dSpaceID world_space = nullptr;
  dSpaceID vehicle_space = nullptr;
  dJointGroupID contact_group = nullptr;
  std::vector<dGeomID> obstacle_geoms;  // parallel to obstacles_
  ode_world::WorldBroadPhase broad_phase;           // over world_space, built once it is complete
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
  ode_world::Kind touch_kind = ode_world::Kind::kWall;
  double touch_pos[2] = {0.0, 0.0};
  std::array<dJointFeedback, ode_world::kFeedbackPool> feedback{};
  std::array<int, ode_world::kFeedbackPool> feedback_owner{};  // 0, 1: wheels; 2 + i: caster i
  std::array<std::array<double, 3>, ode_world::kFeedbackPool> feedback_pos{};  // the contact point (energy breakdown)
  int feedback_used = 0;
};

}  // namespace edwa
