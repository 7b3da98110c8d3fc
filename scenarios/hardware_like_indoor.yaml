# scenarios/hardware_like.yaml flown indoors (a lab flight; the paper does not say where it flew): the same lemniscate,
# Simulink estimator on the Mambo's sensors, rotor drag and flapping, 10 % heavier plant with 10 %
# weaker rotors, one period of actuation delay; only the air differs. hardware_like.yaml has
# MIL-F-8785C *light* low-altitude turbulence (W20 = 15 kt: σu = σv = 1.52 m/s), an outdoor
# condition; here the air of a ventilated room (derivation below and in docs/design.md §11.3).
# The 20-seed statistics are scenarios/sweeps/hardware_like_indoor_seeds.yaml.
name: hardware_like_indoor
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
  # Indoor air by the ISO 7730:2005 draught model (Annex A; Fanger, Melikov, Hanzawa & Ring, "Air
  # turbulence and sensation of draught", 1988): draught rate DR = (34 − t)(v̄ − 0.05)^0.62
  # (0.37 v̄ Tu + 3.14) %, Tu = 100 σ/v̄ the turbulence intensity. An occupied lab of Category B
  # (DR < 20 %) at t = 22 °C with the standard's "normal" mixing-ventilation Tu = 40 % allows a mean
  # air speed up to v̄ = 0.18 m/s (DR = 19.7 %; the Danish building regulations' guidance to
  # DS/EN ISO 7730 tabulates the same 0.18 m/s at 22 °C). Taking that limit, the worst air a
  # comfortable room has:
  #   mean 0.18 m/s, horizontal (direction arbitrary: north, along the lemniscate's long axis);
  #   σ = Tu · v̄ = 0.072 m/s, the same on u, v, w (assumption: isotropic room turbulence; the
  #     standard's Tu is of the speed seen by an omnidirectional probe);
  #   Lw = 1 m, MIL-F-8785C's low-altitude Lw = h at the flight height h = 1 m (the floor bounds the
  #     vertical eddies as the ground does outdoors); Lu = Lv = 3 m, the order of a room's height
  #     and half a 6 m flight arena (assumption: room-scale eddies);
  #   the frozen field moves at the airspeed floor, 1 m/s (the mean wind is below it).
  # The quadrotor's own recirculation in a closed room is not modelled.
  mean: [0.18, 0.0, 0.0]     # m/s in I
  dryden:
    sigma: [0.072, 0.072, 0.072]   # [σu, σv, σw] m/s
    length_scale: [3.0, 3.0, 1.0]  # [Lu, Lv, Lw] m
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
