#pragma once
/// A flight log in mambosim's terms (docs/design.md §13): the raw signals of a log file
/// (log/signals.h) mapped, by a mapping file, onto named channels in SI units and mambosim's frames
/// (I NED, B FRD; docs/design.md §1): sensors, the onboard calibration, the onboard estimate, motor
/// commands, the reference and flags. configs/logs/rolling_spider.yaml maps the RollingSpiderEdu
/// toolbox's flight logs.
///
/// A mapping file:
///   name: rolling_spider
///   time: {signal: time, unit: s}
///   sensors:
///     accelerometer: {signals: [ddxb, ddyb, ddzb], unit: m/s^2}
///     optical_flow: {signal: opticalFlow_datout, columns: [0, 1], scale: 20, unit: m/s}
///   commands:
///     motors: {signal: motors_refout, columns: [0, 1, 2, 3], scale: [1, -1, 1, -1], unit: command}
///   calibration:
///     accelerometer_gain: {value: [1.00596, 1.00383, 0.99454]}
/// Each channel takes its columns from one signal (`signal`, `columns` default 0..width−1), from
/// one-column signals (`signals`), or is a constant (`value`); `scale` (a number or one per column,
/// default 1) multiplies the file's values before the unit converts them: signs and axis flips
/// (frames) go there. Every channel is optional; what a command needs and lacks is an error then.

#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace mambosim {

/// One channel a mapping may define: its dotted name, its width and the kind of unit it takes.
struct LogChannelSpec {
  const char* name;   // "sensors.accelerometer"
  int width;
  const char* unit_kind;  // "length", "velocity", "acceleration", "angle", "rate", "pressure", "time", "command", "none"
  const char* meaning;
};

/// Every channel a mapping file may name (the schema), in the order the docs list them.
const std::vector<LogChannelSpec>& LogChannelSpecs();

struct FlightLog {
  std::string file;      // the log file
  std::string mapping;   // the mapping file
  std::string name;      // the mapping's name
  double rate = 0.0;     // Hz, the mapping's nominal sample rate (checked against the time stamps)
  Eigen::VectorXd t;     // s, strictly increasing
  std::map<std::string, Eigen::MatrixXd> channels;  // samples × width, SI

  Eigen::Index size() const { return t.size(); }
  bool Has(const std::string& channel) const { return channels.count(channel) != 0; }
  /// The channel, or a ConfigError naming the mapping file: "maps no 'sensors.gyro' (needed by WHAT)".
  const Eigen::MatrixXd& Channel(const std::string& channel, const std::string& needed_by) const;
  /// The first sample at or after time `t0` (size() if none).
  Eigen::Index IndexAt(double t0) const;
};

/// Read `log_path` (MAT v5 or CSV) through the mapping file `mapping_path`. Every error is a
/// ConfigError: a mapping key unknown or malformed (mapping file, line, key), a signal the log
/// does not have (naming it, with the mapping's file, line and key), a signal whose length is not
/// the time's, a NaN or infinite value (the signal, the sample and its time), time not strictly
/// increasing or off the mapping's rate. Nothing is half-read: either the whole log or an error.
FlightLog LoadFlightLog(const std::string& log_path, const std::string& mapping_path);

}  // namespace mambosim
