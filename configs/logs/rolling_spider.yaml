# The RollingSpiderEdu toolbox's flight logs (Parrot and MIT, MIT licence; tests/data/rolling_spider/
# holds its example flight) onto mambosim's channels (docs/design.md §13). The flight software
# (Simulink's Drone_Compensator, run at 200 Hz by the toolbox's rsedu_control.c) logs its root
# outports as a "structure with time" rt_yout: one entry per port, named by its block. Facts used
# below are from the toolbox's rsedu_control.c (which ports hold which HAL readings, the start-up
# calibration, the motor signs) and parameters_estimationcontrol.m / mdl_quadrotor.m (gains).
name: rolling_spider
source: RollingSpiderEdu MIT_MatlabToolbox, Drone_Compensator log (rt_yout)
rate: 200                     # Hz, the control loop (quadEDT.sampletime = 0.005 s)
time: {signal: time, unit: s}
sensors:
  # The HAL's SI readings as rsedu_control.c hands them to the model (in->HAL_acc_SI, HAL_gyro_SI,
  # HAL_ultrasound_SI.altitude, HAL_pressure_SI.pressure), passed through to the ports ddxb … prsb.
  # The body axes are FRD as mambosim's: at rest the accelerometer reads (0, 0, −g) plus its bias.
  accelerometer: {signals: [ddxb, ddyb, ddzb], unit: m/s^2}
  gyro: {signals: [pa, qa, ra], unit: rad/s}
  sonar: {signal: altitude_sonarb, unit: m}          # range along z_B; the HAL holds it between echoes (~24 Hz)
  pressure: {signal: prsb, unit: Pa}
  # The flow module's output times opticalFlowToVelocity_gain = 20 is a velocity in m/s (the
  # estimator's measurement); the log holds the last frame's value (~29 Hz).
  optical_flow: {signal: opticalFlow_datout, columns: [0, 1], scale: 20, unit: m/s}
calibration:
  # sensorCal: the running mean of calibCycles = 400 loops (2 s) at rest with the motors stopped,
  # before the log starts; the model subtracts it (the accelerometer's assuming a level floor,
  # [0 0 g] added back) and divides by the IMU gains (quadEDT.IMUaccel_gain, IMUgyro_gain).
  accelerometer: {signal: sensordataCalib_datout, columns: [0, 1, 2], unit: m/s^2}
  gyro: {signal: sensordataCalib_datout, columns: [3, 4, 5], unit: rad/s}
  pressure: {signal: sensordataCalib_datout, columns: [6], unit: Pa}
  accelerometer_gain: {value: [1.00596, 1.00383, 0.99454]}
  gyro_gain: {value: [0.99861, 1.00644, 0.99997]}
estimate:
  position: {signals: [X, Y, Z], unit: m}
  velocity: {signals: [dx, dy, dz], unit: m/s}
  euler: {signals: [roll, pitch, yaw], unit: rad}
  body_rates: {signals: [pb, qb, rb], unit: rad/s}
commands:
  # motors_refout carries each rotor's spin direction as a sign (Motordirections1 = [1 −1 1 −1]);
  # the HAL is sent |refout| (rsedu_control.c, with POWERGAIN 100 %). The rotor order is mambosim's
  # (1 front-left, 2 front-right, 3 rear-right, 4 rear-left): the toolbox's Ts2Q rows give τ_y ∝
  # −(T1 + T2 − T3 − T4) and τ_x ∝ −(T1 − T2 − T3 + T4) for thrusts signed negative up.
  motors: {signal: motors_refout, columns: [0, 1, 2, 3], scale: [1, -1, 1, -1], unit: command}
reference:
  position: {signal: pose_refout, columns: [0, 1, 2], unit: m}
  yaw: {signal: pose_refout, columns: [3], unit: rad}
flags:
  takeoff: {signal: takeoff_flagout}
