#include "energy_dwa_local_planner/learning/load_sampler.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "energy_dwa_local_planner/common/invalid_input.hpp"

namespace edwa {
namespace {

double uniform(std::mt19937_64& rng, double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }
bool chance(std::mt19937_64& rng, double p) { return uniform(rng, 0.0, 1.0) < p; }
int integer(std::mt19937_64& rng, int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); }

constexpr int kPlacementTries = 50;
constexpr int kSetTries = 10000;

}  // namespace

void LoadSamplerParams::validate(const std::string& p) const {
  requireInRange(container_probability, 0.0, 1.0, p + ".container_probability");
  requireInRange(max_containers, 1, 20, p + ".max_containers");
  requireInRange(turned_probability, 0.0, 1.0, p + ".turned_probability");
  requireInRange(stack_probability, 0.0, 1.0, p + ".stack_probability");
  requireInRange(max_stack, 1, 10, p + ".max_stack");
  requireNonNegative(max_free_mass_kg, p + ".max_free_mass_kg");
  requireInRange(max_free_boxes, 1, 10, p + ".max_free_boxes");
  requirePositive(free_size_min_m, p + ".free_size_min_m");
  requireInRange(free_size_max_m, free_size_min_m, 10.0, p + ".free_size_max_m");
  requirePositive(free_height_min_m, p + ".free_height_min_m");
  requireInRange(free_height_max_m, free_height_min_m, 10.0, p + ".free_height_max_m");
  requirePositive(max_com_offset_m, p + ".max_com_offset_m");
}

LoadSampler::LoadSampler(const VehicleSpec& vehicle, const BoxLoad& container, const LoadSamplerParams& params)
    : vehicle_(vehicle), container_(container), params_(params) {
  container_.x_m = container_.y_m = 0.0;  // only its mass and size matter; it is placed per draw
  container_.z_m = 0.5 * container_.height_m;
  vehicle_.validate();
  container_.validate("container");
  params_.validate();
}

// Random (x, y) on the deck for `box` (z = h/2), retried until it overlaps nothing in `boxes`.
bool LoadSampler::placeOnDeck(std::mt19937_64& rng, BoxLoad& box, std::vector<BoxLoad>& boxes) const {
  const double reach_x = 0.5 * (vehicle_.body_length_m - box.length_m);
  const double reach_y = 0.5 * (vehicle_.body_width_m - box.width_m);
  if (reach_x < 0.0 || reach_y < 0.0) return false;
  box.z_m = 0.5 * box.height_m;
  for (int t = 0; t < kPlacementTries; ++t) {
    box.x_m = uniform(rng, -reach_x, reach_x);
    box.y_m = uniform(rng, -reach_y, reach_y);
    boxes.push_back(box);
    try {
      composeLoads(vehicle_, boxes);
      return true;
    } catch (const InvalidInput&) {
      boxes.pop_back();
    }
  }
  return false;
}

bool LoadSampler::drawContainers(std::mt19937_64& rng, std::vector<BoxLoad>& boxes) const {
  const int n = integer(rng, 1, params_.max_containers);
  std::vector<int> stack_height;  // per box: its level (0 = on the deck)
  for (int k = 0; k < n; ++k) {
    BoxLoad box = container_;
    if (!boxes.empty() && chance(rng, params_.stack_probability)) {
      // On top of a random earlier box whose stack has room: same footprint, one level up.
      const int below = integer(rng, 0, static_cast<int>(boxes.size()) - 1);
      int top = below;  // find the top of that stack
      for (std::size_t j = 0; j < boxes.size(); ++j)
        if (boxes[j].x_m == boxes[below].x_m && boxes[j].y_m == boxes[below].y_m && boxes[j].z_m > boxes[top].z_m)
          top = static_cast<int>(j);
      if (stack_height[static_cast<std::size_t>(top)] + 1 < params_.max_stack) {
        box = boxes[static_cast<std::size_t>(top)];
        box.z_m += 0.5 * (boxes[static_cast<std::size_t>(top)].height_m + container_.height_m);
        box.height_m = container_.height_m;
        box.mass_kg = container_.mass_kg;
        boxes.push_back(box);
        try {
          composeLoads(vehicle_, boxes);
          stack_height.push_back(stack_height[static_cast<std::size_t>(top)] + 1);
          continue;
        } catch (const InvalidInput&) {
          boxes.pop_back();
          box = container_;
        }
      }
    }
    if (chance(rng, params_.turned_probability)) std::swap(box.length_m, box.width_m);
    if (!placeOnDeck(rng, box, boxes)) return false;
    stack_height.push_back(0);
  }
  return true;
}

