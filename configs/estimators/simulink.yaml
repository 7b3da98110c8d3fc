# The MathWorks minidrone flight software's estimator on the Mambo's sensors (docs/design.md §11).
# Every value says where it comes from: "MathWorks" = the Simulink Support Package for Parrot
# Minidrones' published model parameters (sensorsVars.m / estimatorVars.m of the parrotMinidrone
# projects), a datasheet, or a stated assumption. White noise is given as a density: 1σ per sample
# = noise_density · √rate. All delays are in control periods (5 ms).
type: simulink
# Complementary filter weight 0.001 per 200 Hz sample (MathWorks gyroAngleUpdateAccWeight): τ = 5 s.
attitude_time_constant: 5.0         # s
accelerometer_gate: 0.002           # | |f|/g − 1 | above it: no attitude correction (MathWorks gyroAngleUpdateAccThreshold)
mocap_yaw_time_constant: 0.5        # s (assumption; used only with mocap.enabled)
# Unmodelled acceleration error the Kalman filter allows for (assumption): the complementary
# filter's tilt error in accelerating flight (g · δθ, δθ ~ 0.2° → 0.03 m/s², correlated over ~5 s).
process_noise_density: 0.1          # (m/s²)/√Hz
baro_bias_sigma: 0.1                # m, prior of the barometer's start-up zeroing error (assumption)
seed: 1
# The flight software's start-up calibration (docs/design.md §13.3; the Rolling Spider's
# rsedu_control.c: 400 loops, 2 s, at rest, motors stopped): the sensors' `bias` below is their
# turn-on bias, which it removes. What it leaves on the accelerometer is the floor's tilt, taken
# from the example flight: its calibrated hover specific force has a mean of (−0.192, −0.032) m/s²
# in x, y, which a floor tilted (roll −0.19°, pitch +1.12°) at calibration leaves
# (−g sin θ, g sin φ cos θ). Printed by `mambosim vibration` (docs/hardware.md §3).
calibration: {enabled: true, samples: 400, floor_roll_deg: -0.19, floor_pitch_deg: 1.12}
gyro:
  rate: 200.0                       # Hz, the flight software's IMU rate (MathWorks: 200 Hz)
  # MathWorks: measured 1σ per 200 Hz sample 6.5e-4 … 7.2e-4 rad/s → 7e-4/√200 (MPU-6050 datasheet:
  # 0.005 °/s/√Hz = 8.7e-5 rad/s/√Hz).
  noise_density: 5.0e-5             # (rad/s)/√Hz
  # Turn-on bias, removed by the start-up calibration below: the Rolling Spider's (its example
  # flight's sensorCal, docs/hardware.md §3; the same MPU-6050 family). What is left is the
  # calibration's own noise (5e-5 √200/√400 = 3.5e-5 rad/s) and the walk.
  bias: [-0.0345, -0.00075, -0.0074]  # rad/s
  bias_random_walk: 2.0e-5          # (rad/s)/√s (assumption, consumer MEMS gyro)
  range: 10.0                       # rad/s (MathWorks gyroLimits)
  resolution: 5.32e-4               # rad/s, 16 bit over ±1000 °/s (MPU-6050 datasheet, 32.8 LSB/(°/s))
  delay_steps: 1                    # MathWorks sensorDelay: one 200 Hz sample for all sensor data
  # In flight the rotors shake the IMU: a band around 65 Hz fitted by `mambosim vibration` to the
  # Rolling Spider example flight's hover (docs/hardware.md §4; the Mambo's rotors and motors are
  # its predecessor's), growing with ω²: σ at the hover speed 1896 rad/s of that 68 g vehicle.
  vibration: {sigma: [0.005303, 0.004918, 0.01795], frequency: 64.77, bandwidth: 19.84, reference_speed: 1896.3}
accelerometer:
  rate: 200.0                       # Hz
  # MathWorks: measured 1σ per 200 Hz sample 0.0153 … 0.0216 m/s² → 0.018/√200.
  noise_density: 1.3e-3             # (m/s²)/√Hz
  # Turn-on bias, removed by the calibration: the Rolling Spider's (sensorCal − (0, 0, −g)).
  bias: [0.398, -0.008, 0.265]      # m/s²
  bias_random_walk: 1.0e-4          # (m/s²)/√s (assumption)
  range: 50.0                       # m/s² (MathWorks accLimits)
  resolution: 2.4e-3                # m/s², 16 bit over ±8 g (MPU-6050 datasheet, 4096 LSB/g)
  delay_steps: 1                    # MathWorks sensorDelay
  # The in-flight vibration (a band around 72 Hz, σ 0.6–2.3 m/s² in the log's hover), as the gyro's.
  vibration: {sigma: [0.7883, 0.5825, 2.255], frequency: 71.65, bandwidth: 4.867, reference_speed: 1896.3}
sonar:
  rate: 25.0                        # Hz (assumption: a 4 m echo takes 23 ms, so ≤ ~40 Hz)
  noise_density: 2.0e-3             # m/√Hz → 1 cm 1σ per sample (assumption)
  min_range: 0.44                   # m (MathWorks altSensorMin)
  max_range: 4.0                    # m (assumption, typical 40 kHz ultrasonic ranger)
  max_tilt_deg: 20.0                # beyond it the echo is lost (assumption, half-width of the beam)
  dropout_probability: 0.02         # per sample (assumption)
  resolution: 0.005                 # m (assumption)
  delay_steps: 1
optical_flow:
  rate: 60.0                        # Hz, the Mambo's 60 fps downward camera
  # Assumption: 160 px over ~64° is 7 mrad per pixel, 0.42 rad/s per pixel per frame at 60 fps;
  # block matching to ~1/10 pixel gives 0.04 rad/s 1σ per sample → 0.04/√60.
  noise_density: 5.2e-3             # (rad/s)/√Hz
  min_height: 0.4                   # m (MathWorks opticalFlowZMax = −0.4 m)
  max_flow: 5.0                     # rad/s (assumption: beyond, matching fails)
  delay_steps: 4                    # one 60 fps frame plus processing, 20 ms (assumption)
barometer:
  rate: 50.0                        # Hz (assumption)
  noise_density: 0.0141             # m/√Hz → 0.1 m 1σ per sample (BMP280-class datasheet: 1.3 Pa RMS)
  bias: 0.0                         # m, zeroed on the ground at start-up
  bias_random_walk: 0.01            # m/√s (assumption: thermal drift, ~5 cm over 25 s)
  resolution: 0.013                 # m (BMP280 datasheet: 0.16 Pa)
  delay_steps: 1
mocap:
  enabled: false                    # lab motion capture, off on the bare vehicle
  rate: 100.0                       # Hz
  position_noise_density: 5.0e-5    # m/√Hz → 0.5 mm 1σ per sample (assumption, Vicon/OptiTrack class)
  attitude_noise_density: 2.0e-4    # rad/√Hz → 2 mrad 1σ per sample (assumption)
  delay_steps: 2                    # 10 ms (assumption)
