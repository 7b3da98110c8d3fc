# ThreadSanitizer sweep (scripts/test-tsan): the take-off lemniscate flown by the PID and TG-ELQR
# at two plant masses, on two threads. The runs of one mass share one take-off reference object
# and its flight (a heavier vehicle rests deeper, so each mass rises from its own start), their
# thrust-feasibility samples and, from the second run of a reference, its ReferenceSamples.
name: tsan_takeoff_mass
scenario: ../../scenarios/takeoff_lemniscate.yaml
overrides:
  duration: 6          # s: the 3 s take-off and 3 s of the lemniscate
  metrics.start: 3
grid:
  controller: [pid, tgelqr]
  vehicle.mass: [0.063, 0.070]
