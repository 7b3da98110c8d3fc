# Test sweep for `mambosim stats --paired` (tests/stats_crosscheck.py): the PID and TG-ELQR on the
# same 60 sensor-noise samples (common random numbers) of a short x step, so the paired Wilcoxon
# test takes its normal approximation (n > 50); cvode_steps (an integer) has tied differences.
name: paired_noise
scenario: ../../scenarios/step_x.yaml
overrides:
  duration: 3
grid:
  controller: [pid, tgelqr]
random:
  samples: 60
  seed: 20261223
  parameters:
    sensor.position_noise: {uniform: [0.0, 0.01]}    # m, 1σ
    sensor.rate_noise: {uniform: [0.0, 0.05]}        # rad/s, 1σ
    sensor.seed: {integer: [1, 1000000]}             # noise realisation
