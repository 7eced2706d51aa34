#include "energy_dwa_local_planner/dynamics/load_composition.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/dynamics/physical_ranges.hpp"

namespace edwa {
namespace {

constexpr double kTolerance = 1e-6;  // m: boxes may touch (stacked, side by side), not overlap

std::string loadName(std::size_t i) { return "loads[" + std::to_string(i) + "]"; }

void requireOnDeck(const BoxLoad& load, const VehicleSpec& vehicle, std::size_t i) {
  const double half_l = 0.5 * vehicle.body_length_m;
  const double half_w = 0.5 * vehicle.body_width_m;
  const double reach_x = std::abs(load.x_m) + 0.5 * load.length_m;
  const double reach_y = std::abs(load.y_m) + 0.5 * load.width_m;
  if (reach_x > half_l + kTolerance)
    throw InvalidInput(loadName(i) + ".x_m", formatNumber(load.x_m),
                       "|x| + length/2 <= " + formatNumber(half_l) +
                           " m (the box must lie on the deck; it reaches " + formatNumber(reach_x) + " m)");
  if (reach_y > half_w + kTolerance)
    throw InvalidInput(loadName(i) + ".y_m", formatNumber(load.y_m),
                       "|y| + width/2 <= " + formatNumber(half_w) +
                           " m (the box must lie on the deck; it reaches " + formatNumber(reach_y) + " m)");
}

// Overlap depth along one axis of two intervals centred at a, b with half sizes ha, hb.
double overlap(double a, double ha, double b, double hb) {
  return std::min(a + ha, b + hb) - std::max(a - ha, b - hb);
}

void requireNoOverlap(const std::vector<BoxLoad>& loads) {
  for (std::size_t i = 0; i < loads.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      const BoxLoad& a = loads[i];
      const BoxLoad& b = loads[j];
      const double ox = overlap(a.x_m, 0.5 * a.length_m, b.x_m, 0.5 * b.length_m);
      const double oy = overlap(a.y_m, 0.5 * a.width_m, b.y_m, 0.5 * b.width_m);
      const double oz = overlap(a.z_m, 0.5 * a.height_m, b.z_m, 0.5 * b.height_m);
      if (ox > kTolerance && oy > kTolerance && oz > kTolerance)
        throw InvalidInput(loadName(i), "a box at (" + formatNumber(a.x_m) + ", " + formatNumber(a.y_m) +
                                            ", " + formatNumber(a.z_m) + ") m",
                           "no overlap with " + loadName(j) + " at (" + formatNumber(b.x_m) + ", " +
                               formatNumber(b.y_m) + ", " + formatNumber(b.z_m) + ") m");
    }
  }
}

// Each box stands on the deck or on the top of a box under it (overlapping it in x and y): a box
// in mid-air (z = 50 m) would tip the chassis in the simulator and is not a load anyone carries.
void requireResting(const std::vector<BoxLoad>& loads) {
  using physical_range::kRestingToleranceM;
  for (std::size_t i = 0; i < loads.size(); ++i) {
    const BoxLoad& a = loads[i];
    const double bottom = a.z_m - 0.5 * a.height_m;
    bool rests = bottom <= kRestingToleranceM;
    for (std::size_t j = 0; j < loads.size() && !rests; ++j) {
      const BoxLoad& b = loads[j];
      rests = j != i && std::abs(bottom - (b.z_m + 0.5 * b.height_m)) <= kRestingToleranceM &&
              overlap(a.x_m, 0.5 * a.length_m, b.x_m, 0.5 * b.length_m) > kTolerance &&
              overlap(a.y_m, 0.5 * a.width_m, b.y_m, 0.5 * b.width_m) > kTolerance;
    }
    if (!rests)
      throw InvalidInput(loadName(i) + ".z_m", formatNumber(a.z_m),
                         "height_m/2 = " + formatNumber(0.5 * a.height_m) +
                             " (standing on the deck) or resting on the top of a box below it (its bottom is " +
                             formatNumber(bottom) + " m above the deck)");
  }
}

}  // namespace

LoadedVehicle composeLoads(const VehicleSpec& vehicle, const std::vector<BoxLoad>& loads) {
  vehicle.validate();
  for (std::size_t i = 0; i < loads.size(); ++i) {
    loads[i].validate(loadName(i));
    requireOnDeck(loads[i], vehicle, i);
  }
  requireNoOverlap(loads);
  requireResting(loads);
  double payload_kg = 0.0;
  for (const BoxLoad& load : loads) payload_kg += load.mass_kg;
  if (payload_kg > physical_range::kMaxPayloadKg)
    throw InvalidInput("loads", "a payload of " + formatNumber(payload_kg) + " kg",
                       "at most " + formatNumber(physical_range::kMaxPayloadKg) + " kg in one load set");

  // eqs 1-2: mass-weighted CoM, and the same for height.
  double mass = vehicle.own.mass_kg;
  double mx = vehicle.own.mass_kg * vehicle.own.com_x_m;
  double my = vehicle.own.mass_kg * vehicle.own.com_y_m;
  double mz = vehicle.own.mass_kg * vehicle.com_height_m;
  double load_mass = 0.0, load_mx = 0.0, load_my = 0.0;
  for (const BoxLoad& load : loads) {
    mass += load.mass_kg;
    mx += load.mass_kg * load.x_m;
    my += load.mass_kg * load.y_m;
    mz += load.mass_kg * (vehicle.deck_height_m + load.z_m);
    load_mass += load.mass_kg;
    load_mx += load.mass_kg * load.x_m;
    load_my += load.mass_kg * load.y_m;
  }
  LoadedVehicle out;
  out.inertial.mass_kg = mass;
  out.inertial.com_x_m = mx / mass;
  out.inertial.com_y_m = my / mass;
  out.com_height_m = mz / mass;
  out.load_mass_kg = load_mass;
  if (load_mass > 0.0) {
    out.load_com_x_m = load_mx / load_mass;
    out.load_com_y_m = load_my / load_mass;
  }

  // eqs 3-5, parallel-axis form about the composite CoM.
  const auto offset2 = [&](double x, double y) {
    const double dx = x - out.inertial.com_x_m;
    const double dy = y - out.inertial.com_y_m;
    return dx * dx + dy * dy;
  };
  double inertia = vehicle.own.inertia_com_kgm2 +
                   vehicle.own.mass_kg * offset2(vehicle.own.com_x_m, vehicle.own.com_y_m);
  for (const BoxLoad& load : loads) inertia += load.inertiaZ() + load.mass_kg * offset2(load.x_m, load.y_m);
  out.inertial.inertia_com_kgm2 = inertia;
  return out;
}

}  // namespace edwa
