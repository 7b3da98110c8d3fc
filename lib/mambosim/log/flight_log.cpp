#include <mambosim/log/flight_log.h>

#include <cmath>
#include <optional>

#include <fmt/format.h>

#include <mambosim/io/config_error.h>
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

std::string UnitsOf(const std::string& kind) {
  std::string out;
  for (const Unit& u : kUnits)
    if (kind == u.kind) out += (out.empty() ? "" : ", ") + std::string(u.name);
  return out;
}

// Where a channel's columns come from, with the mapping's position for errors.
struct Source {
  std::string signal;      // empty for a constant
  Eigen::Index column = 0;
  const yaml::Node* at = nullptr;  // the node naming the signal
  std::string key;         // its dotted key
  double scale = 1.0;
  double constant = 0.0;
};

struct ChannelMap {
  const LogChannelSpec* spec;
  std::vector<Source> sources;  // one per column
  double unit = 1.0;
};

std::string Where(const yaml::Reader& r, const Source& s) {
  return fmt::format("{}:{}: {}", r.file(), s.at ? s.at->Line() : 0, s.key);
}

ChannelMap ReadChannel(const yaml::Reader& r, const LogChannelSpec& spec, const yaml::Node& n, const std::string& key) {
  ChannelMap c{&spec, {}, 1.0};
  const auto entries = r.Entries(n, key, {"signal", "signals", "columns", "value", "scale", "unit"});
  const yaml::Node &signal = n["signal"], &signals = n["signals"], &columns = n["columns"], &value = n["value"],
                   &scale = n["scale"], &unit = n["unit"];
  const int given = signal.IsDefined() + signals.IsDefined() + value.IsDefined();
  if (given != 1) r.Fail(n, key, "expected exactly one of signal, signals or value");
  const std::size_t w = static_cast<std::size_t>(spec.width);
  auto ListOf = [&](const yaml::Node& list, const std::string& k) {
    if (!list.IsSequence() || list.size() != w) r.Fail(list, k, fmt::format("expected a list of {} (the channel's width)", w));
  };
  if (signal.IsDefined()) {
    const std::string name = r.String(signal, key + ".signal");
    std::vector<Eigen::Index> cols;
    if (columns.IsDefined()) {
      ListOf(columns, key + ".columns");
      for (std::size_t i = 0; i < w; ++i)
        cols.push_back(static_cast<Eigen::Index>(r.Integer(columns[i], fmt::format("{}.columns[{}]", key, i), 0, 1 << 20)));
    } else {
      for (std::size_t i = 0; i < w; ++i) cols.push_back(static_cast<Eigen::Index>(i));
    }
    for (std::size_t i = 0; i < w; ++i) c.sources.push_back({name, cols[i], &signal, key + ".signal"});
  } else if (signals.IsDefined()) {
    if (columns.IsDefined()) r.Fail(columns, key + ".columns", "not with signals (each is one column)");
    ListOf(signals, key + ".signals");
    for (std::size_t i = 0; i < w; ++i) {
      const std::string k = fmt::format("{}.signals[{}]", key, i);
      c.sources.push_back({r.String(signals[i], k), 0, &signals[i], k});
    }
  } else {
    if (columns.IsDefined()) r.Fail(columns, key + ".columns", "not with value");
    for (std::size_t i = 0; i < w; ++i) {
      const yaml::Node& v = w == 1 && value.IsScalar() ? value : value[i];
      if (!(w == 1 && value.IsScalar())) ListOf(value, key + ".value");
      Source s;
      s.at = &value;
      s.key = key + ".value";
      s.constant = r.Number(v, w == 1 ? key + ".value" : fmt::format("{}.value[{}]", key, i));
      c.sources.push_back(s);
    }
  }
  if (scale.IsDefined()) {
    for (std::size_t i = 0; i < w; ++i) {
      if (scale.IsScalar()) {
        c.sources[i].scale = r.Number(scale, key + ".scale");
      } else {
        ListOf(scale, key + ".scale");
        c.sources[i].scale = r.Number(scale[i], fmt::format("{}.scale[{}]", key, i));
      }
    }
  }
  const std::string kind = spec.unit_kind;
  if (unit.IsDefined()) {
    const std::string u = r.String(unit, key + ".unit");
    bool found = false;
    for (const Unit& x : kUnits)
      if (kind == x.kind && u == x.name) {
        c.unit = x.factor;
        found = true;
      }
    if (!found) r.Fail(unit, key + ".unit", fmt::format("unknown {} unit '{}' (known: {})", kind, u, UnitsOf(kind)));
  } else if (kind != "none") {
    r.Fail(n, key, fmt::format("needs a unit ({} in: {})", kind, UnitsOf(kind)));
  }
  return c;
}

}  // namespace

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
  std::vector<std::string> top = {"name", "source", "rate"};
  for (const LogChannelSpec& s : LogChannelSpecs()) {
    const std::string group = std::string(s.name).substr(0, std::string(s.name).find('.'));
    if (std::find(top.begin(), top.end(), group) == top.end()) top.push_back(group);
  }
  FlightLog log;
  log.file = log_path;
  log.mapping = mapping_path;
  std::vector<ChannelMap> maps;
  for (const auto& [key, value] : r.Entries(root, "", top)) {
    if (key == "name") {
      log.name = r.String(value, key);
    } else if (key == "source") {
      r.String(value, key);
    } else if (key == "rate") {
      log.rate = r.Number(value, key);
      if (!(log.rate > 0.0)) r.Fail(value, key, "expected a rate > 0 Hz");
    } else if (key == "time") {
      maps.push_back(ReadChannel(r, LogChannelSpecs()[0], value, key));
    } else {
      std::vector<std::string> known;
      for (const LogChannelSpec& s : LogChannelSpecs())
        if (std::string(s.name).rfind(key + ".", 0) == 0) known.push_back(std::string(s.name).substr(key.size() + 1));
      for (const auto& [ckey, cvalue] : r.Entries(value, key, known)) {
        const std::string full = key + "." + ckey;
        for (const LogChannelSpec& s : LogChannelSpecs())
          if (full == s.name) maps.push_back(ReadChannel(r, s, cvalue, full));
      }
    }
  }
  if (maps.empty() || std::string(maps.front().spec->name) != "time")
    r.Fail(root, "time", "the mapping needs time: {signal: NAME, unit: s}");
  if (!(log.rate > 0.0)) r.Fail(root, "rate", "the mapping needs rate: the log's sample rate in Hz");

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
        r.Fail(*s.at, s.key, fmt::format("no signal '{}' in {} (it has: {})", s.signal, log_path, table.Names()));
      if (s.column >= sig->values.cols())
        r.Fail(*s.at, s.key, fmt::format("signal '{}' has {} column(s), no column {}", s.signal, sig->values.cols(), s.column));
      if (n < 0) n = sig->values.rows();
      if (sig->values.rows() != n)
        throw ConfigError(log_path, 0, s.signal,
                          fmt::format("{} samples where time has {} (mapped at {})", sig->values.rows(), n, Where(r, s)));
      for (Eigen::Index k = 0; k < n; ++k)
        if (!std::isfinite(sig->values(k, s.column)))
          throw ConfigError(log_path, 0, s.signal,
                            fmt::format("{} at sample {} (column {}; mapped at {})", FormatShortestString(sig->values(k, s.column)), k,
                                        s.column, Where(r, s)));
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
