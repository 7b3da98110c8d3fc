# ThreadSanitizer sweep (scripts/test-tsan): the minimum-snap waypoint mission flown by the PID and
# TG-ELQR at two plant masses, on two threads. All four runs fly one WaypointReference object (its
# plan solved once), one set of thrust-feasibility samples and, from the second run, one
# ReferenceSamples.
name: tsan_waypoints_mass
scenario: ../../scenarios/waypoints_minsnap.yaml
overrides:
  duration: 4          # s: the first two legs
grid:
  controller: [pid, tgelqr]
  vehicle.mass: [0.063, 0.070]
