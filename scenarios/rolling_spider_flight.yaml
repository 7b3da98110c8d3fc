# The Rolling Spider of the RollingSpiderEdu example flight (tests/data/rolling_spider/) in
# mambosim: its published parameters (configs/vehicles/rolling_spider.yaml), the Simulink PID, and
# its flight software's estimator on its sensors (configs/estimators/rolling_spider.yaml). Hovering
# at the log's first set point, 1.1 m. `mambosim replay` replays the log through this scenario's
# estimator (docs/hardware.md).
name: rolling_spider_flight
duration: 18.0
vehicle: ../configs/vehicles/rolling_spider.yaml
controller: ../configs/controllers/pid.yaml
reference:
  type: hover
  position: [0.0, 0.0, -1.1]   # m
  yaw_deg: 0.0
initial_state:
  mode: on_reference
estimator: ../configs/estimators/rolling_spider.yaml
