#include "energy_dwa_local_planner/planning/progress_monitor.hpp"

#include <cmath>
#include <cstdio>

namespace edwa {

void ProgressMonitor::reset() {
  started_ = false;
  episode_ = standing_ = retried_ = false;
  verdict_ = ProgressVerdict();
}

void ProgressMonitor::retry() { retried_ = standing_; }

const ProgressVerdict& ProgressMonitor::update(double t_s, const Pose2D& robot, double goal_distance_m,
                                               const PlanningResult& result, int candidates) {
  verdict_.failing = verdict_.first = verdict_.resumed = false;
  if (!started_ || t_s - last_t_ > kNewSessionS || t_s < last_t_) {
    started_ = true;
    episode_ = standing_ = retried_ = false;
    progress_t_ = t_s;
    anchor_ = robot;
  }
  last_t_ = t_s;
  const auto progress = [&] {
    verdict_.resumed = verdict_.resumed || episode_;
    episode_ = standing_ = retried_ = false;
    progress_t_ = t_s;
    anchor_ = robot;
  };
  const double moved = std::hypot(robot.x_m - anchor_.x_m, robot.y_m - anchor_.y_m);
  const double turned = std::abs(wrapAngle(robot.yaw_rad - anchor_.yaw_rad));
  if (moved > params_.oscillation_reset_dist || turned > params_.oscillation_reset_angle) progress();

  char text[512];
  text[0] = '\0';
  switch (result.status) {
    case PlannerStatus::kStoppingAtGoal:
    case PlannerStatus::kRotatingToGoal:
    case PlannerStatus::kGoalReached:
      progress();  // at the goal, stopping and turning in place are the plan
      return verdict_;
    case PlannerStatus::kNoValidTrajectory:
      if (!episode_) {
        int n = std::snprintf(text, sizeof(text),
                              "no admissible trajectory %.2f m from the goal: none of the %d candidates is free of "
                              "collision, able to stop in time and within min_vel_trans/min_vel_theta (rejected by",
                              goal_distance_m, candidates);
        bool any = false;
        for (int i = 0; i < result.n_critics && n > 0 && n < static_cast<int>(sizeof(text)); ++i)
          if (result.rejected_by[i] > 0 && result.critics[i])
            n += std::snprintf(text + n, sizeof(text) - n, "%s %s %d", any ? "," : "", result.critics[i], result.rejected_by[i]),
                any = true;
        if (n > 0 && n < static_cast<int>(sizeof(text)))
          std::snprintf(text + n, sizeof(text) - n, "%s)", any ? "" : " none: the window was empty");
      }
      break;
    case PlannerStatus::kNoPlan:
      if (!episode_)
        std::snprintf(text, sizeof(text), "no plan around the robot (%.2f m from the goal): it has left the plan's local window",
                      goal_distance_m);
      break;
    case PlannerStatus::kFollowing: {
      const bool standing = std::abs(result.command.v_mps) <= params_.trans_stopped_vel &&
                            std::abs(result.command.omega_rps) <= params_.theta_stopped_vel;
      const double still_s = t_s - progress_t_;
      if (!standing_ && (!standing || still_s <= params_.standstill_patience_s)) return verdict_;
      if (standing_ && retried_ && !standing) return verdict_;  // after a recovery: let it try
      if (!episode_ || !standing_)
        std::snprintf(text, sizeof(text),
                      "standing still for %.1f s (standstill_patience_s %.1f) %.2f m from the goal: the best of the %d "
                      "admissible candidates (of %d) is to stand (v %.3f m/s, w %.3f rad/s)",
                      still_s, params_.standstill_patience_s, goal_distance_m, result.admissible, candidates,
                      result.command.v_mps, result.command.omega_rps);
      if (!standing_) {
        // From here on it fails until it moves: a new episode if a blocked one was open.
        standing_ = true;
        episode_ = false;
      }
      break;
    }
  }
  verdict_.failing = true;
  if (!episode_) {
    episode_ = true;
    episode_t_ = t_s;
    anchor_ = robot;  // ends when it has moved from where it failed
    verdict_.first = true;
    verdict_.reason = text;
  }
  return verdict_;
}

}  // namespace edwa
