# Electrical power of the SGV's two wheel motors (config/sgv.yaml power_model) and its battery.
Header header
float64 power_right_w      # drawn by the right motor now (negative = returned)
float64 power_left_w
float64 current_right_a    # motor current i = tau / K_t
float64 current_left_a
float64 energy_right_j     # since the last reset
float64 energy_left_j
float64 total_energy_j
float64 state_of_charge    # 0..1
float64 depth_of_discharge # 1 - state_of_charge
EnergyBreakdown breakdown  # where total_energy_j went, since the last reset
