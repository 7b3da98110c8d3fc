#include <mambosim/sim/timeseries.h>

#include <stdexcept>

#include <fmt/format.h>

#include <mambosim/math/so3.h>

namespace mambosim {

namespace {

void Put(double* o, const Vector2d& v) { o[0] = v.x(), o[1] = v.y(); }
void Put(double* o, const Vector3d& v) { o[0] = v.x(), o[1] = v.y(), o[2] = v.z(); }
void Put(double* o, const Vector4d& v) { o[0] = v[0], o[1] = v[1], o[2] = v[2], o[3] = v[3]; }

TimeseriesField Field(std::initializer_list<const char*> names, const char* unit, const char* meaning, ColumnGroup group,
                      void (*extract)(const Sample&, double*)) {
  TimeseriesField f{{}, static_cast<int>(names.size()), unit, meaning, group, extract};
  std::copy(names.begin(), names.end(), f.names.begin());
  return f;
}

constexpr ColumnGroup kBase = ColumnGroup::kBase, kWind = ColumnGroup::kWind, kEst = ColumnGroup::kEstimation;

const char* GroupCondition(ColumnGroup g) {
  switch (g) {
    case ColumnGroup::kBase: return "always";
    case ColumnGroup::kWind: return "a `wind` section is configured";
    case ColumnGroup::kEstimation: return "an estimator is in the loop (`estimator.type` ≠ `truth`)";
  }
  return "";
}

}  // namespace

const std::vector<TimeseriesField>& TimeseriesFields() {
  static const std::vector<TimeseriesField> fields = {
      Field({"t"}, "s", "time t_k = k·Ts", kBase, [](const Sample& s, double* o) { o[0] = s.t; }),
      Field({"x", "y", "z"}, "m", "position of the body in I (NED); altitude is −z", kBase,
            [](const Sample& s, double* o) { Put(o, s.x.p_I); }),
      Field({"vx", "vy", "vz"}, "m/s", "velocity in I", kBase, [](const Sample& s, double* o) { Put(o, s.x.v_I); }),
      Field({"qw", "qx", "qy", "qz"}, "", "attitude quaternion q_IB (Hamilton; rotates body vectors into I)", kBase,
            [](const Sample& s, double* o) {
              o[0] = s.x.q_IB.w(), o[1] = s.x.q_IB.x(), o[2] = s.x.q_IB.y(), o[3] = s.x.q_IB.z();
            }),
      Field({"wx_B", "wy_B", "wz_B"}, "rad/s", "body angular rates w_B (p, q, r: angular velocity of B in I, in B)",
            kBase, [](const Sample& s, double* o) { Put(o, s.x.w_B); }),
      Field({"roll", "pitch", "yaw"}, "rad", "ZYX Euler angles of q_IB", kBase,
            [](const Sample& s, double* o) { Put(o, EulerZyxFromQuaternion(s.x.q_IB)); }),
      Field({"rotor_speed1", "rotor_speed2", "rotor_speed3", "rotor_speed4"}, "rad/s",
            "rotor speed magnitudes (1 front-left, 2 front-right, 3 rear-right, 4 rear-left)", kBase,
            [](const Sample& s, double* o) { Put(o, s.x.rotor_speed); }),
      Field({"cmd1", "cmd2", "cmd3", "cmd4"}, "",
            "motor commands held over [t_k, t_k + Ts): the allocator's mix of the commanded wrench with the "
            "controller's vehicle model, clamped to the plant's command range",
            kBase, [](const Sample& s, double* o) { Put(o, s.motor_cmd); }),
      Field({"ref_x", "ref_y", "ref_z"}, "m", "reference position", kBase,
            [](const Sample& s, double* o) { Put(o, s.ref.p_I); }),
      Field({"ref_vx", "ref_vy", "ref_vz"}, "m/s", "reference velocity", kBase,
            [](const Sample& s, double* o) { Put(o, s.ref.v_I); }),
      Field({"ref_ax", "ref_ay", "ref_az"}, "m/s²", "reference acceleration", kBase,
            [](const Sample& s, double* o) { Put(o, s.ref.a_I); }),
      Field({"ref_yaw"}, "rad", "reference yaw", kBase, [](const Sample& s, double* o) { o[0] = s.ref.yaw; }),
      Field({"thrust_cmd"}, "N", "commanded total thrust magnitude (along −z_B)", kBase,
            [](const Sample& s, double* o) { o[0] = s.u.thrust; }),
      Field({"tau_x", "tau_y", "tau_z"}, "N·m", "commanded body torque", kBase,
            [](const Sample& s, double* o) { Put(o, s.u.tau_B); }),
      Field({"ex", "ey", "ez"}, "m", "position error p − p_ref", kBase,
            [](const Sample& s, double* o) { Put(o, Vector3d(s.x.p_I - s.ref.p_I)); }),
      Field({"wind_x", "wind_y", "wind_z"}, "m/s", "wind velocity in I at the vehicle", kWind,
            [](const Sample& s, double* o) { Put(o, s.wind_I); }),
      Field({"est_x", "est_y", "est_z"}, "m", "estimated position in I (what the controller saw)", kEst,
            [](const Sample& s, double* o) { Put(o, s.x_est.p_I); }),
      Field({"est_vx", "est_vy", "est_vz"}, "m/s", "estimated velocity in I", kEst,
            [](const Sample& s, double* o) { Put(o, s.x_est.v_I); }),
      Field({"est_roll", "est_pitch", "est_yaw"}, "rad", "ZYX Euler angles of the estimated attitude", kEst,
            [](const Sample& s, double* o) { Put(o, EulerZyxFromQuaternion(s.x_est.q_IB)); }),
      Field({"est_wx_B", "est_wy_B", "est_wz_B"}, "rad/s", "estimated body rates", kEst,
            [](const Sample& s, double* o) { Put(o, s.x_est.w_B); }),
      Field({"gyro_x", "gyro_y", "gyro_z"}, "rad/s", "gyro reading held at t_k", kEst,
            [](const Sample& s, double* o) { Put(o, s.sensors.gyro_B); }),
      Field({"acc_x", "acc_y", "acc_z"}, "m/s²", "accelerometer reading held at t_k (specific force in B)", kEst,
            [](const Sample& s, double* o) { Put(o, s.sensors.accel_B); }),
      Field({"sonar_range"}, "m", "sonar range held at t_k (0 before the first reading)", kEst,
            [](const Sample& s, double* o) { o[0] = s.sensors.sonar_range; }),
      Field({"sonar_valid"}, "", "1 if the sonar reading is valid, else 0", kEst,
            [](const Sample& s, double* o) { o[0] = s.sensors.sonar_valid ? 1.0 : 0.0; }),
      Field({"flow_x", "flow_y"}, "rad/s", "optical-flow reading held at t_k", kEst,
            [](const Sample& s, double* o) { Put(o, s.sensors.flow_B); }),
      Field({"flow_valid"}, "", "1 if the optical-flow reading is valid, else 0", kEst,
            [](const Sample& s, double* o) { o[0] = s.sensors.flow_valid ? 1.0 : 0.0; }),
      Field({"baro_alt"}, "m", "barometric altitude held at t_k", kEst,
            [](const Sample& s, double* o) { o[0] = s.sensors.baro_altitude; }),
  };
  return fields;
}

std::vector<std::string> TimeseriesColumns(const ColumnGroups& groups) {
  std::vector<std::string> columns;
  for (const TimeseriesField& f : TimeseriesFields())
    if (groups.Has(f.group)) columns.insert(columns.end(), f.names.begin(), f.names.begin() + f.width);
  return columns;
}

std::string TimeseriesColumnsMarkdown() {
  std::string md =
      "# The time series' columns\n\n"
      "<!-- Generated from the column table (lib/mambosim/sim/timeseries.cpp, TimeseriesFields):\n"
      "     MAMBOSIM_WRITE_DOCS=1 build/release/tests/test_timeseries_columns rewrites it, and that\n"
      "     test fails when this file and the table differ. Do not edit by hand. -->\n\n"
      "`timeseries.csv` and `timeseries.npy` (`output.format`) hold the same columns, in this order, one\n"
      "row per control instant t_k = k·Ts (every `output.decimation`-th, and always the last), SI units.\n"
      "The state is the true plant state at t_k; commands are those computed at t_k and held over\n"
      "[t_k, t_k + Ts). A column is written only when its group is on; nominal runs write the base\n"
      "columns only. In Python, `mambosim.TIMESERIES_TABLE` holds the same table.\n\n"
      "| column | unit | meaning | written when |\n|---|---|---|---|\n";
  for (const TimeseriesField& f : TimeseriesFields()) {
    std::string names;
    for (int i = 0; i < f.width; ++i) names += fmt::format("{}`{}`", i ? ", " : "", f.names[static_cast<std::size_t>(i)]);
    md += fmt::format("| {} | {} | {} | {} |\n", names, *f.unit ? f.unit : "—", f.meaning, GroupCondition(f.group));
  }
  return md;
}

TimeseriesFormatter::TimeseriesFormatter(int decimation, Sink sink, TimeseriesFormat format,
                                         const ColumnGroups& groups)
    : decimation_(decimation), table_(std::move(sink), format, TimeseriesColumns(groups)) {
  if (decimation_ < 1) throw std::invalid_argument("timeseries decimation must be at least 1");
  for (const TimeseriesField& f : TimeseriesFields())
    if (groups.Has(f.group)) fields_.push_back(&f);
  row_.resize(table_.columns().size());
}

void TimeseriesFormatter::Add(const Sample& s) {
  if (added_++ % decimation_ == 0) {
    WriteRow(s);
    last_pending_ = false;
  } else {
    last_ = s;
    last_pending_ = true;
  }
}

void TimeseriesFormatter::Finish() {
  if (last_pending_) WriteRow(last_);
  last_pending_ = false;
  table_.Finish();
}

void TimeseriesFormatter::WriteRow(const Sample& s) {
  double* out = row_.data();
  for (const TimeseriesField* f : fields_) {
    f->extract(s, out);
    out += f->width;
  }
  table_.AddRow(row_.data());
}

std::string TimeseriesCsv(const std::vector<Sample>& log, int decimation, TimeseriesFormat format,
                          const ColumnGroups& groups) {
  std::string all;
  // About 20 chars per number: one allocation instead of a doubling series (each a fresh mapping
  // whose page faults cost more than the formatting).
  if (decimation >= 1)
    all.reserve((log.size() / static_cast<std::size_t>(decimation) + 2) * TimeseriesColumns(groups).size() * 20);
  TimeseriesFormatter f(decimation, [&all](const char* data, std::size_t size) { all.append(data, size); }, format, groups);
  for (const Sample& s : log) f.Add(s);
  f.Finish();
  if (FormatDef(format).header_counts_rows) {
    const std::string header = f.Header();
    all.replace(0, header.size(), header);
  }
  return all;
}

TimeseriesCsvWriter::TimeseriesCsvWriter(std::string path, int decimation, TimeseriesFormat format,
                                         const ColumnGroups& groups)
    : file_(std::move(path)),
      format_(format),
      formatter_(decimation, [this](const char* data, std::size_t size) { file_.Write(data, size); }, format, groups) {}

void TimeseriesCsvWriter::Commit() {
  formatter_.Finish();
  if (FormatDef(format_).header_counts_rows) file_.WriteAt(0, formatter_.Header());
  file_.Commit();
}

void WriteTimeseriesCsv(const std::string& path, const std::vector<Sample>& log, int decimation,
                        TimeseriesFormat format, const ColumnGroups& groups) {
  TimeseriesCsvWriter w(path, decimation, format, groups);
  for (const Sample& s : log) w.Add(s);
  w.Commit();
}

}  // namespace mambosim
