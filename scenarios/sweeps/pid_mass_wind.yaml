# PID robustness on the paper's lemniscate: plant mass × steady wind (the controller keeps its
# nominal 0.063 kg model), each grid point flown with the same 8 seeded sensor-noise samples
# (common random numbers: grid points are compared on equal noise). 2 × 2 × 8 = 32 runs.
#
#   mambosim sweep scenarios/sweeps/pid_mass_wind.yaml --out sweeps/pid_mass_wind
name: pid_mass_wind
scenario: ../paper_lemniscate.yaml
controller: pid
overrides:
  controller.model.mass: 0.063          # kg: the controller's model stays nominal
  disturbance.drag_coefficient: 0.02    # N/(m/s): linear body drag, so wind pushes the vehicle
grid:
  vehicle.mass: [0.063, 0.070]          # kg: nominal, +11 % payload
  disturbance.wind: [[0, 0, 0], [2, 0, 0]]   # m/s in I (NED): calm, 2 m/s from the south
random:
  samples: 8
  seed: 20240611
  parameters:
    sensor.position_noise: {uniform: [0.0, 0.01]}    # m, 1σ
    sensor.velocity_noise: {uniform: [0.0, 0.05]}    # m/s, 1σ
    sensor.attitude_noise: {uniform: [0.0, 0.005]}   # rad, 1σ
    sensor.rate_noise: {uniform: [0.0, 0.02]}        # rad/s, 1σ
    sensor.seed: {integer: [1, 1000000]}             # noise realisation
