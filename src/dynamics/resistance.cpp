#include "energy_dwa_local_planner/dynamics/resistance.hpp"

#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/dynamics/support_loads.hpp"

namespace edwa {

void ResistanceParams::validate(const std::string& prefix) const {
  requirePositive(gravity_mps2, prefix + ".gravity_mps2");
  requireInRange(wheel_rolling_coeff, 0.0, 0.5, prefix + ".wheel_rolling_coeff");
  requireInRange(caster_rolling_coeff, 0.0, 0.5, prefix + ".caster_rolling_coeff");
  requireNonNegative(viscous_nm_s_per_rad, prefix + ".viscous_nm_s_per_rad");
  requireNonNegative(coulomb_nm, prefix + ".coulomb_nm");
  requirePositive(wheel_speed_smoothing_rps, prefix + ".wheel_speed_smoothing_rps");
  requirePositive(caster_speed_smoothing_mps, prefix + ".caster_speed_smoothing_mps");
}

Resistance Resistance::fromStaticLoads(const ResistanceParams& params, const VehicleSpec& vehicle,
                                       const InertialParams& loaded) {
  params.validate();
  const SupportLoads n = staticSupportLoads(vehicle, loaded.mass_kg, loaded.com_x_m,
                                            loaded.com_y_m, params.gravity_mps2);
  Resistance out;
  const double r = vehicle.drive.wheel_radius_m;
  out.rolling_torque_nm = {params.wheel_rolling_coeff * n.right_wheel_n * r,
                           params.wheel_rolling_coeff * n.left_wheel_n * r};
  out.viscous_nm_s_per_rad = params.viscous_nm_s_per_rad;
  out.coulomb_nm = params.coulomb_nm;
  out.wheel_eps_rps = params.wheel_speed_smoothing_rps;
  out.caster_eps_mps = params.caster_speed_smoothing_mps;
  for (std::size_t i = 0; i < vehicle.casters.size(); ++i)
    out.casters.push_back({vehicle.casters[i].x_m, vehicle.casters[i].y_m,
                           params.caster_rolling_coeff * n.caster_n[i]});
  return out;
}

}  // namespace edwa
