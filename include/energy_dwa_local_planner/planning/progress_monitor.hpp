// ProgressMonitor: decides, cycle by cycle, when a host must report that the planner cannot make
// progress, so the failure is visible instead of hidden behind "valid" zero commands. Shared by
// the nav_core plugin (computeVelocityCommands returns false, and move_base's
// controller_patience and recovery behaviours take over, as with dwa_local_planner) and
// planner_node (it aborts its MoveBase goal after no_valid_patience_s of failing).
//
// Failing, this cycle:
//   - no admissible trajectory (every candidate collides, cannot stop in time, or is excluded by
//     min_vel_trans / min_vel_theta), or no plan in the local window: at once, as dwa_local_planner;
//     the next cycle with an admissible one is not;
//   - standing still away from the goal: the command is below trans_stopped_vel and
//     theta_stopped_vel while the robot has not moved oscillation_reset_dist nor turned
//     oscillation_reset_angle for longer than standstill_patience_s. From then on every cycle
//     fails, whatever the command (a crawl that alternates with standing would otherwise keep
//     move_base's controller_patience from ever running out), until the robot moves that far or a
//     new goal comes (reset()). After a retry (retry(): move_base ran a recovery behaviour, which
//     may have cleared what blocked the way) a command that moves is passed on again; standing
//     still still fails at once, so that move_base goes on through its recoveries to its abort
//     (a valid command would restart them).
// An episode of failure starts with its first failing cycle (`first`: log `reason` then, once)
// and ends when the robot makes progress again, at a new goal, at a retry, or when the host has
// not called for longer than kNewSessionS (move_base gave up, or ran a long recovery).
// No ROS; times are seconds on any monotonic clock (sim time in the hosts). update() allocates
// only when an episode starts (the reason's text).
#pragma once

#include <string>

#include "energy_dwa_local_planner/common/pose2d.hpp"
#include "energy_dwa_local_planner/planning/dwa_planner.hpp"
#include "energy_dwa_local_planner/planning/planner_params.hpp"

namespace edwa {

struct ProgressVerdict {
  bool failing = false;  // report a failure this cycle
  bool first = false;    // the first failure of this episode: log `reason`
  bool resumed = false;  // progress again after a failure episode (worth one line in the log)
  std::string reason;    // why the episode failed (with its figures), while it lasts
};

class ProgressMonitor {
 public:
  static constexpr double kNewSessionS = 1.0;  // a longer gap between calls starts afresh

  explicit ProgressMonitor(const PlannerParams& params) : params_(params) {}
  void reconfigure(const PlannerParams& params) { params_ = params; }
  void reset();  // a new goal
  // A recovery behaviour ran: commands that move are passed on again (see above).
  void retry();

  // One planning cycle at t_s for the robot at `robot`, `goal_distance_m` from its goal, with
  // the planner's result over `candidates` rollouts.
  const ProgressVerdict& update(double t_s, const Pose2D& robot, double goal_distance_m, const PlanningResult& result,
                                int candidates);
  const ProgressVerdict& verdict() const { return verdict_; }
  double lastProgressS() const { return progress_t_; }  // when the robot last made progress
  double episodeStartS() const { return episode_t_; }   // when the last failure episode began

 private:
  PlannerParams params_;
  ProgressVerdict verdict_;
  bool started_ = false;
  double last_t_ = 0.0;
  double progress_t_ = 0.0;  // when the robot last made progress (or the session started)
  Pose2D anchor_;            // where it was then
  bool episode_ = false;     // a failure episode is open
  bool standing_ = false;    // ... because the robot stands (sticky until progress)
  bool retried_ = false;     // a recovery ran since: moving commands pass
  double episode_t_ = 0.0;
};

}  // namespace edwa
