#include <mambosim/log/flight_log.h>

#include <cmath>
#include <optional>

#include <fmt/format.h>

#include <mambosim/io/config_error.h>
#include <mambosim/io/file_archive.h>
#include <mambosim/io/number_format.h>
#include <mambosim/io/yaml.h>
#include <mambosim/log/signals.h>

namespace mambosim {

const std::vector<LogChannelSpec>& LogChannelSpecs() {
  static const std::vector<LogChannelSpec> specs = {
      {"time", 1, "time", "sample time stamps"},
      {"sensors.accelerometer", 3, "acceleration", "raw specific force in B (FRD; level at rest: (0, 0, −g) plus bias)"},
      {"sensors.gyro", 3, "rate", "raw angular rate in B (FRD)"},
      {"sensors.sonar", 1, "length", "downward range (through the tilt)"},
      {"sensors.pressure", 1, "pressure", "static pressure"},
      {"sensors.optical_flow", 2, "velocity", "horizontal velocity in B from the downward camera"},
      {"calibration.accelerometer", 3, "acceleration", "start-up average of the accelerometer at rest"},
      {"calibration.gyro", 3, "rate", "start-up average of the gyro at rest"},
      {"calibration.pressure", 1, "pressure", "start-up average of the pressure"},
      {"calibration.accelerometer_gain", 3, "none", "accelerometer scale factors (calibrated = (raw − bias) / gain)"},
      {"calibration.gyro_gain", 3, "none", "gyro scale factors"},
      {"estimate.position", 3, "length", "onboard estimate of p_I (NED)"},
      {"estimate.velocity", 3, "velocity", "onboard estimate of v_I (NED)"},
      {"estimate.euler", 3, "angle", "onboard estimate of roll, pitch, yaw (ZYX)"},
      {"estimate.body_rates", 3, "rate", "onboard (filtered, calibrated) w_B"},
      {"commands.motors", 4, "command", "motor commands (0…500, positive; rotor order FL, FR, RR, RL)"},
      {"reference.position", 3, "length", "position reference (NED)"},
      {"reference.yaw", 1, "angle", "yaw reference"},
      {"flags.takeoff", 1, "none", "1 while the flight software's take-off phase runs"},
  };
  return specs;
}

namespace {

struct Unit {
  const char* kind;
  const char* name;
  double factor;  // SI per unit
};
constexpr Unit kUnits[] = {
    {"time", "s", 1.0},          {"time", "ms", 1e-3},
    {"length", "m", 1.0},        {"length", "cm", 1e-2},       {"length", "mm", 1e-3},
    {"velocity", "m/s", 1.0},    {"velocity", "cm/s", 1e-2},
    {"acceleration", "m/s^2", 1.0}, {"acceleration", "g0", 9.80665},
    {"angle", "rad", 1.0},       {"angle", "deg", M_PI / 180.0},
    {"rate", "rad/s", 1.0},      {"rate", "deg/s", M_PI / 180.0},
    {"pressure", "Pa", 1.0},     {"pressure", "hPa", 100.0},   {"pressure", "mbar", 100.0},
    {"command", "command", 1.0},
    {"none", "1", 1.0},
};

// Where a channel's columns come from, with the mapping's position for errors.
struct Source {
  std::string signal;      // empty for a constant
  Eigen::Index column = 0;
  int line = 0;            // the line naming the signal
  std::string key;         // its dotted key
  double scale = 1.0;
  double constant = 0.0;
};

struct ChannelMap {
  const LogChannelSpec* spec;
  std::vector<Source> sources;  // one per column
  double unit = 1.0;
};

std::string Where(const std::string& mapping, const Source& s) { return fmt::format("{}:{}: {}", mapping, s.line, s.key); }

/// The columns of the channel `spec` as `c` maps them (VisitLogChannel checked its shape).
ChannelMap Sources(const LogChannelSpec& spec, const LogChannelMapping& c) {
  ChannelMap m{&spec, {}, c.unit_factor};
  const std::string key = spec.name;
  for (std::size_t i = 0; i < static_cast<std::size_t>(spec.width); ++i) {
    Source s;
    if (!c.signal.empty()) {
      s = {c.signal, c.columns.empty() ? static_cast<Eigen::Index>(i) : static_cast<Eigen::Index>(c.columns[i]), c.line,
           key + ".signal"};
    } else if (!c.signals.empty()) {
      s = {c.signals[i], 0, c.signal_lines[i], fmt::format("{}.signals[{}]", key, i)};
    } else {
      s.line = c.line;
      s.key = key + ".value";
      s.constant = c.value[i];
    }
    if (!c.scale.empty()) s.scale = c.scale[i];
    m.sources.push_back(std::move(s));
  }
  return m;
}

}  // namespace

std::string LogUnitNames(const std::string& unit_kind) {
  std::string out;
  for (const Unit& u : kUnits)
    if (unit_kind == u.kind) out += (out.empty() ? "" : ", ") + std::string(u.name);
  return out;
}

double LogUnitFactor(const std::string& unit_kind, const std::string& unit) {
  for (const Unit& u : kUnits)
    if (unit_kind == u.kind && unit == u.name) return u.factor;
  return 0.0;
}

std::string LogMappingReference() {
  std::vector<FileDocumenter::Row> rows, channel_rows;
  LogMapping m;
  FileDocumenter d(rows, "");
  VisitLogMapping(d, m);
  // The mapping's own keys and its channels; a channel's keys are one table for all of them.
  std::vector<FileDocumenter::Row> top;
  for (const FileDocumenter::Row& row : rows) {
    bool in_channel = false;
    for (const LogChannelSpec& s : LogChannelSpecs()) in_channel |= row.key.rfind(std::string(s.name) + ".", 0) == 0;
    if (!in_channel) top.push_back(row);
  }
  LogChannelMapping c;
  FileDocumenter channel(channel_rows, "");
  VisitLogChannel(channel, c, LogChannelSpec{"CHANNEL", 0, nullptr, ""});
  return "<!-- Generated from the mapping file's visit functions (LogMappingReference,\n"
         "     lib/mambosim/log/flight_log.cpp). MAMBOSIM_WRITE_DOCS=1 build/release/tests/test_log rewrites\n"
         "     this part, and that test fails when it and the declarations differ. Do not edit it by hand. -->\n\n"
         "### Every key of a mapping file\n\n"
         "The mapping's keys in the order they are read, each channel with its width, the units it may be\n"
         "given in and its meaning (frames: B is FRD, I is NED). Every channel but `time` is optional; a\n"
         "command that needs one the mapping lacks says so. An error names the mapping's file, line and\n"
         "key: a bad value as it is read, then an unknown key, a missing one, and a relation between keys.\n\n" +
         FileKeyTable(top) +
         "\nEach channel above takes exactly one of `signal`, `signals` and `value`; its keys:\n\n" +
         FileKeyTable(channel_rows) + "\n";
}

const Eigen::MatrixXd& FlightLog::Channel(const std::string& channel, const std::string& needed_by) const {
  const auto it = channels.find(channel);
  if (it == channels.end()) throw ConfigError(mapping, 0, channel, fmt::format("the mapping has no '{}' ({} needs it)", channel, needed_by));
  return it->second;
}

Eigen::Index FlightLog::IndexAt(double t0) const {
  Eigen::Index i = 0;
  while (i < t.size() && t[i] < t0) ++i;
  return i;
}

FlightLog LoadFlightLog(const std::string& log_path, const std::string& mapping_path) {
  const yaml::Reader r(mapping_path);
  const yaml::Node root = r.LoadFile();
  LogMapping mapping;
  FileReader a(r, root, "");
  VisitLogMapping(a, mapping);
  a.Finish();
  FlightLog log;
  log.file = log_path;
  log.mapping = mapping_path;
  log.name = mapping.name;
  log.rate = mapping.rate;
  std::vector<ChannelMap> maps;  // time first
  for (const auto& [spec, c] : mapping.channels) maps.push_back(Sources(*spec, c));

  // Every signal named exists, has as many samples as the time, and holds only finite values.
  const SignalTable table = ReadLogSignals(log_path);
  Eigen::Index n = -1;
  for (const ChannelMap& c : maps) {
    Eigen::MatrixXd out(0, c.spec->width);
    for (std::size_t i = 0; i < c.sources.size(); ++i) {
      const Source& s = c.sources[i];
      if (s.signal.empty()) continue;
      const LogSignal* sig = table.Find(s.signal);
      if (sig == nullptr)
        throw ConfigError(mapping_path, s.line, s.key, fmt::format("no signal '{}' in {} (it has: {})", s.signal, log_path, table.Names()));
      if (s.column >= sig->values.cols())
        throw ConfigError(mapping_path, s.line, s.key,
                          fmt::format("signal '{}' has {} column(s), no column {}", s.signal, sig->values.cols(), s.column));
      if (n < 0) n = sig->values.rows();
      if (sig->values.rows() != n)
        throw ConfigError(log_path, 0, s.signal,
                          fmt::format("{} samples where time has {} (mapped at {})", sig->values.rows(), n, Where(mapping_path, s)));
      for (Eigen::Index k = 0; k < n; ++k)
        if (!std::isfinite(sig->values(k, s.column)))
          throw ConfigError(log_path, 0, s.signal,
                            fmt::format("{} at sample {} (column {}; mapped at {})", FormatShortestString(sig->values(k, s.column)), k,
                                        s.column, Where(mapping_path, s)));
    }
  }
  if (n < 2) throw ConfigError(log_path, 0, "time", "fewer than 2 samples");
  for (const ChannelMap& c : maps) {
    Eigen::MatrixXd out(n, c.spec->width);
    for (std::size_t i = 0; i < c.sources.size(); ++i) {
      const Source& s = c.sources[i];
      const Eigen::Index col = static_cast<Eigen::Index>(i);
      if (s.signal.empty())
        out.col(col).setConstant(s.constant * s.scale * c.unit);
      else
        out.col(col) = table.Find(s.signal)->values.col(s.column) * (s.scale * c.unit);
    }
    if (std::string(c.spec->name) == "time")
      log.t = out.col(0);
    else
      log.channels[c.spec->name] = std::move(out);
  }
  // Time: strictly increasing, spaced at the mapping's rate (within 1 % on average, 50 % each).
  const double dt = 1.0 / log.rate;
  for (Eigen::Index k = 1; k < n; ++k) {
    const double step = log.t[k] - log.t[k - 1];
    if (!(step > 0.5 * dt && step < 1.5 * dt))
      throw ConfigError(log_path, 0, maps.front().sources[0].signal,
                        fmt::format("time steps {} s from sample {} to {}, not 1/rate = {} s (mapping {}: rate)", FormatShortestString(step),
                                    k - 1, k, FormatShortestString(dt), mapping_path));
  }
  const double mean = (log.t[n - 1] - log.t[0]) / static_cast<double>(n - 1);
  if (std::abs(mean - dt) > 0.01 * dt)
    throw ConfigError(log_path, 0, maps.front().sources[0].signal,
                      fmt::format("mean time step {} s, not 1/rate = {} s (mapping {}: rate)", FormatShortestString(mean), FormatShortestString(dt), mapping_path));
  return log;
}

}  // namespace mambosim
