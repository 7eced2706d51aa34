// FloorPath: the paths of the energy floor (issue 12). A path is a chain of pieces — drives whose
// curvature changes linearly along them (clothoid arcs: the yaw rate can then follow at a finite
// angular acceleration) and turns on the spot — and is solved for its speed profile on samples.
#pragma once

#include <cmath>
#include <vector>

#include "energy_dwa_local_planner/common/pose2d.hpp"

namespace edwa {

// One piece of a path. A drive runs `length_m` forward while its curvature goes linearly from
// kappa0 to kappa1 (1/m, positive = left); a turn on the spot turns P in place by `turn_rad`
// (signed, positive = left).
struct PathPiece {
  enum class Kind { kDrive, kTurn };
  Kind kind = Kind::kDrive;
  double length_m = 0.0;
  double kappa0_per_m = 0.0;
  double kappa1_per_m = 0.0;
  double turn_rad = 0.0;

  static PathPiece drive(double length_m, double kappa0_per_m, double kappa1_per_m) {
    return {Kind::kDrive, length_m, kappa0_per_m, kappa1_per_m, 0.0};
  }
  static PathPiece turn(double turn_rad) { return {Kind::kTurn, 0.0, 0.0, 0.0, turn_rad}; }
};

// One midpoint step of length h along a drive whose curvature goes linearly from kappa_a to
// kappa_b over the step: the yaw is integrated exactly (θ + h(κa + κb)/2), the position at the
// step's mid yaw (second order, ~h³κ²/24 per step). Every pose of the floor comes from here, so
// the search's collision checks and the profile's samples see the same geometry.
inline void advanceDrive(Pose2D& pose, double kappa_a, double kappa_b, double h_m) {
  const double yaw_mid = pose.yaw_rad + h_m * (3.0 * kappa_a + kappa_b) / 8.0;
  pose.x_m += h_m * std::cos(yaw_mid);
  pose.y_m += h_m * std::sin(yaw_mid);
  pose.yaw_rad = wrapAngle(pose.yaw_rad + 0.5 * h_m * (kappa_a + kappa_b));
}

// A sample of a path for the speed profile. Between samples the path parameter q advances by
// `dq` (from the previous sample; 0 on the first), and the body moves as v = drive_v · q̇,
// ω = drive_w · q̇ (both linear in q between samples). Drives: q is arc length (m), drive_v = 1,
// drive_w = κ. Turns on the spot: q is the angle turned (rad), drive_v = 0, drive_w = ±1.
// dq = 0 after the first sample is a stop: the SGV stands still there (a drive meets a turn).
struct PathSample {
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;
  double dq = 0.0;
  double drive_v = 1.0;
  double drive_w = 0.0;
  bool isTurn() const { return drive_v == 0.0; }
};

// Samples of `pieces` from `start`: drives every ~drive_step_m (each piece split into whole
// steps), turns every ~turn_step_rad, a stop sample where a drive meets a turn.
std::vector<PathSample> samplePath(const Pose2D& start, const std::vector<PathPiece>& pieces, double drive_step_m,
                                   double turn_step_rad);

// Pose at the end of `pieces` (integrated at drive_step_m, as samplePath).
Pose2D endPose(const Pose2D& start, const std::vector<PathPiece>& pieces, double drive_step_m);

double drivenLengthM(const std::vector<PathPiece>& pieces);    // Σ drive lengths
double turnedOnSpotRad(const std::vector<PathPiece>& pieces);  // Σ |turns on the spot|

}  // namespace edwa
