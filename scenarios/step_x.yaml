# 1 m step north at t = 1 s from a 1 m hover: what the Simulink PID is tuned for.
name: step_x
duration: 20.0
vehicle: ../configs/vehicles/mambo.yaml
controller: ../configs/controllers/pid.yaml
reference:
  type: step
  position: [0.0, 0.0, -1.0]
  step: [1.0, 0.0, 0.0]
  step_time: 1.0
