#pragma once
/// Estimator replay (docs/design.md §13.2): a flight log's raw sensor streams, calibrated with the
/// log's own start-up calibration as its flight software does, fed through mambosim's estimator
/// (lib/mambosim/sense/estimator.h) sample by sample, and compared with the onboard estimate the
/// log holds, signal by signal.

#include <string>
#include <vector>

#include <Eigen/Core>

#include <mambosim/log/flight_log.h>
#include <mambosim/sense/estimator.h>
#include <mambosim/sense/sensors.h>

namespace mambosim {

struct ReplayOptions {
  double gravity = 9.81;        // m/s², the flight software's g (quadEDT: quad.g)
  // Barometric altitude from pressure, h = (p0 − p)/(ρ g): the flight software's prsToAlt_gain
  // = quad.g · quadEDT.airDensity with ρ = 1.225 kg/m³.
  double air_density = 1.225;   // kg/m³
  double ground_z = 0.0;        // m (NED), the floor the estimator measures altitude from
  // Metrics from this time on; negative: 0.5 s after the end of the take-off phase
  // (flags.takeoff), or the start without that flag.
  double compare_from = -1.0;   // s
};

/// The calibrated inertial readings of a log (every sample): what the flight software's estimator
/// reads after subtracting the start-up calibration and dividing by the IMU gains.
struct CalibratedImu {
  Eigen::MatrixXd accel_B;   // m/s², samples × 3
  Eigen::MatrixXd gyro_B;    // rad/s, samples × 3
};
/// (raw − bias) / gain, the bias being the start-up means with the accelerometer's assumed level
/// reading (0, 0, −g) taken out (calibration.accelerometer + g e3), gains 1 when not mapped.
CalibratedImu CalibrateImu(const FlightLog& log, double gravity);

struct ReplaySignal {
  std::string name;  // "z", "roll", ...
  std::string unit;
  Eigen::VectorXd replayed, onboard;
  double rmse = 0.0, max_abs = 0.0, mean = 0.0;  // of replayed − onboard over the compared window
  bool offset_removed = false;  // the difference at the window's start taken out (x, y: integrated, unmeasured)
};

struct ReplayResult {
  Eigen::VectorXd t;  // s
  Eigen::Index compare_from = 0;  // first compared sample
  std::vector<ReplaySignal> signals;  // x y z vx vy vz roll pitch yaw
  double gate_open_fraction = 0.0;  // of compared samples, the accelerometer attitude gate open
  int sonar_updates = 0, flow_updates = 0, baro_updates = 0;
  const ReplaySignal& Signal(const std::string& name) const;
};

/// Replay `log` through a StateEstimator with `estimator` and `sensors` (their gates, noise and
/// rates; the sensor suite's min/max range and flow height say which readings are valid), starting
/// from the onboard estimate's first sample. Needs the sensors, the calibration and the estimate
/// channels (ConfigError naming the missing one).
ReplayResult ReplayEstimator(const FlightLog& log, const EstimatorParams& estimator, const SensorSuiteParams& sensors,
                             const ReplayOptions& options = {});

/// replay.csv: t and, per signal, its replayed and onboard values.
std::string ReplayCsv(const ReplayResult& r);
/// replay.json: the metrics of every signal, the window and the update counts.
std::string ReplayJson(const ReplayResult& r, const FlightLog& log);

}  // namespace mambosim
