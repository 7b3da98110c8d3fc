#include "io/output.h"

#include <cerrno>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <fstream>
#include <system_error>
#include <unistd.h>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "math/so3.h"

namespace mambosim {
namespace fs = std::filesystem;

const std::vector<std::string>& TimeseriesColumns() {
  static const std::vector<std::string> kColumns = {
      "t", "x", "y", "z", "vx", "vy", "vz", "qw", "qx", "qy", "qz", "p", "q", "r",
      "roll", "pitch", "yaw", "w1", "w2", "w3", "w4", "cmd1", "cmd2", "cmd3", "cmd4",
      "ref_x", "ref_y", "ref_z", "ref_vx", "ref_vy", "ref_vz", "ref_ax", "ref_ay", "ref_az", "ref_yaw",
      "thrust_cmd", "tau_x", "tau_y", "tau_z", "ex", "ey", "ez"};
  return kColumns;
}

namespace {

// Appends doubles in shortest round-trip form (std::to_chars, like fmt's "{}" but without the
// format-string machinery: the CSV writer's hot loop).
class CsvRow {
 public:
  explicit CsvRow(std::string& out) : out_(out) {}
  CsvRow& operator<<(double v) {
    char buf[32];
    const auto res = std::to_chars(buf, buf + sizeof(buf), v);
    if (!first_) out_.push_back(',');
    first_ = false;
    out_.append(buf, res.ptr);
    return *this;
  }
  CsvRow& operator<<(const Vector3d& v) { return *this << v.x() << v.y() << v.z(); }
  CsvRow& operator<<(const Vector4d& v) { return *this << v[0] << v[1] << v[2] << v[3]; }
  void End() {
    out_.push_back('\n');
    first_ = true;
  }

 private:
  std::string& out_;
  bool first_ = true;
};

// Formats the CSV in chunks and hands each chunk to `sink`: the file writer streams through a
// small buffer instead of materialising megabytes (whose page faults cost more than the writes).
template <class Sink>
void FormatTimeseries(const std::vector<Sample>& log, int decimation, Sink&& sink) {
  constexpr std::size_t kChunk = 1 << 16;
  std::string out;
  out.reserve(kChunk + 2048);
  const auto& cols = TimeseriesColumns();
  for (std::size_t i = 0; i < cols.size(); ++i) {
    if (i) out.push_back(',');
    out += cols[i];
  }
  out.push_back('\n');
  CsvRow row(out);
  auto write_row = [&](const Sample& s) {
    const State& x = s.x;
    // Column order: TimeseriesColumns().
    row << s.t << x.p_I << x.v_I << x.q_IB.w() << x.q_IB.x() << x.q_IB.y() << x.q_IB.z() << x.w_B
        << EulerZyxFromQuaternion(x.q_IB) << x.rotor_speed << s.u.motor_cmd << s.ref.p_I << s.ref.v_I << s.ref.a_I
        << s.ref.yaw << s.u.thrust << s.u.tau_B << Vector3d(x.p_I - s.ref.p_I);
    row.End();
    if (out.size() >= kChunk) {
      sink(out);
      out.clear();
    }
  };
  // Every decimation-th sample, and always the last one (the end of the run, or what ended it).
  const auto step = static_cast<std::size_t>(decimation);
  for (std::size_t k = 0; k < log.size(); k += step) write_row(log[k]);
  if (!log.empty() && (log.size() - 1) % step != 0) write_row(log.back());
  sink(out);
}

}  // namespace

std::string TimeseriesCsv(const std::vector<Sample>& log, int decimation) {
  std::string all;
  FormatTimeseries(log, decimation, [&all](const std::string& chunk) { all += chunk; });
  return all;
}

void WriteTimeseriesCsv(const std::string& path, const std::vector<Sample>& log, int decimation) {
  WriteFileAtomic(path, [&](std::FILE* f) {
    bool ok = true;
    FormatTimeseries(log, decimation, [&](const std::string& chunk) {
      ok = ok && std::fwrite(chunk.data(), 1, chunk.size(), f) == chunk.size();
    });
    return ok;
  });
}

std::string MetricsJson(const RunReport& r) {
  const Metrics& m = r.metrics;
  // nlohmann writes doubles in shortest round-trip form; non-finite values become null.
  auto num = [](double v) { return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(); };
  nlohmann::ordered_json j;
  j["scenario"] = r.scenario;
  j["controller"] = r.controller;
  j["status"] = ToString(r.status);
  j["message"] = r.message;
  j["wall_time_s"] = num(r.wall_time);
  j["simulated_time_s"] = num(r.simulated_time);
  j["window"] = {{"start_s", num(r.window.start)}, {"end_s", num(r.window.end)}};
  j["samples"] = m.samples;
  j["rmse_position_m"] = {{"x", num(m.rmse_position.x())}, {"y", num(m.rmse_position.y())},
                          {"z", num(m.rmse_position.z())}, {"3d", num(m.rmse_position_3d)}};
  j["max_position_error_m"] = num(m.max_position_error);
  j["final_position_error_m"] = num(m.final_position_error);
  j["rmse_velocity_mps"] = num(m.rmse_velocity_3d);
  j["rms_attitude_error_deg"] = num(m.rms_attitude_error_deg);
  j["rms_thrust_n"] = num(m.rms_thrust);
  j["rms_torque_nm"] = num(m.rms_torque);
  j["saturation_fraction"] = num(m.saturation_fraction);
  j["cvode"] = {{"steps", r.cvode.steps}, {"rhs_evals", r.cvode.rhs_evals},
                {"error_test_failures", r.cvode.error_test_failures},
                {"nonlinear_failures", r.cvode.nonlinear_failures}, {"reinits", r.cvode.reinits}, {"fallback_reinits", r.cvode.fallback_reinits}};
  return j.dump(2) + "\n";
}

void WriteFileAtomic(const std::string& path, const std::function<bool(std::FILE*)>& write) {
  const std::string tmp = fmt::format("{}.tmp.{}", path, ::getpid());
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) throw std::runtime_error(fmt::format("cannot write {}: {}", tmp, std::strerror(errno)));
  const bool ok = write(f);
  const bool closed = std::fclose(f) == 0;
  if (!ok || !closed) {
    std::remove(tmp.c_str());
    throw std::runtime_error(fmt::format("cannot write {}", tmp));
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw std::runtime_error(fmt::format("cannot rename {} to {}: {}", tmp, path, ec.message()));
  }
}

