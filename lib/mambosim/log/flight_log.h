#pragma once
/// A flight log in mambosim's terms (docs/design.md §13): the raw signals of a log file
/// (log/signals.h) mapped, by a mapping file, onto named channels in SI units and mambosim's frames
/// (I NED, B FRD; docs/design.md §1): sensors, the onboard calibration, the onboard estimate, motor
/// commands, the reference and flags. configs/logs/rolling_spider.yaml maps the RollingSpiderEdu
/// toolbox's flight logs.
///
/// A mapping file (its keys: VisitLogMapping, tabled in docs/hardware.md):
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

#include <cstddef>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include <mambosim/schema/archive.h>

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

/// The units a channel of `unit_kind` may be given in, as the docs list them ("rad/s, deg/s").
std::string LogUnitNames(const std::string& unit_kind);
/// SI per `unit` of `unit_kind` (deg/s: π/180), or 0 when the kind has no such unit.
double LogUnitFactor(const std::string& unit_kind, const std::string& unit);

/// One channel as a mapping file writes it: exactly one of signal, signals and value.
struct LogChannelMapping {
  std::string signal;                // the signal whose columns the channel takes
  std::vector<long long> columns;    // its columns (empty: 0..width−1)
  std::vector<std::string> signals;  // or one one-column signal per column
  std::vector<double> value;         // or a constant, one per column
  std::vector<double> scale;         // one per column (empty: 1)
  std::string unit;                  // empty: none (allowed for unit kind "none" only)
  double unit_factor = 1.0;          // SI per unit
  int line = 0;                      // the line naming signal or value
  std::vector<int> signal_lines;     // the line of each of signals
};

/// A channel's keys, declared once; `spec.width` 0 documents a channel of any width.
template <class A>
void VisitLogChannel(A& a, LogChannelMapping& c, const LogChannelSpec& spec) {
  const std::size_t w = static_cast<std::size_t>(spec.width);
  a.String("signal", c.signal, false, {"", "the log's signal whose columns the channel takes"});
  a.Strings("signals", c.signals, w, false, {"", "or one-column signals, one per column of the channel"});
  a.Integers("columns", c.columns, w, 0, 1 << 20, false,
             {"", "the signal's columns, one per column of the channel; default 0, 1, …"});
  a.NumberOrNumbers("value", c.value, w, kAnyNumber, false,
                    {"", "or a constant: one number for every column, or one per column"});
  a.NumberOrNumbers("scale", c.scale, w, kAnyNumber, false,
                    {"", "multiplies the file's values before the unit converts them (signs, axis flips); "
                         "one number or one per column; default 1"});
  a.String("unit", c.unit, false,
           {"", "the unit the file's values are in, one of the channel's (above); unitless channels need none"});
  c.line = a.Line(c.value.empty() ? "signal" : "value");
  c.signal_lines.clear();
  for (std::size_t i = 0; i < c.signals.size(); ++i) c.signal_lines.push_back(a.Line("signals", i));
  a.Check(!c.signal.empty() + !c.signals.empty() + !c.value.empty() == 1, "",
          "expected exactly one of signal, signals or value");
  a.Check(c.columns.empty() || c.signals.empty(), "columns", "not with signals (each is one column)");
  a.Check(c.columns.empty() || c.value.empty(), "columns", "not with value");
  if (!spec.unit_kind) return;
  const std::string kind = spec.unit_kind, units = LogUnitNames(kind);
  if (!c.unit.empty()) {
    c.unit_factor = LogUnitFactor(kind, c.unit);
    a.Check(c.unit_factor != 0.0, "unit", "unknown " + kind + " unit '" + c.unit + "' (known: " + units + ")");
  } else {
    a.Check(kind == "none", "", "needs a unit (" + kind + " in: " + units + ")");
  }
}

/// A mapping file as written: its name, the log's rate and the channels it names, in the order
/// of LogChannelSpecs.
struct LogMapping {
  std::string name, source;
  double rate = 0.0;  // Hz
  std::vector<std::pair<const LogChannelSpec*, LogChannelMapping>> channels;
};

/// Every key of a mapping file, declared once: name, source, rate, then each channel of
/// LogChannelSpecs (time at the root and required, the others under their group: sensors.gyro).
template <class A>
void VisitLogMapping(A& a, LogMapping& m) {
  a.String("name", m.name, false, {"", "the mapping's name"});
  a.String("source", m.source, false, {"", "free text: where the logs come from"});
  a.Number("rate", m.rate, kPositive, true, {"Hz", "the log's nominal sample rate, checked against its time stamps"});
  const auto channel = [&m](auto& g, const LogChannelSpec& spec, const char* key, bool required) {
    const std::string units = std::string(spec.unit_kind) == "none" ? "unitless" : LogUnitNames(spec.unit_kind);
    const std::string doc =
        std::to_string(spec.width) + (spec.width == 1 ? " column" : " columns") + " (" + units + "): " + spec.meaning;
    LogChannelMapping c;
    bool named = false;
    g.Section(
        key, c,
        [&named, &spec](auto& s, LogChannelMapping& x) {
          named = true;
          VisitLogChannel(s, x, spec);
        },
        required, {"", doc.c_str()});
    if (named) m.channels.emplace_back(&spec, std::move(c));
  };
  const std::vector<LogChannelSpec>& specs = LogChannelSpecs();
  channel(a, specs.front(), specs.front().name, true);
  for (std::size_t i = 1; i < specs.size();) {
    const std::string group = std::string(specs[i].name).substr(0, std::string(specs[i].name).find('.'));
    std::size_t end = i;
    std::string names;
    for (; end < specs.size() && std::string(specs[end].name).rfind(group + ".", 0) == 0; ++end)
      names += (names.empty() ? "" : ", ") + std::string(specs[end].name + group.size() + 1);
    const std::string doc = "channels " + names;
    a.Section(
        group.c_str(), m,
        [&](auto& g, LogMapping&) {
          for (std::size_t k = i; k < end; ++k) channel(g, specs[k], specs[k].name + group.size() + 1, false);
        },
        false, {"", doc.c_str()});
    i = end;
  }
}

/// The keys of a mapping file and its channels, as Markdown tables (docs/hardware.md).
std::string LogMappingReference();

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
