# The paper's benchmark lemniscate on a hardware-like Mambo (docs/design.md §11): the controller
# sees only the Simulink estimator's estimate from the Mambo's sensors (configs/estimators/
# simulink.yaml, every value with its source), the plant is 10 % heavier with 10 % weaker rotors
# than the controller believes, and each motor command reaches the motors one control period late.
# Compare with scenarios/paper_lemniscate.yaml (the same flight in a perfect world); the 20-seed
# statistics are scenarios/sweeps/hardware_like_seeds.yaml.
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
plant_mismatch:
  mass: 1.1                  # the plant is 10 % heavier than the controller believes
  thrust: 0.9                # and its rotors give 10 % less thrust per ω²
actuator:
  delay_steps: 1             # one control period (5 ms) from command to motors