void WriteFileAtomic(const std::string& path, const std::string& content) {
  WriteFileAtomic(path, [&content](std::FILE* f) {
    return std::fwrite(content.data(), 1, content.size(), f) == content.size();
  });
}

RunResult RunScenario(const ScenarioConfig& config) {
  const VehicleParams plant = BuildVehicle(config.vehicle);
  const VehicleParams model = BuildControllerModel(plant, config.controller.model);
  const std::unique_ptr<Reference> ref = BuildReference(config.reference);
  const std::unique_ptr<Controller> controller = BuildController(config.controller, model);
  RunResult r;
  const auto start = std::chrono::steady_clock::now();
  const State x0 = BuildInitialState(config, plant, *ref);
  r.sim = Simulate(plant, *controller, *ref, x0, config.sim);
  r.report.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.report.scenario = config.name;
  r.report.controller = config.controller.name;
  r.report.status = r.sim.status;
  r.report.message = r.sim.message;
  r.report.simulated_time = r.sim.end_time;
  r.report.window = config.metrics;
  r.report.metrics = ComputeMetrics(r.sim.log, config.metrics);
  r.report.cvode = r.sim.cvode;
  return r;
}

void WriteRunOutputs(const std::string& dir, const ScenarioConfig& config, const RunResult& result,
                     bool write_timeseries) {
  fs::create_directories(dir);
  // metrics.json is written last and marks a complete set: an older one goes first, so a failure
  // part-way never leaves new files beside a stale metrics.json.
  std::error_code ec;
  fs::remove(fs::path(dir) / "metrics.json", ec);
  if (ec) throw std::runtime_error(fmt::format("cannot replace {}: {}", (fs::path(dir) / "metrics.json").string(), ec.message()));
  if (write_timeseries) {
    WriteTimeseriesCsv((fs::path(dir) / "timeseries.csv").string(), result.sim.log, config.output.decimation);
  }
  WriteFileAtomic((fs::path(dir) / "resolved.yaml").string(), ResolvedYaml(config));
  WriteFileAtomic((fs::path(dir) / "metrics.json").string(), MetricsJson(result.report));
}

}  // namespace mambosim
