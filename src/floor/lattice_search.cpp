#include "energy_dwa_local_planner/floor/lattice_search.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <queue>
#include <unordered_map>

#include "energy_dwa_local_planner/common/invalid_input.hpp"

namespace edwa {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}

void LatticeParams::validate() const {
  const std::string p = "floor.lattice.";
  requirePositive(xy_resolution_m, p + "xy_resolution_m");
  requireInRange(yaw_resolution_rad, 1e-3, 0.5, p + "yaw_resolution_rad");
  requirePositive(primitive_length_m, p + "primitive_length_m");
  requirePositive(curvature_step_per_m, p + "curvature_step_per_m");
  if (curvature_levels < 1 || curvature_levels > 30)
    throw InvalidInput(p + "curvature_levels", std::to_string(curvature_levels), "an integer in [1, 30]");
  requireInRange(sample_step_m, 1e-3, primitive_length_m, p + "sample_step_m");
  requirePositive(turn_check_step_rad, p + "turn_check_step_rad");
  for (int b : turn_bins)
    if (b < 1) throw InvalidInput(p + "turn_bins", std::to_string(b), "bin counts >= 1");
  requirePositive(heuristic_resolution_m, p + "heuristic_resolution_m");
  requireInRange(heuristic_weight, 0.0, 1.0, p + "heuristic_weight");
  if (max_expansions < 1) throw InvalidInput(p + "max_expansions", "0", ">= 1");
  if (std::lround(2.0 * M_PI / yaw_resolution_rad) > 1000)
    throw InvalidInput(p + "yaw_resolution_rad", formatNumber(yaw_resolution_rad), "at most 1000 bins per turn");
}

LatticeParams LatticeParams::scaled(double f) const {
  requireInRange(f, 0.1, 4.0, "floor lattice scale");
  LatticeParams out = *this;
  out.xy_resolution_m *= f;
  out.yaw_resolution_rad *= f;
  out.primitive_length_m *= f;
  out.curvature_step_per_m *= f;
  out.curvature_levels = static_cast<int>(std::lround(curvature_levels / f));
  out.sample_step_m = std::min(sample_step_m, out.primitive_length_m);
  out.heuristic_resolution_m *= f;
  out.max_expansions = static_cast<std::size_t>(max_expansions / (f * f * f));
  out.turn_bins.clear();
  for (int b : turn_bins) out.turn_bins.push_back(std::max(1, static_cast<int>(std::lround(b / f))));
  return out;
}

namespace {
// A table over κ in [−κmax, κmax], evenly, interpolated linearly.
double lookup(const std::vector<double>& table, double kappa_max, double kappa) {
  const double n = static_cast<double>(table.size() - 1);
  const double x = std::clamp((kappa + kappa_max) / (2.0 * kappa_max), 0.0, 1.0) * n;
  const std::size_t i = std::min(static_cast<std::size_t>(x), table.size() - 2);
  const double t = x - i;
  return (1.0 - t) * table[i] + t * table[i + 1];
}
}  // namespace

double SearchCost::perMetre(double kappa) const { return lookup(per_m, kappa_max_per_m, kappa); }

double SearchCost::curvatureChange(double k0, double k1) const {
  if (steady.empty() || k0 == k1) return 0.0;
  const double a = lookup(steady, kappa_max_per_m, k0), b = lookup(steady, kappa_max_per_m, k1);
  if (change == Change::kKineticEnergyRise) return std::max(0.0, b - a);
  const double dv = b - a;
  return dv * dv / (2.0 * acc_lim_x_mps2 * std::max(a, b));
}

double SearchCost::turn(double angle) const {
  const std::vector<double>& table = angle >= 0.0 ? turn_left : turn_right;
  const double a = std::abs(angle);
  const auto it = std::lower_bound(turn_rad.begin(), turn_rad.end(), a);
  if (it == turn_rad.end()) return kInf;
  const std::size_t i = static_cast<std::size_t>(it - turn_rad.begin());
  if (i == 0 || *it == a) return table[i];
  const double t = (a - turn_rad[i - 1]) / (turn_rad[i] - turn_rad[i - 1]);
  return (1.0 - t) * table[i - 1] + t * table[i];
}

namespace {

struct Node {
  double x, y, yaw, g;
  int parent;
  std::int16_t kappa;   // level index, −K..K
  std::int16_t gate;    // gates passed
  std::int16_t from_kappa;  // the drive that led here starts at this level
  std::int16_t turn_bins;   // or the turn on the spot that led here (signed bins; 0: a drive)
  bool rest;            // standing (start, after a turn on the spot)
};

struct Goal {
  double cost = kInf;
  int parent = -1;
  int from_kappa = 0, to_kappa = 0, samples = 0;  // the last drive, cut after `samples` samples
  double final_turn_rad = 0.0;
};

}  // namespace

