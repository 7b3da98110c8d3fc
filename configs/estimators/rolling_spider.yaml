# The Rolling Spider's flight software estimator (RollingSpiderEdu toolbox, Drone_Compensator) as
# mambosim's simulink estimator takes it (docs/design.md §11.2, §13). The MathWorks minidrone
# estimator (configs/estimators/simulink.yaml) descends from this one; the values here are the
# toolbox's: "params" = parameters_estimationcontrol.m / mdl_quadrotor.m (compiled into
# rsedu_control.c's parameter block), "complimentaryfilter.m" its attitude filter, "log" = measured
# on the example flight (tests/data/rolling_spider/, docs/hardware.md).
type: simulink
# complimentaryfilter.m: gyroAngleUpdate_acc_weight = 0.001 per 200 Hz sample (τ = 5 s) inside the
# gate (1 ∓ gyroAngleUpdate_acc_threshold) g, threshold 0.002.
attitude_time_constant: 5.0         # s
accelerometer_gate: 0.002
# FIR_IMUaccel (params: designfilt lowpassfir, order 5, cutoff 0.1) on the accelerometer.
accelerometer_prefilter: true
# The flight software's Kalman filters are fixed-gain, designed for its assumed sensor noise
# (params quadEDT.noiseSensed_var = diag([0.3 0.3 0.5 0.002 0.002 0.002 0.001 50]) in SI units):
# accelerometer σ = √0.5 = 0.71 m/s² per 200 Hz sample (z), gyro √0.002 = 0.045 rad/s, sonar
# √0.001 = 3.2 cm, pressure √50 = 7.1 Pa; velocity process noise Q = 0.09, measurement R = 5
# (params estimParams.pos.kfvelo). Below, densities = σ/√rate where taken from there.
process_noise_density: 0.1          # (m/s²)/√Hz (mambosim's default; the toolbox has no equivalent)
baro_bias_sigma: 0.1                # m (unused: the barometer is off below)
seed: 1
ground_z: 0.0                       # m, the floor
floor_reset_height: 0.046           # m, params pInitialization.X0 = [−0.046, 0], outlierBelowFloor 0
min_height_for_acceleration: 0.4    # m, params DeactivateAccelerationIfOFisnot = −0.4
gyro:
  rate: 200.0                       # Hz
  # At rest: the MPU-6050's 5e-5 (as configs/estimators/simulink.yaml); in flight the vibration
  # below adds what the log shows (the flight software's noiseSensed_var, σ = √0.002 = 0.045 rad/s,
  # lumps both). Fitted by `mambosim vibration` to the example flight's hover (docs/hardware.md).
  noise_density: 5.0e-5             # (rad/s)/√Hz
  vibration: {sigma: [0.005303, 0.004918, 0.01795], frequency: 64.77, bandwidth: 19.84, reference_speed: 1896.3}
  range: 34.9                       # rad/s (±2000 °/s, the MPU-6050's widest range; assumption)
  delay_steps: 0                    # the log's raw readings are those of the same loop
accelerometer:
  rate: 200.0                       # Hz
  # At rest 1.3e-3 (as configs/estimators/simulink.yaml); the in-flight vibration (a band around
  # 72 Hz, σ 0.6–2.3 m/s²) fitted to the log's hover; noiseSensed_var's σ = √0.5 = 0.71 m/s² lumps both.
  noise_density: 1.3e-3             # (m/s²)/√Hz
  vibration: {sigma: [0.7883, 0.5825, 2.255], frequency: 71.65, bandwidth: 4.867, reference_speed: 1896.3}
  delay_steps: 0
sonar:
  rate: 24.0                        # Hz (log: 425 new readings in 18 s)
  noise_density: 6.5e-3             # m/√Hz: √0.001/√24 (params noiseSensed_var)
  min_range: 0.44                   # m, params quadEDT.altSenor_min
  max_range: 4.0                    # m (assumption, as configs/estimators/simulink.yaml)
  max_tilt_deg: 20.0                # (assumption, as configs/estimators/simulink.yaml)
  delay_steps: 0
optical_flow:
  rate: 29.0                        # Hz (log: 524 new readings in 18 s)
  noise_density: 5.2e-3             # (rad/s)/√Hz (as configs/estimators/simulink.yaml)
  min_height: 0.4                   # m, params minHeightforOF = −0.4
  max_flow: 7.0                     # rad/s, params estimParams.pos.of_pq_max
  delay_steps: 0
barometer:
  # The toolbox's altitude filter fuses the sonar alone; the pressure only flags outliers
  # (params deltaPrsToCurrent_threshold 0.8 m against a cheby2 low-passed altitude).
  enabled: false
