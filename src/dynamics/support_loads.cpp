#include "energy_dwa_local_planner/dynamics/support_loads.hpp"

#include <cmath>
#include <string>

#include <Eigen/Dense>

#include "energy_dwa_local_planner/common/invalid_input.hpp"

namespace edwa {

namespace {

Eigen::MatrixXd supportPoints(const VehicleSpec& vehicle) {
  const std::size_t n = 2 + vehicle.casters.size();
  Eigen::MatrixXd points(n, 2);
  points.row(0) << 0.0, -vehicle.drive.half_track_m;
  points.row(1) << 0.0, vehicle.drive.half_track_m;
  for (std::size_t i = 0; i < vehicle.casters.size(); ++i)
    points.row(2 + i) << vehicle.casters[i].x_m, vehicle.casters[i].y_m;
  return points;
}

// S = Aᵀ (A Aᵀ)⁻¹ over the active supports (inactive rows are zero); false when they are collinear.
bool plateMap(const Eigen::MatrixXd& points, const std::vector<bool>& active, Eigen::MatrixXd& map) {
  const Eigen::Index n = points.rows();
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(3, n);
  for (Eigen::Index i = 0; i < n; ++i)
    if (active[static_cast<std::size_t>(i)]) a.col(i) << 1.0, points(i, 0), points(i, 1);
  const Eigen::Matrix3d normal = a * a.transpose();
  Eigen::FullPivLU<Eigen::Matrix3d> lu(normal);
  if (lu.rank() < 3) return false;
  map = a.transpose() * lu.inverse();
  return true;
}

}  // namespace

Eigen::MatrixXd supportLoadMap(const VehicleSpec& vehicle) {
  const Eigen::MatrixXd points = supportPoints(vehicle);
  Eigen::MatrixXd map;
  if (!plateMap(points, std::vector<bool>(static_cast<std::size_t>(points.rows()), true), map))
    throw InvalidInput("vehicle.casters", std::to_string(vehicle.casters.size()) + " casters",
                       "supports that are not all on one line");
  return map;
}

SupportLoads staticSupportLoads(const VehicleSpec& vehicle, double mass_kg, double com_x_m,
                                double com_y_m, double gravity_mps2) {
  const Eigen::MatrixXd points = supportPoints(vehicle);
  const std::size_t n = static_cast<std::size_t>(points.rows());
  const double weight = mass_kg * gravity_mps2;
  const Eigen::Vector3d wrench(weight, weight * com_x_m, weight * com_y_m);  // ΣN, ΣN x, ΣN y
  std::vector<bool> active(n, true);
  Eigen::VectorXd loads = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n));
  for (std::size_t pass = 0; pass < n; ++pass) {
    // Equal-stiffness plate: N = S · wrench over the active supports.
    Eigen::MatrixXd map;
    if (!plateMap(points, active, map)) break;  // the remaining supports are collinear: cannot hold the CoM
    loads = map * wrench;
    std::size_t worst = n;
    double worst_load = -1e-9 * weight;
    for (std::size_t i = 0; i < n; ++i) {
      if (active[i] && loads[i] < worst_load) {
        worst_load = loads[i];
        worst = i;
      }
    }
    if (worst == n) {
      SupportLoads out;
      out.right_wheel_n = loads[0];
      out.left_wheel_n = loads[1];
      for (std::size_t i = 2; i < n; ++i) out.caster_n.push_back(loads[i]);
      return out;
    }
    active[worst] = false;  // this support lifts off; re-solve without it
  }
  throw InvalidInput("CoM (x, y)", "(" + formatNumber(com_x_m) + ", " + formatNumber(com_y_m) + ") m",
                     "a point inside the polygon of the wheels and casters (the vehicle would tip)");
}

}  // namespace edwa
