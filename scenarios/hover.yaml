# Hover at 1 m altitude (NED: z = −1 m).
name: hover
duration: 10.0            # s
vehicle: ../configs/vehicles/mambo.yaml
controller: ../configs/controllers/pid.yaml
reference:
  type: hover
  position: [0.0, 0.0, -1.0]   # m
  yaw_deg: 0.0