LatticeResult searchLattice(const FloorMap& map, const RouteHeuristic& heuristic, const LatticeProblem& pb,
                            const SearchCost& cost, const LatticeParams& p,
                            const std::function<void(const std::string&)>& progress) {
  p.validate();
  const auto wall0 = std::chrono::steady_clock::now();
  LatticeResult out;
  const int K = p.curvature_levels;
  const int n_yaw = static_cast<int>(std::lround(2.0 * M_PI / p.yaw_resolution_rad));
  const double yaw_bin = 2.0 * M_PI / n_yaw;
  const int n_sub = std::max(1, static_cast<int>(std::lround(p.primitive_length_m / p.sample_step_m)));
  const double h = p.primitive_length_m / n_sub;
  const std::size_t n_gates = pb.gates.size();
  if (!map.poseFree(pb.start)) {
    out.reason = "the start pose (" + formatNumber(pb.start.x_m) + ", " + formatNumber(pb.start.y_m) +
                 ") is not clear of the map and obstacles for the footprint";
    return out;
  }

  const auto key = [&](double x, double y, double yaw, int kappa, int gate) {
    const std::int64_t ix = static_cast<std::int64_t>(std::floor(x / p.xy_resolution_m)) + 32768;
    const std::int64_t iy = static_cast<std::int64_t>(std::floor(y / p.xy_resolution_m)) + 32768;
    const std::int64_t iyaw = ((std::lround(yaw / yaw_bin) % n_yaw) + n_yaw) % n_yaw;
    return static_cast<std::uint64_t>(ix & 0xffff) | (static_cast<std::uint64_t>(iy & 0xffff) << 16) |
           (static_cast<std::uint64_t>(iyaw & 0x3ff) << 32) | (static_cast<std::uint64_t>((kappa + K) & 0x3f) << 42) |
           (static_cast<std::uint64_t>(gate & 0xffff) << 48);
  };
  const auto passGates = [&](double x, double y, int gate) {
    while (gate < static_cast<int>(n_gates) &&
           std::hypot(x - pb.gates[gate].x_m, y - pb.gates[gate].y_m) <= pb.gates[gate].radius_m)
      ++gate;
    return gate;
  };
  const auto atGoal = [&](double x, double y, int gate) {
    return gate == static_cast<int>(n_gates) && std::hypot(x - pb.goal.x_m, y - pb.goal.y_m) <= pb.xy_goal_tolerance_m;
  };
  const auto sweepFree = [&](const Pose2D& at, double turn) {
    const int n = std::max(1, static_cast<int>(std::ceil(std::abs(turn) / p.turn_check_step_rad)));
    for (int i = 1; i <= n; ++i)
      if (!map.poseFree({at.x_m, at.y_m, at.yaw_rad + turn * i / n})) return false;
    return true;
  };
  // The turn that brings the yaw within tolerance (0 when it is), aiming a little inside it.
  const auto finalTurn = [&](double yaw) {
    const double err = wrapAngle(pb.goal.yaw_rad - yaw);
    if (std::abs(err) <= pb.yaw_goal_tolerance_rad) return 0.0;
    return std::copysign(std::abs(err) - 0.9 * pb.yaw_goal_tolerance_rad, err);
  };

  std::vector<Node> nodes;
  nodes.reserve(1 << 20);
  std::unordered_map<std::uint64_t, std::pair<double, bool>> seen;  // best g, closed
  seen.reserve(1 << 20);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  Goal goal;
  const auto push = [&](const Node& n) {
    const double hd = heuristic.distanceM(n.x, n.y, static_cast<std::size_t>(n.gate));
    if (!std::isfinite(hd)) return;
    const std::uint64_t k = key(n.x, n.y, n.yaw, n.kappa, n.gate);
    auto [it, inserted] = seen.try_emplace(k, n.g, false);
    if (!inserted) {
      if (it->second.second || it->second.first <= n.g) return;
      it->second.first = n.g;
    }
    nodes.push_back(n);
    open.push({n.g + p.heuristic_weight * hd * cost.lower_per_m, static_cast<int>(nodes.size() - 1)});
  };
  const auto offerGoal = [&](const Goal& candidate, const Pose2D& at) {
    if (candidate.cost >= goal.cost) return;
    if (candidate.final_turn_rad != 0.0 && !sweepFree(at, candidate.final_turn_rad)) return;
    goal = candidate;
  };

  const int start_gate = passGates(pb.start.x_m, pb.start.y_m, 0);
  for (int c = -K; c <= K; ++c)
    push({pb.start.x_m, pb.start.y_m, pb.start.yaw_rad, 0.0, -1, static_cast<std::int16_t>(c),
          static_cast<std::int16_t>(start_gate), 0, 0, true});
  if (atGoal(pb.start.x_m, pb.start.y_m, start_gate)) {
    Goal g;
    g.final_turn_rad = finalTurn(pb.start.yaw_rad);
    g.cost = g.final_turn_rad == 0.0 ? 0.0 : cost.turn(g.final_turn_rad);
    g.parent = 0;
    g.from_kappa = g.to_kappa = 0;
    offerGoal(g, pb.start);
  }

  auto last_report = std::chrono::steady_clock::now();
  while (!open.empty()) {
    const auto [f, idx] = open.top();
    open.pop();
    if (f >= goal.cost) break;
    const Node n = nodes[idx];
    auto& entry = seen[key(n.x, n.y, n.yaw, n.kappa, n.gate)];
    if (entry.second || entry.first < n.g) continue;
    entry.second = true;
    if (++out.expansions > p.max_expansions) {
      out.reason = "gave up after " + std::to_string(p.max_expansions) + " expansions (floor.lattice.max_expansions)";
      break;
    }
    if (progress && (out.expansions & 0xffff) == 0) {
      const auto now = std::chrono::steady_clock::now();
      if (std::chrono::duration<double>(now - last_report).count() > 5.0) {
        last_report = now;
        char line[200];
        std::snprintf(line, sizeof line, "    %s search: %zu expansions, %zu open, f %.1f, best goal %s", cost.name.c_str(),
                      out.expansions, open.size(), f, std::isfinite(goal.cost) ? formatNumber(std::round(goal.cost)).c_str() : "none yet");
        progress(line);
      }
    }
    // Drives to the same or a neighbouring curvature level.
    for (int c1 = std::max(-K, n.kappa - 1); c1 <= std::min(K, n.kappa + 1); ++c1) {
      const double ka0 = n.kappa * p.curvature_step_per_m, ka1 = c1 * p.curvature_step_per_m;
      Pose2D pose{n.x, n.y, n.yaw};
      double g = n.g + cost.curvatureChange(ka0, ka1);
      int gate = n.gate;
      bool free = true;
      for (int i = 0; i < n_sub && free; ++i) {
        const double ka = ka0 + (ka1 - ka0) * i / n_sub, kb = ka0 + (ka1 - ka0) * (i + 1) / n_sub;
        advanceDrive(pose, ka, kb, h);
        g += h * cost.perMetre(0.5 * (ka + kb));
        free = std::isfinite(g) && map.poseFree(pose);
        if (!free) break;
        gate = passGates(pose.x_m, pose.y_m, gate);
        if (atGoal(pose.x_m, pose.y_m, gate)) {
          Goal cand;
          cand.final_turn_rad = finalTurn(pose.yaw_rad);
          cand.cost = g + (cand.final_turn_rad == 0.0 ? 0.0 : cost.turn(cand.final_turn_rad));
          cand.parent = idx, cand.from_kappa = n.kappa, cand.to_kappa = c1, cand.samples = i + 1;
          offerGoal(cand, pose);
        }
      }
      if (!free) continue;
      push({pose.x_m, pose.y_m, pose.yaw_rad, g, idx, static_cast<std::int16_t>(c1), static_cast<std::int16_t>(gate),
            static_cast<std::int16_t>(n.kappa), 0, false});
    }
    // Turns on the spot, from a straight, not right after another.
    if (n.kappa == 0 && n.turn_bins == 0) {
      for (int bins : p.turn_bins)
        for (int sign : {1, -1}) {
          const double turn = sign * bins * yaw_bin;
          const double g = n.g + cost.turn(turn) + (n.rest ? 0.0 : cost.stop);
          if (!std::isfinite(g) || !sweepFree({n.x, n.y, n.yaw}, turn)) continue;
          push({n.x, n.y, wrapAngle(n.yaw + turn), g, idx, 0, n.gate, 0, static_cast<std::int16_t>(sign * bins), true});
        }
    }
  }
  out.states = seen.size();
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  if (!std::isfinite(goal.cost)) {
    if (out.reason.empty())
      out.reason = open.empty() ? "no path: the footprint cannot reach the goal through the route's gates"
                                : "no path within the search limits";
    return out;
  }
  // The pieces, from the goal back to the start.
  std::vector<PathPiece> rev;
  if (goal.final_turn_rad != 0.0) rev.push_back(PathPiece::turn(goal.final_turn_rad));
  if (goal.samples > 0) {
    const double ka0 = goal.from_kappa * p.curvature_step_per_m, ka1 = goal.to_kappa * p.curvature_step_per_m;
    rev.push_back(PathPiece::drive(goal.samples * h, ka0, ka0 + (ka1 - ka0) * goal.samples / n_sub));
  }
  for (int i = goal.parent; i >= 0 && nodes[i].parent >= 0; i = nodes[i].parent) {
    const Node& nd = nodes[i];
    if (nd.turn_bins != 0)
      rev.push_back(PathPiece::turn(nd.turn_bins * yaw_bin));
    else
      rev.push_back(PathPiece::drive(p.primitive_length_m, nd.from_kappa * p.curvature_step_per_m, nd.kappa * p.curvature_step_per_m));
  }
  out.pieces.assign(rev.rbegin(), rev.rend());
  out.cost = goal.cost;
  out.found = true;
  out.reason.clear();
  return out;
}

}  // namespace edwa
