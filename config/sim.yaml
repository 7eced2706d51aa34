# config/sim.yaml: the ODE simulator (DESIGN.md §5). SI units. The vehicle itself, its losses and
# motors come from config/sgv.yaml; this file sets how it is simulated and sensed.

physics:
  step_s: 0.001                    # fixed 1 kHz physics step
  solver: step                     # dWorldStep (exact LCP); quickstep = dWorldQuickStep, whose rolling
                                   # friction once spun a braked wheel up (sim_params.hpp)
  solver_iterations: 20            # dWorldQuickStep iterations (used with solver: quickstep)
  contact_stiffness_n_per_m: 2.0e5 # per contact, equal for every wheel and caster (rigid chassis on
  contact_damping_n_s_per_m: 2.0e3 # equal supports: the static split of support_loads.hpp)
  wheel_friction_mu: 0.8           # polyurethane tread on painted concrete
  obstacle_friction_mu: 0.4        # vehicle against walls and obstacles (collisions)
  wheel_mass_kg: 1.0               # taken out of the vehicle's 82 kg, not added to it
  wheel_width_m: 0.05
  caster_radius_m: 0.04            # ball casters: frictionless supports plus rolling drag C_rr,c·N
                                   # against their direction of travel (config/sgv.yaml)
  wall_height_m: 1.0               # the map's occupied cells become boxes this tall

controller:
  type: asmc                       # asmc (the paper's adaptive sliding mode) or pi (per wheel)
  rate_hz: 50.0                    # the paper's 20 ms controller period
  command_timeout_s: 0.5           # a command older than this brings the vehicle to a controlled stop
  accel_limit_mps2: 1.0            # the reference follows commands at most this fast
  angular_accel_limit_rps2: 2.0
  max_speed_mps: 2.0               # m/s: a command faster than this is refused (as a motor driver's limit)
  max_turn_rate_rps: 4.0           # rad/s: likewise for the turn rate
  asmc:
    lambda_v: 2.0                  # 1/s: s = e + λ∫e
    lambda_w: 2.0
    k_v: 1000.0                    # N per m/s of s (≈ 7 rad/s bandwidth at 150 kg)
    k_w: 150.0                     # N·m per rad/s of s
    eta_v: 20.0                    # N, switching term, smoothed over the boundary layer
    eta_w: 5.0                     # N·m
    boundary_v: 0.05               # m/s
    boundary_w: 0.05               # rad/s
    gamma_mass: 200.0              # adaptation rates of θ = [m, m r_x, m r_y, I_P]
    gamma_moment: 20.0
    gamma_inertia: 20.0
    gamma_friction: 0.02           # and of the per-wheel viscous/Coulomb friction: slow, or the viscous
                                   # terms take up the load's mass on a ramp and overshoot (velocity_controller.hpp)
    traction_mu: 0.6               # traction control: |tau| <= mu N r per wheel, N from the estimated
                                   # load (0 = off); below the tread's 0.8, for weight transfer
  pi:
    kp_nm_s_per_rad: 5.0           # per wheel, N·m per rad/s of wheel-speed error
    ki_nm_per_rad: 10.0

sensors:
  noise: none                      # none | 1 | 2 | 3 | stress (DESIGN.md §6) on encoders and torques
  reference_wheel_speed_std_rps: 3.0  # std of wheel speed on a typical mission (σ = fraction × this)
  reference_torque_std_nm: 2.0        # std of wheel torque on a typical mission
  encoder_ticks_per_rev: 0         # 0: ideal angles; e.g. 4096 to quantise

lidar:                             # one 2-D scanner in the front bumper, below the load deck
  enabled: true
  x_m: 0.80                        # mount in base_link
  y_m: 0.0
  z_m: 0.20                        # height above the ground
  yaw_rad: 0.0
  fov_deg: 270.0
  rays: 181                        # 1.5° spacing
  range_min_m: 0.05
  range_max_m: 10.0                # ample for a local costmap; each metre costs ray-casting time
  rate_hz: 10.0
  noise_std_m: 0.01

seed: 1                            # same seed and inputs give bit-identical runs
