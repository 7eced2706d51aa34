# config/sgv.yaml: the physical description of the SGV, its loads, motors and battery.
# SI units throughout (m, kg, s, rad, N·m, A, V, W). Body frame = base_link (REP-103), origin at
# P, the middle of the wheel axis. Each value says where it comes from: the paper (Tables 4-5,
# §III) or, where the paper is silent, our rationale. Read by every part of the package.

default_vehicle: table4_sgv

vehicles:
  table4_sgv:                 # the SGV of paper Table 4 (Appendix C)
    mass_kg: 82.0
    inertia_z_kgm2: 5.5       # about its own CoM
    com_x_m: -0.04            # CoM_i w.r.t. P: (-4 ± 1, -2 ± 1) cm
    com_y_m: -0.02
    com_height_m: 0.19        # not given: middle of the chassis box (0.07-0.30 m above ground)
    wheel_radius_m: 0.10
    half_track_m: 0.38        # b, each wheel's distance to P
    body_length_m: 1.65       # chassis box, centred on P
    body_width_m: 0.76
    body_height_m: 0.23
    deck_height_m: 0.30       # not given: 0.07 m ground clearance + 0.23 m body
    casters:                  # not given: four swivel casters near the corners, the usual layout
      - {x_m: 0.65, y_m: 0.28}    # of a platform SGV with a centre drive axle
      - {x_m: 0.65, y_m: -0.28}
      - {x_m: -0.65, y_m: 0.28}
      - {x_m: -0.65, y_m: -0.28}

  table2_sgv:                 # Table 2's simulation: the same SGV with CoM_i at P
    base: table4_sgv
    com_x_m: 0.0
    com_y_m: 0.0

  fig4_open_loop:             # §III open-loop check (Figs 4-5): m_g 150 kg, I_zg 6 kg·m², b 0.4 m,
    base: table4_sgv          # r 0.1 m, CoM_g x 0.1 m (y is varied by the demo: 0, +0.1, -0.1)
    mass_kg: 150.0
    inertia_z_kgm2: 6.0
    com_x_m: 0.1
    com_y_m: 0.0
    half_track_m: 0.4

load_presets:
  table5_container:           # the storage container of paper Table 5; CoM at the box centre
    mass_kg: 18.5
    length_m: 0.30
    width_m: 0.21
    height_m: 0.18

# Losses eq. 6 leaves out (DESIGN.md §4.3). Rolling loss per support = C_rr × its static normal
# load (equal-stiffness plate, see support_loads.hpp); drivetrain friction per wheel.
resistance:
  gravity_mps2: 9.81
  wheel_rolling_coeff: 0.02     # polyurethane tread on painted concrete: 0.01-0.03
  caster_rolling_coeff: 0.03    # small swivel casters roll harder than the drive wheels
  viscous_nm_s_per_rad: 0.05    # gearbox and bearings, at the wheel: 0.3 N·m at 0.6 m/s
  coulomb_nm: 0.2               # gearbox breakaway at the wheel, ~1 % of the 20 N·m rating
  wheel_speed_smoothing_rps: 0.05   # sgn smoothing: friction reaches 95 % of its value by 5 mm/s
  caster_speed_smoothing_mps: 0.005

motor:                          # per wheel, gearbox included (values seen at the wheel)
  torque_limit_nm: 20.0         # the paper's torque range, ±20 N·m (Table 1 notes)
  torque_constant_nm_per_a: 1.0 # K_t: a 24 V gear motor, ~0.05 N·m/A × 20:1 gear
  winding_resistance_ohm: 0.3   # R of such a motor and its leads
  idle_power_w: 10.0            # drive electronics and holding current per motor while enabled
  regen_efficiency: 0.0         # no regeneration (typical SGV drives dump braking energy)
  paper_voltage_v: 24.0         # V_M of eq. 11 for the `paper` power model

power_model: dc_motor           # `dc_motor` (physical, default) or `paper` (eqs 10-12)

battery:                        # sized so one Table 3 attempt (~285 kJ) is ~14 % DoD, as measured
  nominal_voltage_v: 24.0
  capacity_ah: 24.0
  initial_soc: 1.0
