#include "energy_dwa_local_planner/floor/floor_path.hpp"

#include <algorithm>
#include <cmath>

#include "energy_dwa_local_planner/common/invalid_input.hpp"

namespace edwa {

namespace {
int stepsFor(double amount, double step) { return std::max(1, static_cast<int>(std::lround(std::abs(amount) / step))); }
}  // namespace

std::vector<PathSample> samplePath(const Pose2D& start, const std::vector<PathPiece>& pieces, double drive_step_m,
                                   double turn_step_rad) {
  requirePositive(drive_step_m, "floor drive step");
  requirePositive(turn_step_rad, "floor turn step");
  std::vector<PathSample> out;
  Pose2D pose = start;
  const auto push = [&](double dq, double dv, double dw) { out.push_back({pose.x_m, pose.y_m, pose.yaw_rad, dq, dv, dw}); };
  for (const PathPiece& p : pieces) {
    if (p.kind == PathPiece::Kind::kDrive) {
      if (!(p.length_m > 0.0)) continue;
      // Where a turn on the spot (or nothing) came before: a stop sample that starts the drive.
      if (out.empty() || out.back().isTurn()) push(0.0, 1.0, p.kappa0_per_m);
      const int n = stepsFor(p.length_m, drive_step_m);
      const double h = p.length_m / n;
      for (int i = 0; i < n; ++i) {
        const double ka = p.kappa0_per_m + (p.kappa1_per_m - p.kappa0_per_m) * i / n;
        const double kb = p.kappa0_per_m + (p.kappa1_per_m - p.kappa0_per_m) * (i + 1) / n;
        advanceDrive(pose, ka, kb, h);
        push(h, 1.0, kb);
      }
    } else {
      if (p.turn_rad == 0.0) continue;
      const double sign = p.turn_rad > 0 ? 1.0 : -1.0;
      if (out.empty() || !out.back().isTurn() || out.back().drive_w != sign) push(0.0, 0.0, sign);
      const int n = stepsFor(p.turn_rad, turn_step_rad);
      const double h = std::abs(p.turn_rad) / n;
      for (int i = 0; i < n; ++i) {
        pose.yaw_rad = wrapAngle(pose.yaw_rad + sign * h);
        push(h, 0.0, sign);
      }
    }
  }
  if (out.empty()) push(0.0, 1.0, 0.0);
  return out;
}

Pose2D endPose(const Pose2D& start, const std::vector<PathPiece>& pieces, double drive_step_m) {
  const std::vector<PathSample> s = samplePath(start, pieces, drive_step_m, 0.01);
  return {s.back().x_m, s.back().y_m, s.back().yaw_rad};
}

double drivenLengthM(const std::vector<PathPiece>& pieces) {
  double s = 0.0;
  for (const PathPiece& p : pieces) s += p.kind == PathPiece::Kind::kDrive ? p.length_m : 0.0;
  return s;
}

double turnedOnSpotRad(const std::vector<PathPiece>& pieces) {
  double s = 0.0;
  for (const PathPiece& p : pieces) s += p.kind == PathPiece::Kind::kTurn ? std::abs(p.turn_rad) : 0.0;
  return s;
}

}  // namespace edwa
