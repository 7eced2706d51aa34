// SpeedProfiler: the best speed profile along a given path (issue 12, the energy floor), by
// dynamic programming over (path sample, speed level).
//
// Along the path the SGV's state is its path speed q̇ (m/s on drives, rad/s on turns on the spot,
// see PathSample). Between two samples q̇ goes from level a to level b with a constant q̈, so the
// step lasts dt = 2 dq / (a + b) and every quantity inside it is known in closed form; the step's
// energy is the power model's power integrated over it (3-point Gauss-Legendre in time), with
// the motor torques from the core's inverse dynamics (eq. 6 + resistance: KineticModel::inverse)
// and the power from PowerModel::motorPowerW (idle power, copper loss, no regeneration: a motor
// whose power would be negative draws nothing). A step is admissible when at its ends and
// quadrature points v ≤ max_vel_x, |ω| ≤ max_vel_theta, |v̇| ≤ acc_lim_x, |ω̇| ≤ acc_lim_theta
// and both motor torques stay within the torque limit. The profile starts and ends at rest and
// stands still at every stop sample. Objective: the least energy, or the least time.
//
// Exact for the discretised problem; against the continuous optimum along the same path it errs
// by the speed grid (a profile between grid levels is not representable, so the DP's optimum lies
// above the continuous one) and by the quadrature (power with clipping at 0 is only piecewise
// smooth). Both shrink with the grid (tests and energy_floor --convergence show by how much).
#pragma once

#include <string>
#include <vector>

#include "energy_dwa_local_planner/dynamics/kinetic_model.hpp"
#include "energy_dwa_local_planner/energy/power_model.hpp"
#include "energy_dwa_local_planner/floor/floor_path.hpp"

namespace edwa {

struct PlannerParams;

// The limits the profile keeps: the planner's (config/planner.yaml) and the motors' torque.
struct MotionLimits {
  double max_vel_x_mps = 0.8;
  double max_vel_theta_rps = 1.0;
  double acc_lim_x_mps2 = 1.0;
  double acc_lim_theta_rps2 = 2.0;
  double torque_limit_nm = 20.0;

  static MotionLimits from(const PlannerParams& planner, const MotorParams& motor);
  // Throws InvalidInput naming `prefix`.<field> unless every limit is finite and > 0.
  void validate(const std::string& prefix = "floor.limits") const;
  // The fastest steady path speed on a drive of curvature κ: min(max_vel_x, max_vel_theta / |κ|).
  double driveSpeedLimit(double kappa_per_m) const;
};

struct ProfileParams {
  int speed_levels = 80;  // levels of q̇ above 0: 0.01 m/s steps at max_vel_x 0.8 m/s
  void validate(const std::string& prefix = "floor.profile") const;
};

enum class ProfileObjective { kEnergy, kTime };
const char* toString(ProfileObjective objective);

struct SpeedProfile {
  bool feasible = false;
  std::string reason;            // why not, when not feasible
  std::vector<double> qdot;      // path speed at each sample (m/s on drives, rad/s on turns)
  std::vector<double> t_s;       // time at each sample, from the start
  std::vector<double> energy_j;  // energy drawn up to each sample
  double max_torque_nm = 0.0;    // largest |motor torque| along the profile
  double energyJ() const { return energy_j.empty() ? 0.0 : energy_j.back(); }
  double timeS() const { return t_s.empty() ? 0.0 : t_s.back(); }
};

class SpeedProfiler {
 public:
  SpeedProfiler(const KineticModel& model, const PowerModel& power, const MotionLimits& limits,
                const ProfileParams& params);

  SpeedProfile solve(const std::vector<PathSample>& path, ProfileObjective objective) const;

  // One step from sample `from` at path speed a to sample `to` (to.dq > 0) at path speed b.
  struct Step {
    bool ok = false;
    double energy_j = 0.0;
    double time_s = 0.0;
    double max_torque_nm = 0.0;
  };
  Step step(const PathSample& from, const PathSample& to, double a, double b) const;

  // Power both motors draw in steady motion at u (no acceleration); +inf beyond the torque limit.
  double steadyPowerW(const BodyVelocity& u) const;

  const KineticModel& model() const { return model_; }
  const PowerModel& power() const { return power_; }
  const MotionLimits& limits() const { return limits_; }
  const ProfileParams& params() const { return params_; }

 private:
  double unit(const PathSample& s) const;  // q̇ per speed level at sample s
  KineticModel model_;
  PowerModel power_;
  MotionLimits limits_;
  ProfileParams params_;
};

}  // namespace edwa
