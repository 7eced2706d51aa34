# One route section of a mission driven through the ROS stack (mission_node): what the SGV carried,
# what the estimator made of it, and what the section cost. Energies from the simulator's meter.
Header header
string world
string variant              # E0 | E | ... (the label given to mission_node)
string section
string from_station
string to_station
float64 total_mass_kg       # vehicle plus loads (ground truth)
float64 real_com_x_m        # CoM_g in base_link (ground truth)
float64 real_com_y_m
float64 est_mass_kg         # the first /load_estimate of the section (0 if none)
float64 est_com_x_m
float64 est_com_y_m
float64 time_s              # sim time from the goal to the result
float64 distance_m          # ground-truth path length
float64 route_length_m      # the scenario's waypoint polyline
float64 energy_j            # both motors
float64 energy_right_j
float64 energy_left_j
EnergyBreakdown breakdown   # where energy_j went over the section (the simulator's ground truth)
float64 dod_end             # battery depth of discharge at the section's end
float64 peak_v_mps          # max |v|, |omega| over the section: ground truth (every physics step),
float64 peak_omega_rps      # odometry, and the commands (sgv/get_ground_truth's peaks)
float64 peak_odom_v_mps
float64 peak_odom_omega_rps
float64 peak_command_v_mps
float64 peak_command_omega_rps
int32 collisions
bool success
string reason               # why it failed ('' on success)
