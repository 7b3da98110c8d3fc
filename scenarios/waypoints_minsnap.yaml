# A realistic indoor Mambo mission: 7 waypoints (5 distinct interior ones) over about 2.2 × 1.5 m,
# altitude 0.75–1.5 m, with heading changes, flown as a minimum-snap trajectory (docs/design.md §6).
# Times come from the allocation rule (docs/configuration.md "Waypoint references"): rest-to-rest trapezoid times
# for max_speed / max_acceleration, then one common stretch so the binding limit is met exactly.
name: waypoints_minsnap
duration: 14.0               # s: 11.9 s of mission, then hold at the last waypoint
vehicle: ../configs/vehicles/mambo.yaml
controller: ../configs/controllers/tgelqr.yaml
reference:
  type: waypoints
  waypoints:                 # m, NED (z = −altitude)
    - [0.0, 0.0, -1.0]
    - [1.0, 0.0, -1.2]
    - [1.6, 0.8, -1.5]
    - [0.8, 1.5, -1.4]
    - [0.0, 1.2, -0.75]
    - [-0.3, 0.4, -0.85]
    - [0.0, 0.0, -1.0]
  yaw_deg: [0, 0, 90, 180, -135, -45, 0]
  max_speed: 1.0             # m/s
  max_acceleration: 1.0      # m/s²
initial_state:
  mode: on_reference
