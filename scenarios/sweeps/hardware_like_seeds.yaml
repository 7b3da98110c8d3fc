# The paper's hardware result in simulation: scenarios/hardware_like.yaml flown by the PID, TG-ELQR
# and TG-ELQR with integral action, each on the same 20 sensor-noise realisations (common random
# numbers). 3 × 20 = 60 runs; scripts/hardware_stats.py turns summary.csv into means ± std.
#
#   mambosim sweep scenarios/sweeps/hardware_like_seeds.yaml --out sweeps/hardware_like_seeds
name: hardware_like_seeds
scenario: ../hardware_like.yaml
grid:
  controller: [pid, tgelqr, tgelqr_integral]
  estimator.seed: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20]
