# 1 m step east at t = 1 s from a 1 m hover.
name: step_y
duration: 20.0
vehicle: ../configs/vehicles/mambo.yaml
controller: ../configs/controllers/pid.yaml
reference:
  type: step
  position: [0.0, 0.0, -1.0]
  step: [0.0, 1.0, 0.0]
  step_time: 1.0
