#include <mambosim/log/replay.h>

#include <cmath>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <mambosim/io/config_error.h>
#include <mambosim/io/number_format.h>
#include <mambosim/math/so3.h>

namespace mambosim {

namespace {

const char* kNeeds = "replay";
// After the take-off phase the flight software's take-off transient settles for this long.
constexpr double kSettle = 0.5;  // s

Eigen::MatrixXd GainOrOne(const FlightLog& log, const std::string& channel) {
  if (log.Has(channel)) return log.Channel(channel, kNeeds);
  return Eigen::MatrixXd::Ones(log.size(), 3);
}

// The first sample at which a held (zero-order-hold) log value differs from the one before.
bool Changed(const Eigen::MatrixXd& m, Eigen::Index k) { return k == 0 || (m.row(k) - m.row(k - 1)).cwiseAbs().maxCoeff() > 0.0; }

}  // namespace

CalibratedImu CalibrateImu(const FlightLog& log, double gravity) {
  const Eigen::MatrixXd& acc = log.Channel("sensors.accelerometer", kNeeds);
  const Eigen::MatrixXd& gyr = log.Channel("sensors.gyro", kNeeds);
  const Eigen::MatrixXd& acc_cal = log.Channel("calibration.accelerometer", kNeeds);
  const Eigen::MatrixXd& gyr_cal = log.Channel("calibration.gyro", kNeeds);
  const Eigen::MatrixXd acc_gain = GainOrOne(log, "calibration.accelerometer_gain");
  const Eigen::MatrixXd gyr_gain = GainOrOne(log, "calibration.gyro_gain");
  CalibratedImu out;
  out.accel_B.resize(log.size(), 3);
  out.gyro_B.resize(log.size(), 3);
  const Eigen::RowVector3d level(0.0, 0.0, -gravity);  // the calibration assumes a level floor
  for (Eigen::Index k = 0; k < log.size(); ++k) {
    const Eigen::RowVector3d acc_bias = acc_cal.row(k) - level;
    out.accel_B.row(k) = (acc.row(k) - acc_bias).cwiseQuotient(acc_gain.row(k));
    out.gyro_B.row(k) = (gyr.row(k) - gyr_cal.row(k)).cwiseQuotient(gyr_gain.row(k));
  }
  return out;
}

const ReplaySignal& ReplayResult::Signal(const std::string& name) const {
  for (const ReplaySignal& s : signals)
    if (s.name == name) return s;
  throw std::out_of_range("no replay signal " + name);
}

ReplayResult ReplayEstimator(const FlightLog& log, const EstimatorParams& estimator, const SensorSuiteParams& sensors,
                             const ReplayOptions& o) {
  const Eigen::Index n = log.size();
  const double ts = 1.0 / log.rate;
  const CalibratedImu imu = CalibrateImu(log, o.gravity);
  const Eigen::MatrixXd& sonar = log.Channel("sensors.sonar", kNeeds);
  const Eigen::MatrixXd& pressure = log.Channel("sensors.pressure", kNeeds);
  const Eigen::MatrixXd& flow = log.Channel("sensors.optical_flow", kNeeds);
  const Eigen::MatrixXd& p0 = log.Channel("calibration.pressure", kNeeds);
  const Eigen::MatrixXd& est_p = log.Channel("estimate.position", kNeeds);
  const Eigen::MatrixXd& est_v = log.Channel("estimate.velocity", kNeeds);
  const Eigen::MatrixXd& est_e = log.Channel("estimate.euler", kNeeds);

  ReplayResult r;
  r.t = log.t;
  if (o.compare_from >= 0.0) {
    r.compare_from = log.IndexAt(log.t[0] + o.compare_from);
  } else if (log.Has("flags.takeoff")) {
    const Eigen::MatrixXd& f = log.Channel("flags.takeoff", kNeeds);
    while (r.compare_from < n && f(r.compare_from, 0) > 0.5) ++r.compare_from;
    r.compare_from = log.IndexAt(log.t[std::min(r.compare_from, n - 1)] + kSettle);
  }
  if (r.compare_from >= n) throw ConfigError(log.file, 0, "flags.takeoff", "no sample after the take-off phase to compare");

  StateEstimator est(estimator, sensors, ts, o.gravity, o.ground_z);
  State x0;
  x0.p_I = est_p.row(0).transpose();
  x0.v_I = est_v.row(0).transpose();
  x0.q_IB = QuaternionFromEulerZyx(est_e(0, 0), est_e(0, 1), est_e(0, 2));
  x0.w_B = imu.gyro_B.row(0).transpose();
  est.Reset(x0);

  const char* names[] = {"x", "y", "z", "vx", "vy", "vz", "roll", "pitch", "yaw"};
  const char* units[] = {"m", "m", "m", "m/s", "m/s", "m/s", "rad", "rad", "rad"};
  for (int i = 0; i < 9; ++i) r.signals.push_back({names[i], units[i], Eigen::VectorXd(n), Eigen::VectorXd(n)});

  const double rho_g = o.air_density * o.gravity;
  double last_range = 0.0;
  bool have_range = false;
  Eigen::Index gate_open = 0;
  for (Eigen::Index k = 0; k < n; ++k) {
    SensorReadings s;
    s.gyro_B = imu.gyro_B.row(k).transpose();
    s.accel_B = imu.accel_B.row(k).transpose();
    s.gyro_valid = s.gyro_fresh = s.accel_valid = s.accel_fresh = true;
    if (k >= r.compare_from && std::abs(s.accel_B.norm() / o.gravity - 1.0) < estimator.accelerometer_gate) ++gate_open;
    // Sonar: a new echo when the held value changes; valid inside the sensor's range window.
    const double range = sonar(k, 0);
    s.sonar_range = range;
    s.sonar_valid = sensors.sonar.enabled && range >= sensors.sonar.min_range && range <= sensors.sonar.max_range;
    s.sonar_fresh = Changed(sonar, k);
    if (s.sonar_fresh && s.sonar_valid) {
      last_range = range;
      have_range = true;
      ++r.sonar_updates;
    }
    // Barometer: altitude above the start-up pressure.
    s.baro_altitude = (p0(k, 0) - pressure(k, 0)) / rho_g;
    s.baro_valid = sensors.barometer.enabled;
    s.baro_fresh = Changed(pressure, k);
    if (s.baro_valid && s.baro_fresh) ++r.baro_updates;
    // Optical flow: the log holds a body velocity; the estimator reads the line-of-sight rate
    // ω = −(e3 × v_B)/d − (w_B)_xy (sense/sensors.h), so it is turned back into one with the
    // last valid sonar range as d (the estimator multiplies by its own height estimate again).
    s.flow_valid = sensors.optical_flow.enabled && have_range && last_range >= sensors.optical_flow.min_height;
    s.flow_fresh = Changed(flow, k) && s.flow_valid;
    if (s.flow_valid) {
      const double d = last_range;
      s.flow_B = Vector2d(flow(k, 1) / d - s.gyro_B.x(), -flow(k, 0) / d - s.gyro_B.y());
      if (s.flow_fresh) ++r.flow_updates;
    }
    const State& x = est.Update(s);
    const Vector3d e = EulerZyxFromQuaternion(x.q_IB);
    const double replayed[9] = {x.p_I.x(), x.p_I.y(), x.p_I.z(), x.v_I.x(), x.v_I.y(), x.v_I.z(), e.x(), e.y(), e.z()};
    const double onboard[9] = {est_p(k, 0), est_p(k, 1), est_p(k, 2), est_v(k, 0), est_v(k, 1),
                               est_v(k, 2), est_e(k, 0), est_e(k, 1), est_e(k, 2)};
    for (int i = 0; i < 9; ++i) {
      r.signals[i].replayed[k] = replayed[i];
      r.signals[i].onboard[k] = onboard[i];
    }
  }
  const Eigen::Index m = n - r.compare_from;
  r.gate_open_fraction = static_cast<double>(gate_open) / static_cast<double>(m);
  for (ReplaySignal& s : r.signals) {
    Eigen::VectorXd d = (s.replayed - s.onboard).tail(m);
    // x and y are the integrated velocity in both estimators (nothing measures them): what one
    // take-off transient left differs, and only the drift from there on compares.
    s.offset_removed = s.name == "x" || s.name == "y";
    if (s.offset_removed) d.array() -= d[0];
    if (s.name == "roll" || s.name == "yaw")
      for (Eigen::Index i = 0; i < m; ++i) d[i] = WrapAngle(d[i]);
    s.rmse = std::sqrt(d.squaredNorm() / static_cast<double>(m));
    s.max_abs = d.cwiseAbs().maxCoeff();
    s.mean = d.mean();
  }
  return r;
}

std::string ReplayCsv(const ReplayResult& r) {
  std::string out = "t";
  for (const ReplaySignal& s : r.signals) out += fmt::format(",{0}_replayed,{0}_onboard", s.name);
  out += '\n';
  for (Eigen::Index k = 0; k < r.t.size(); ++k) {
    out += FormatShortestString(r.t[k]);
    for (const ReplaySignal& s : r.signals) out += "," + FormatShortestString(s.replayed[k]) + "," + FormatShortestString(s.onboard[k]);
    out += '\n';
  }
  return out;
}

std::string ReplayJson(const ReplayResult& r, const FlightLog& log) {
  nlohmann::ordered_json j;
  j["log"] = log.file;
  j["mapping"] = log.mapping;
  j["samples"] = r.t.size();
  j["compare_from_s"] = r.t[r.compare_from];
  j["accelerometer_gate_open_fraction"] = r.gate_open_fraction;
  j["sonar_updates"] = r.sonar_updates;
  j["flow_updates"] = r.flow_updates;
  j["baro_updates"] = r.baro_updates;
  nlohmann::ordered_json sig;
  for (const ReplaySignal& s : r.signals)
    sig[s.name] = {{"unit", s.unit}, {"rmse", s.rmse}, {"max_abs", s.max_abs}, {"mean", s.mean}, {"offset_removed", s.offset_removed}};
  j["signals"] = sig;
  return j.dump(2) + "\n";
}

}  // namespace mambosim
