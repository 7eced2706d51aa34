# The load set on the SGV changed (a station, or a set-loads call). The estimator uses it only as
# a trigger to re-identify the load; it does not read the loads.
Header header
string section             # the route section that starts with this load set ('' if none)
BoxLoad[] loads
float64 total_mass_kg      # vehicle plus loads
