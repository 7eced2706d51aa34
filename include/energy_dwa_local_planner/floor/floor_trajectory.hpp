// FloorTrajectory: a floor profile (a path's samples and the speed profile along them, see
// floor_path.hpp and speed_profile.hpp) as a reference trajectory in time, for driving it in the
// simulator (floor_drive.hpp): the pose and the body velocity (v, ω) at any time, and the
// distance of a point from the path.
//
// Between two samples the path speed q̇ changes at a constant q̈ (SpeedProfiler's own step), so
// q(t) is quadratic in time; the velocity is v = drive_v(q) q̇, ω = drive_w(q) q̇ with drive_v,
// drive_w linear in q, exactly as the profile was solved. The pose is interpolated linearly in q
// between the samples' poses (5 cm apart on drives: the chord's error is ~h²κ/8, under 1 mm).
#pragma once

#include <cstddef>
#include <vector>

#include "energy_dwa_local_planner/common/pose2d.hpp"
#include "energy_dwa_local_planner/dynamics/body_motion.hpp"
#include "energy_dwa_local_planner/floor/floor_path.hpp"
#include "energy_dwa_local_planner/floor/speed_profile.hpp"

namespace edwa {

struct TrajectoryPoint {
  Pose2D pose;
  BodyVelocity velocity;
};

class FloorTrajectory {
 public:
  // Throws InvalidInput unless the profile is feasible and has one speed and time per sample.
  FloorTrajectory(std::vector<PathSample> samples, const SpeedProfile& profile);

  // The reference at t_s seconds from the start; before the start the start at rest, after the
  // end the end at rest.
  TrajectoryPoint at(double t_s) const;
  double durationS() const { return t_.back(); }
  Pose2D startPose() const { return pose(0); }
  Pose2D endPose() const { return pose(samples_.size() - 1); }
  double lengthM() const { return arc_.back(); }

  // Distance from (x, y) to the path's polyline. The search starts at segment `hint` and looks
  // ahead `window_m` of path (and back one segment), so a path that crosses itself (the lab's
  // figure of eight) is measured against the part being driven; `hint` moves to the closest
  // segment found.
  double pathDistanceM(double x_m, double y_m, std::size_t& hint, double window_m = 3.0) const;

 private:
  Pose2D pose(std::size_t i) const { return {samples_[i].x_m, samples_[i].y_m, samples_[i].yaw_rad}; }
  std::vector<PathSample> samples_;
  std::vector<double> qdot_;
  std::vector<double> t_;
  std::vector<double> arc_;  // the polyline's length up to each sample
};

}  // namespace edwa
