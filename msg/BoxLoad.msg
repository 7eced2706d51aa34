# One rigid box on the SGV's load deck (config/sgv.yaml conventions, SI units).
# x_m, y_m: box centre relative to P (base_link origin, middle of the wheel axis);
# z_m: height of the box centre above the deck; 0 = standing on the deck (height_m/2), as over LCM
# and in a scenario file that leaves it out (SgvConfig::resolveLoad).
# preset: optional name of a load preset of config/sgv.yaml (e.g. table5_container); when set,
# mass and size default to the preset's wherever they are 0 here; without a preset they must be set.
string preset
float64 mass_kg
float64 length_m
float64 width_m
float64 height_m
float64 x_m
float64 y_m
float64 z_m
