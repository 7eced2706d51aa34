# Where the electrical energy went (SgvSimulator::energyBreakdown; exact definitions in
# include/energy_dwa_local_planner/energy/energy_breakdown.hpp). J, since the simulator's last reset
# (in SgvPower and GetGroundTruth) or over one section (in MissionSection). The buckets
#   idle + copper + drivetrain + wheel_rolling + caster_rolling + braking + kinetic + residual
# add up to total_j; turning_j is a part of total_j that cuts across them.
bool itemised               # false under the `paper` power model: buckets 0, residual = total
float64 total_j             # electrical energy of both motors (= total_energy_j)
float64 idle_j              # the drives' idle draw, P_idle per motor while enabled
float64 copper_j            # winding loss R i^2
float64 drivetrain_j        # drivetrain friction (Coulomb + viscous) at the wheels
float64 wheel_rolling_j     # rolling resistance of the driven wheels (ODE contacts)
float64 caster_rolling_j    # rolling drag of the casters
float64 braking_j           # kinetic energy the motors braked away and could not return (no regen)
float64 kinetic_j           # change of the vehicle's kinetic energy (still in the motion)
float64 residual_j          # what the energy balance does not close (contact compliance, slip, integration)
float64 turning_j           # drawn beyond the same translational torque and speed on both wheels
float64 shaft_work_j        # the motors' mechanical work (not a bucket: split by the mechanical ones)
# Per motor (right, left): the buckets that belong to one motor.
float64 electrical_right_j
float64 electrical_left_j
float64 idle_right_j
float64 idle_left_j
float64 copper_right_j
float64 copper_left_j
float64 drivetrain_right_j
float64 drivetrain_left_j
float64 wheel_rolling_right_j
float64 wheel_rolling_left_j
float64 braking_right_j
float64 braking_left_j
float64 shaft_work_right_j
float64 shaft_work_left_j
