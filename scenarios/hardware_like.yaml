# The paper's benchmark lemniscate on a hardware-like Mambo (docs/design.md §11): the controller
# sees only the Simulink estimator's estimate from the Mambo's sensors (configs/estimators/
# simulink.yaml, every value with its source; their in-flight vibration and start-up calibration
# measured on a real Rolling Spider flight, docs/hardware.md §7), in light turbulence, with rotor drag and blade
# flapping; the plant is 10 % heavier with 10 % weaker rotors than the controller believes, and
# each motor command reaches the motors one control period late. Compare with
# scenarios/paper_lemniscate.yaml (the same flight in a perfect world); the 20-seed statistics are
# scenarios/sweeps/hardware_like_seeds.yaml.
name: hardware_like
duration: 25.0
vehicle: ../configs/vehicles/mambo.yaml
controller: ../configs/controllers/pid.yaml
reference:
  type: lemniscate
  center: [0.0, 0.0, -1.0]   # (x, y, z0), m
  amplitude: 1.5             # A, m
  frequency: 0.5             # ω, rad/s
  z_amplitude: 0.3           # Az, m
  z_frequency: 0.6           # ωz, rad/s
initial_state:
  mode: on_reference
estimator: ../configs/estimators/simulink.yaml
wind:
  dryden:
    # MIL-F-8785C light turbulence at low altitude: W20 = 15 kt = 7.72 m/s, so σw = 0.1 W20 =
    # 0.77 m/s and, at the standard's lowest height (10 ft; the lemniscate's 1 m is clamped to it),
    # σu = σv = σw/(0.177 + 0.000823 h)^0.4 = 1.52 m/s, Lu = Lv = 23.1 m, Lw = 3.05 m; the frozen
    # field moves at the default airspeed floor of 1 m/s (no mean wind).
    wind_speed_20ft: 7.72
    height: 1.0
    seed: 1
aerodynamics:                # the Mambo's coefficients derived from its rotor geometry (docs/design.md §11)
  rotor_drag: 6.96e-7        # k_d, kg/rad
  inflow_drag: 8.35e-6       # k_z, kg/rad
  flapping: 8.08e-9          # k_flap, kg·m/rad
  body_drag: 1.48e-3         # c_D, kg/m
plant_mismatch:
  mass: 1.1                  # the plant is 10 % heavier than the controller believes
  thrust: 0.9                # and its rotors give 10 % less thrust per ω²
actuator:
  delay_steps: 1             # one control period (5 ms) from command to motors
