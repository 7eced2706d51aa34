// LoadSampler: random load sets for the datasets (DESIGN.md §6, paper Fig. 6: "various scenarios
// with different inertial parameters").
//
// Half the draws are 1-5 containers (config preset `table5_container`, paper Table 5) placed on
// the deck, some turned by 90° and some stacked on another; the other half are 1-3 free boxes
// with a total mass uniform in 0-100 kg and random sizes. Every load lies on the deck without
// overlapping (composeLoads validates; a failed placement is redrawn), and the CoM of vehicle
// plus loads must lie within ±max_com_offset_m of P on both axes, else the whole set is redrawn.
// m, CoM and I_z (about the CoM) come from composeLoads (eqs 1-5).
#pragma once

#include <random>
#include <string>
#include <vector>

#include "energy_dwa_local_planner/dynamics/box_load.hpp"
#include "energy_dwa_local_planner/dynamics/load_composition.hpp"
#include "energy_dwa_local_planner/dynamics/vehicle_spec.hpp"

namespace edwa {

struct LoadSamplerParams {
  double container_probability = 0.5;  // else free masses
  int max_containers = 5;
  double turned_probability = 0.5;     // container turned by 90° (length along y)
  double stack_probability = 0.3;      // container put on top of an earlier one
  int max_stack = 3;
  double max_free_mass_kg = 100.0;     // total of the free boxes, uniform in [0, this]
  int max_free_boxes = 3;
  double free_size_min_m = 0.15, free_size_max_m = 0.6;   // length and width of a free box
  double free_height_min_m = 0.1, free_height_max_m = 0.4;
  double max_com_offset_m = 0.25;      // |r_x|, |r_y| of CoM_g (paper Table 1: ±0.25 m)
  void validate(const std::string& prefix = "loads") const;
};

struct SampledLoad {
  std::vector<BoxLoad> boxes;
  LoadedVehicle loaded;
  std::string kind;  // "containers", "free" or "none"
};

class LoadSampler {
 public:
  LoadSampler(const VehicleSpec& vehicle, const BoxLoad& container, const LoadSamplerParams& params);
  SampledLoad draw(std::mt19937_64& rng) const;
  const LoadSamplerParams& params() const { return params_; }
  std::string description() const;

 private:
  bool drawContainers(std::mt19937_64& rng, std::vector<BoxLoad>& boxes) const;
  bool drawFree(std::mt19937_64& rng, std::vector<BoxLoad>& boxes) const;
  bool placeOnDeck(std::mt19937_64& rng, BoxLoad& box, std::vector<BoxLoad>& boxes) const;

  VehicleSpec vehicle_;
  BoxLoad container_;
  LoadSamplerParams params_;
};

}  // namespace edwa
