#include "energy_dwa_local_planner/dynamics/vehicle_spec.hpp"

#include <cmath>

#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/dynamics/physical_ranges.hpp"
#include "energy_dwa_local_planner/dynamics/support_loads.hpp"

namespace edwa {

void VehicleSpec::validate(const std::string& prefix) const {
  using namespace physical_range;
  // Field names as in config/sgv.yaml. The body first: the CoM and the inertia are bounded by it.
  const auto size = [&](double v, const char* field) {
    if (!(v > 0.0 && v <= kMaxSizeM))
      throw InvalidInput(prefix + field, formatNumber(v), "a finite value in (0, " + formatNumber(kMaxSizeM) + "] m");
  };
  size(body_length_m, ".body_length_m");
  size(body_width_m, ".body_width_m");
  size(body_height_m, ".body_height_m");
  size(deck_height_m, ".deck_height_m");
  requireInRange(own.mass_kg, kMinVehicleMassKg, kMaxVehicleMassKg, prefix + ".mass_kg");
  const double half_l = 0.5 * body_length_m, half_w = 0.5 * body_width_m;
  const auto within = [&](double v, double lo, double hi, const char* field, const char* why) {
    if (!(v >= lo && v <= hi))
      throw InvalidInput(prefix + field, formatNumber(v),
                         "a finite value in [" + formatNumber(lo) + ", " + formatNumber(hi) + "] m (" + why + ")");
  };
  within(own.com_x_m, -half_l, half_l, ".com_x_m", "inside the body: |com_x_m| <= body_length_m/2");
  within(own.com_y_m, -half_w, half_w, ".com_y_m", "inside the body: |com_y_m| <= body_width_m/2");
  within(com_height_m, 0.0, deck_height_m, ".com_height_m", "between the ground and the deck_height_m");
  // No mass inside the body's footprint can have more yaw inertia about its CoM than all of it
  // at the corners: m ((L/2)² + (W/2)²).
  const double most = own.mass_kg * (half_l * half_l + half_w * half_w);
  if (!(own.inertia_com_kgm2 > 0.0 && own.inertia_com_kgm2 <= most))
    throw InvalidInput(prefix + ".inertia_z_kgm2", formatNumber(own.inertia_com_kgm2),
                       "a finite value in (0, " + formatNumber(most) +
                           "] kg m^2 (at most mass_kg x ((body_length_m/2)^2 + (body_width_m/2)^2))");
  drive.validate(prefix);
  if (casters.empty())
    throw InvalidInput(prefix + ".casters", "[]", "at least one caster off the wheel axis");
  for (std::size_t i = 0; i < casters.size(); ++i) {
    const std::string c = prefix + ".casters[" + std::to_string(i) + "]";
    requireInRange(casters[i].x_m, -0.5 * body_length_m, 0.5 * body_length_m, c + ".x_m");
    requireInRange(casters[i].y_m, -0.5 * body_width_m, 0.5 * body_width_m, c + ".y_m");
  }
}

void VehicleSpec::validateLoaded(const InertialParams& loaded, const std::string& field) const {
  loaded.validate(field);
  // Lighter than the vehicle by more than an estimate's error: not this vehicle.
  if (loaded.mass_kg < 0.9 * own.mass_kg)
    throw InvalidInput(field + ".mass_kg", formatNumber(loaded.mass_kg) + " kg",
                       "at least 0.9 x the vehicle's own " + formatNumber(own.mass_kg) + " kg (" + name + ")");
  try {
    staticSupportLoads(*this, loaded.mass_kg, loaded.com_x_m, loaded.com_y_m, 9.81);  // the sign of each load only
  } catch (const InvalidInput& err) {
    throw InvalidInput(field + ".com", "(" + formatNumber(loaded.com_x_m) + ", " + formatNumber(loaded.com_y_m) + ") m",
                       "a point over the wheels and casters of " + name + " (it would tip)");
  }
}

}  // namespace edwa
