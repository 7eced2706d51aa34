#include "energy_dwa_local_planner/energy/energy_breakdown.hpp"

namespace edwa {

namespace {
WheelPair minus(const WheelPair& a, const WheelPair& b) { return {a.right - b.right, a.left - b.left}; }
}  // namespace

double EnergyBreakdown::namedSumJ() const {
  return idle_j.sum() + copper_j.sum() + drivetrain_j.sum() + wheel_rolling_j.sum() + caster_rolling_j +
         braking_j.sum() + kinetic_j;
}

EnergyBreakdown EnergyBreakdown::operator-(const EnergyBreakdown& e) const {
  EnergyBreakdown d;
  d.itemised = itemised && e.itemised;
  d.electrical_j = minus(electrical_j, e.electrical_j);
  d.idle_j = minus(idle_j, e.idle_j);
  d.copper_j = minus(copper_j, e.copper_j);
  d.braking_j = minus(braking_j, e.braking_j);
  d.shaft_work_j = minus(shaft_work_j, e.shaft_work_j);
  d.drivetrain_j = minus(drivetrain_j, e.drivetrain_j);
  d.wheel_rolling_j = minus(wheel_rolling_j, e.wheel_rolling_j);
  d.caster_rolling_j = caster_rolling_j - e.caster_rolling_j;
  d.kinetic_j = kinetic_j - e.kinetic_j;
  d.residual_j = residual_j - e.residual_j;
  d.turning_j = turning_j - e.turning_j;
  d.total_j = total_j - e.total_j;
  return d;
}

void addMotorStep(const PowerModel& model, const WheelPair& torque_nm, const WheelPair& speed_rps,
                  const WheelPair& drawn_w, double dt_s, EnergyBreakdown& b) {
  // Turning: what was drawn beyond the common-mode (translational) torque and speed on both wheels.
  const double common = model.motorPowerW(0.5 * (torque_nm.right + torque_nm.left), 0.5 * (speed_rps.right + speed_rps.left));
  b.turning_j += (drawn_w.right + drawn_w.left - 2.0 * common) * dt_s;
  if (!b.itemised) return;
  const auto add = [dt_s](const MotorPowerParts& p, double drawn, double& idle, double& copper, double& shaft, double& braking) {
    idle += p.idle_w * dt_s;
    copper += p.copper_w * dt_s;
    shaft += p.shaft_w * dt_s;
    const double raw = p.rawW();
    if (raw < 0.0) braking += (drawn - raw) * dt_s;  // clipped: (1 − η_regen)|p| not returned
  };
  add(model.motorPowerParts(torque_nm.right, speed_rps.right), drawn_w.right, b.idle_j.right, b.copper_j.right,
      b.shaft_work_j.right, b.braking_j.right);
  add(model.motorPowerParts(torque_nm.left, speed_rps.left), drawn_w.left, b.idle_j.left, b.copper_j.left,
      b.shaft_work_j.left, b.braking_j.left);
}

}  // namespace edwa
