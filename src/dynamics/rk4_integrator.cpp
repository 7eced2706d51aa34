#include "energy_dwa_local_planner/dynamics/rk4_integrator.hpp"

#include "energy_dwa_local_planner/dynamics/kinematics.hpp"

namespace edwa {
namespace {

struct StateRate {
  double x, y, theta, v, omega;
};

StateRate rate(const KineticModel& model, const VehicleState& s, const WheelPair& torque) {
  const BodyVelocity u = s.velocity();
  const PoseRate pose = poseRate(s.theta_rad, u);                  // Appendix A eq. 1
  const BodyAcceleration acc = model.forward(u, torque);             // eq. 6
  return {pose.x_dot_mps, pose.y_dot_mps, pose.theta_dot_rps, acc.v_dot_mps2, acc.omega_dot_rps2};
}

VehicleState advance(const VehicleState& s, const StateRate& k, double h) {
  return {s.x_m + h * k.x, s.y_m + h * k.y, s.theta_rad + h * k.theta, s.v_mps + h * k.v,
          s.omega_rps + h * k.omega};
}

}  // namespace

VehicleState rk4Step(const KineticModel& model, const VehicleState& state,
                     const WheelPair& motor_torque_nm, double dt_s) {
  const StateRate k1 = rate(model, state, motor_torque_nm);
  const StateRate k2 = rate(model, advance(state, k1, 0.5 * dt_s), motor_torque_nm);
  const StateRate k3 = rate(model, advance(state, k2, 0.5 * dt_s), motor_torque_nm);
  const StateRate k4 = rate(model, advance(state, k3, dt_s), motor_torque_nm);
  const double w = dt_s / 6.0;
  return {state.x_m + w * (k1.x + 2 * k2.x + 2 * k3.x + k4.x),
          state.y_m + w * (k1.y + 2 * k2.y + 2 * k3.y + k4.y),
          state.theta_rad + w * (k1.theta + 2 * k2.theta + 2 * k3.theta + k4.theta),
          state.v_mps + w * (k1.v + 2 * k2.v + 2 * k3.v + k4.v),
          state.omega_rps + w * (k1.omega + 2 * k2.omega + 2 * k3.omega + k4.omega)};
}

}  // namespace edwa
