# The estimated inertial parameters of the loaded SGV (vehicle plus loads), held until the next
# load change (paper §V-B). Frame: base_link (P = middle of the wheel axis).
Header header
float64 mass_kg
float64 com_x_m
float64 com_y_m
float64 inertia_z_kgm2     # about the CoM
# Covariance of (mass_kg, com_x_m, com_y_m, inertia_z_kgm2), row-major 4 x 4.
float64[16] covariance
string method              # least_squares | mlp
uint32 sample_count
float64 window_s           # motion time the estimate is based on
float64 condition_number   # excitation measure of the regressor (lower is better)
bool com_x_identified      # false when the motion did not excite r_x (no turning yet)
uint8 quality
uint8 QUALITY_GOOD = 0     # trust it
uint8 QUALITY_WEAK = 1     # usable with care (large covariance or low excitation)
uint8 QUALITY_BAD = 2      # do not use: the planner falls back to the nominal SGV
string status              # one line for humans
