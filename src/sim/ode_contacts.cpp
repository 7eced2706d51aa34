// The contacts of one simulator step: ODE's near callback over the vehicle and world spaces
// (supports on the ground with the wheels' rolling friction, the body against walls and
// obstacles, contact feedback for the energy breakdown and the static wheel loads).
#include "ode_world.hpp"

namespace edwa {
namespace ode_world {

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

}  // namespace ode_world
}  // namespace edwa