bool LoadSampler::drawFree(std::mt19937_64& rng, std::vector<BoxLoad>& boxes) const {
  const double total = uniform(rng, 0.0, params_.max_free_mass_kg);
  if (total < 0.5) return true;  // no load at all: the empty vehicle
  const int n = integer(rng, 1, params_.max_free_boxes);
  std::vector<double> share(static_cast<std::size_t>(n));
  double sum = 0.0;
  for (double& s : share) sum += (s = uniform(rng, 0.2, 1.0));
  for (int k = 0; k < n; ++k) {
    BoxLoad box;
    box.mass_kg = total * share[static_cast<std::size_t>(k)] / sum;
    box.length_m = uniform(rng, params_.free_size_min_m, params_.free_size_max_m);
    box.width_m = uniform(rng, params_.free_size_min_m, std::min(params_.free_size_max_m, vehicle_.body_width_m));
    box.height_m = uniform(rng, params_.free_height_min_m, params_.free_height_max_m);
    if (!placeOnDeck(rng, box, boxes)) return false;
  }
  return true;
}

SampledLoad LoadSampler::draw(std::mt19937_64& rng) const {
  for (int attempt = 0; attempt < kSetTries; ++attempt) {
    SampledLoad out;
    const bool containers = chance(rng, params_.container_probability);
    const bool placed = containers ? drawContainers(rng, out.boxes) : drawFree(rng, out.boxes);
    if (!placed) continue;
    out.loaded = composeLoads(vehicle_, out.boxes);
    const double lim = params_.max_com_offset_m;
    if (std::abs(out.loaded.inertial.com_x_m) > lim || std::abs(out.loaded.inertial.com_y_m) > lim) continue;
    out.kind = out.boxes.empty() ? "none" : (containers ? "containers" : "free");
    return out;
  }
  throw std::runtime_error("LoadSampler: no valid load set in " + std::to_string(kSetTries) +
                           " draws; the deck is too small for the configured loads");
}

std::string LoadSampler::description() const {
  char buf[700];
  std::snprintf(buf, sizeof(buf),
                "with probability %.2g: 1-%d containers (%.4g kg, %.3g x %.3g x %.3g m, paper Table 5) at random "
                "deck positions, turned by 90 deg with probability %.2g, stacked (up to %d high) with probability "
                "%.2g; otherwise 1-%d free boxes of total mass uniform in 0-%.4g kg, sides %.3g-%.3g m, heights "
                "%.3g-%.3g m. No overlap, footprints on the %.3g x %.3g m deck; sets whose CoM_g lies beyond "
                "+-%.3g m of P (x or y) are redrawn. m, CoM and I_z from composeLoads (eqs 1-5).",
                params_.container_probability, params_.max_containers, container_.mass_kg, container_.length_m,
                container_.width_m, container_.height_m, params_.turned_probability, params_.max_stack,
                params_.stack_probability, params_.max_free_boxes, params_.max_free_mass_kg, params_.free_size_min_m,
                params_.free_size_max_m, params_.free_height_min_m, params_.free_height_max_m, vehicle_.body_length_m,
                vehicle_.body_width_m, params_.max_com_offset_m);
  return buf;
}

}  // namespace edwa
