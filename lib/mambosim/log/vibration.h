#pragma once
/// In-flight vibration of a log's inertial sensors (docs/design.md §13.4): the hover windows of a
/// flight, the power spectral density of each axis there, and the band statistics that
/// VibrationParams (sense/sensors.h) is fitted to: the variance, centre and width of the band above
/// the flight's motion.

#include <vector>

#include <Eigen/Core>

#include <mambosim/log/flight_log.h>
#include <mambosim/sense/sensors.h>

namespace mambosim {

/// A time window [start, end) in s.
struct TimeWindow {
  double start = 0.0, end = 0.0;
};

/// Where the vehicle hovers: every stretch of constant position and yaw reference, from `settle`
/// seconds after the reference (or the take-off phase) last changed, at least `min_length` long.
std::vector<TimeWindow> HoverWindows(const FlightLog& log, double settle = 1.5, double min_length = 1.0);

/// One-sided power spectral density by Welch's method (Hann windows of `segment` samples, half
/// overlapping, mean removed per segment): frequencies 0 … fs/2 and the density, unit²/Hz.
struct Psd {
  Eigen::VectorXd f, density;
};
Psd WelchPsd(const Eigen::VectorXd& x, double fs, int segment = 256);

/// A band's statistics from a density: the variance ∫ P df over [f_lo, f_hi], its centre ∫ f P / ∫ P
/// and its width 2 √(∫ (f − centre)² P / ∫ P).
struct BandStats {
  double sigma = 0.0, centre = 0.0, width = 0.0;  // unit, Hz, Hz
};
BandStats Band(const Psd& psd, double f_lo, double f_hi);

/// The lowest frequency counted as vibration: the flight's motion (attitude loops, ≲ 10 Hz) lies below.
inline constexpr double kVibrationBandLow = 40.0;  // Hz

/// Per sensor and axis, the band stats over the windows (samples concatenated per window, the
/// densities averaged weighted by window length), with the mean rotor speed there.
struct VibrationStats {
  BandStats accel[3], gyro[3];
  Psd accel_psd[3], gyro_psd[3];  // the densities the stats are of
  double rotor_speed = 0.0;  // rad/s, mean of the commanded speeds √(k·cmd)
  double seconds = 0.0;      // s of hover used
};
/// From raw (uncalibrated: a constant bias does not change a band above 0 Hz) log readings.
VibrationStats LogVibration(const FlightLog& log, const std::vector<TimeWindow>& windows, double command_to_speed_sq);
/// From matrices of readings (samples × 3) at `rate`, for simulated readings.
void AxisBands(const Eigen::MatrixXd& readings, double rate, BandStats out[3], Psd psd[3]);

/// The sensor suite's readings in a still hover (level, at rest, every rotor at `rotor_speed`) for
/// `seconds`, at the control period ts, and their band stats: what the simulator's sensors give
/// where the log's hover windows were measured.
VibrationStats SimulatedHoverVibration(const SensorSuiteParams& sensors, double ts, double gravity, double seconds,
                                       double rotor_speed);

/// What a log's start-up calibration left on the accelerometer (docs/design.md §13.3): the mean
/// calibrated specific force over the hover windows and the floor tilt that leaves it. Hovering, a
/// quadrotor's accelerometer reads the thrust along −z_B and nothing along x_B, y_B (rotor drag
/// aside, ~0.01 m/s² at the log's 0.1 m/s), so a mean there is a residual bias; calibrated on a
/// floor of roll φ and pitch θ it is (−g sin θ, g sin φ cos θ) (StartupCalibration, sense/sensors.h),
/// whose inverse gives floor_tilt = (φ, θ).
struct CalibrationResidual {
  Eigen::Vector3d hover_mean = Eigen::Vector3d::Zero();  // m/s², calibrated f_B averaged over the windows
  Eigen::Vector2d floor_tilt = Eigen::Vector2d::Zero();  // rad, (roll, pitch)
};
CalibrationResidual HoverCalibrationResidual(const FlightLog& log, const std::vector<TimeWindow>& windows, double gravity);

/// VibrationParams whose resonance, sampled at fs, has in the band above kVibrationBandLow the
/// stats' σ on each axis and their variance-weighted centre and width (one shape per sensor), at
/// reference_speed = the stats' rotor speed.
VibrationParams FitVibration(const BandStats stats[3], double rotor_speed, double fs);

}  // namespace mambosim
