# The sweep-throughput benchmark (docs/performance.md): 200 paper_lemniscate
# TG-ELQR runs with a random plant mass, the controller designed for each run's mass. Measure on
# one core, e.g.
#   taskset -c 1 build/release/apps/mambosim/mambosim sweep bench/sweep_throughput.yaml --jobs 1 --out /tmp/tp
#   valgrind --tool=callgrind build/release/apps/mambosim/mambosim sweep bench/sweep_throughput.yaml --jobs 1 ...
name: sweep_throughput
scenario: ../scenarios/paper_lemniscate.yaml
grid:
  controller: [tgelqr]
random:
  samples: 200
  seed: 14
  parameters:
    vehicle.mass: {uniform: [0.055, 0.075]}   # kg
