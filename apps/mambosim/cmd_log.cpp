// replay: a flight log's sensors through mambosim's estimator, against the onboard estimate.

#include <filesystem>
#include <memory>

#include <fmt/format.h>

#include "commands.h"
#include <mambosim/io/atomic_file.h>
#include <mambosim/io/dir_lock.h>
#include <mambosim/log/flight_log.h>
#include <mambosim/log/replay.h>
#include <mambosim/log/vibration.h>
#include <mambosim/log/predict.h>
#include <mambosim/log/closed_loop.h>
#include <mambosim/math/so3.h>
#include <mambosim/sim/engine.h>
#include <mambosim/io/number_format.h>
#include <nlohmann/json.hpp>

namespace mambosim::app {
namespace {
namespace fs = std::filesystem;

struct ReplayArgs {
  std::string log, mapping, scenario, out;
  double from = -1.0;
  CommonOptions common;
};

void Replay(const ReplayArgs& a) {
  // Everything is read and computed before the output directory is touched: a bad log, mapping or
  // scenario writes nothing.
  const FlightLog log = LoadFlightLog(a.log, a.mapping);
  const ScenarioConfig config = LoadScenarioConfig(a.scenario, MakeLoadOptions(a.common));
  if (config.sim.sensing.estimator.type == EstimatorType::kTruth)
    throw ConfigError(a.scenario, 0, "estimator", "replay needs an estimator (estimator.type simulink or mocap), not truth");
  ReplayOptions o;
  o.gravity = config.vehicle.gravity;
  o.compare_from = a.from;
  const ReplayResult r = ReplayEstimator(log, config.sim.sensing.estimator, config.sim.sensing.suite, o);
  const std::string csv = ReplayCsv(r), json = ReplayJson(r, log);
  const DirectoryLock lock(a.out);
  WriteFileAtomic((fs::path(a.out) / "replay.csv").string(), csv);
  WriteFileAtomic((fs::path(a.out) / "replay.json").string(), json);
  fmt::print("replay {} ({} samples, compared from t = {} s) through {}'s estimator\n", a.log, r.t.size(),
             r.t[r.compare_from], config.name);
  fmt::print("{:>6} {:>12} {:>12} {:>12}  (replayed − onboard)\n", "signal", "rmse", "max |err|", "mean");
  for (const ReplaySignal& s : r.signals)
    fmt::print("{:>6} {:>10.4g} {:<1} {:>10.4g} {:<1} {:>10.4g} {}\n", s.name, s.rmse, "", s.max_abs, "", s.mean, s.unit);
  fmt::print("accelerometer gate open on {:.1f} % of samples; {} sonar, {} flow, {} barometer updates\n",
             100.0 * r.gate_open_fraction, r.sonar_updates, r.flow_updates, r.baro_updates);
  fmt::print("wrote {}/replay.csv, {}/replay.json\n", a.out, a.out);
}

struct VibrationArgs {
  std::string log, mapping, scenario, out;
  double seconds = 60.0;
  CommonOptions common;
};

nlohmann::ordered_json BandsJson(const BandStats b[3]) {
  nlohmann::ordered_json j = nlohmann::json::array();
  for (int a = 0; a < 3; ++a) j.push_back({{"sigma", b[a].sigma}, {"centre_hz", b[a].centre}, {"width_hz", b[a].width}});
  return j;
}

nlohmann::ordered_json ParamsJson(const VibrationParams& p) {
  return {{"sigma", {p.sigma.x(), p.sigma.y(), p.sigma.z()}},
          {"frequency", p.frequency},
          {"bandwidth", p.bandwidth},
          {"reference_speed", p.reference_speed}};
}

void Vibration(const VibrationArgs& a) {
  const FlightLog log = LoadFlightLog(a.log, a.mapping);
  const ScenarioConfig config = LoadScenarioConfig(a.scenario, MakeLoadOptions(a.common));
  const std::vector<TimeWindow> windows = HoverWindows(log);
  const VibrationStats measured = LogVibration(log, windows, config.vehicle.command_to_speed_sq);
  SensorSuiteParams sensors = config.sim.sensing.suite;
  sensors.accelerometer.vibration = FitVibration(measured.accel, measured.rotor_speed, log.rate);
  sensors.gyro.vibration = FitVibration(measured.gyro, measured.rotor_speed, log.rate);
  const VibrationStats simulated =
      SimulatedHoverVibration(sensors, config.sim.ts, config.vehicle.gravity, a.seconds, measured.rotor_speed);
  const CalibrationResidual residual = HoverCalibrationResidual(log, windows, config.vehicle.gravity);
  nlohmann::ordered_json j;
  j["log"] = log.file;
  j["hover_windows_s"] = nlohmann::json::array();
  for (const TimeWindow& w : windows) j["hover_windows_s"].push_back({w.start, w.end});
  j["band_hz"] = {kVibrationBandLow, 0.5 * log.rate};
  j["rotor_speed"] = measured.rotor_speed;
  j["log_accelerometer"] = BandsJson(measured.accel);
  j["log_gyro"] = BandsJson(measured.gyro);
  j["fitted_accelerometer_vibration"] = ParamsJson(sensors.accelerometer.vibration);
  j["fitted_gyro_vibration"] = ParamsJson(sensors.gyro.vibration);
  j["simulated_seconds"] = a.seconds;
  j["simulated_accelerometer"] = BandsJson(simulated.accel);
  j["simulated_gyro"] = BandsJson(simulated.gyro);
  j["calibration_residual"] = {{"hover_mean_specific_force", {residual.hover_mean.x(), residual.hover_mean.y(), residual.hover_mean.z()}},
                               {"floor_roll_deg", residual.floor_tilt.x() * 180.0 / M_PI},
                               {"floor_pitch_deg", residual.floor_tilt.y() * 180.0 / M_PI}};
  std::string csv = "f,log_acc_x,log_acc_y,log_acc_z,sim_acc_x,sim_acc_y,sim_acc_z,log_gyro_x,log_gyro_y,log_gyro_z,sim_gyro_x,sim_gyro_y,sim_gyro_z\n";
  for (Eigen::Index b = 0; b < measured.accel_psd[0].f.size(); ++b) {
    csv += FormatShortestString(measured.accel_psd[0].f[b]);
    for (const Psd* set : {measured.accel_psd, simulated.accel_psd, measured.gyro_psd, simulated.gyro_psd})
      for (int axis = 0; axis < 3; ++axis) csv += "," + FormatShortestString(set[axis].density[b]);
    csv += "\n";
  }
  const DirectoryLock lock(a.out);
  WriteFileAtomic((fs::path(a.out) / "vibration.json").string(), j.dump(2) + "\n");
  WriteFileAtomic((fs::path(a.out) / "vibration_psd.csv").string(), csv);
  fmt::print("hover windows:");
  for (const TimeWindow& w : windows) fmt::print(" [{:.3f}, {:.3f}) s", w.start, w.end);
  fmt::print("; mean rotor speed {:.0f} rad/s\n", measured.rotor_speed);
  fmt::print("band {:.0f}–{:.0f} Hz       {:>24} {:>24}\n", kVibrationBandLow, 0.5 * log.rate, "log σ / centre / width", "simulated");
  const char* axes = "xyz";
  for (int s2 = 0; s2 < 2; ++s2)
    for (int axis = 0; axis < 3; ++axis) {
      const BandStats& l = s2 == 0 ? measured.accel[axis] : measured.gyro[axis];
      const BandStats& m = s2 == 0 ? simulated.accel[axis] : simulated.gyro[axis];
      fmt::print("{:>13} {}  {:>9.4g} {:>6.1f} {:>6.1f}    {:>9.4g} {:>6.1f} {:>6.1f}   {}\n", s2 == 0 ? "accelerometer" : "gyro",
                 axes[axis], l.sigma, l.centre, l.width, m.sigma, m.centre, m.width, s2 == 0 ? "m/s², Hz" : "rad/s, Hz");
    }
  auto yaml = [](const VibrationParams& p) {
    return fmt::format("vibration: {{sigma: [{:.4g}, {:.4g}, {:.4g}], frequency: {:.4g}, bandwidth: {:.4g}, reference_speed: {:.5g}}}",
                       p.sigma.x(), p.sigma.y(), p.sigma.z(), p.frequency, p.bandwidth, p.reference_speed);
  };
  fmt::print("fitted, for the estimator's sensors:\n  accelerometer: {}\n  gyro: {}\n", yaml(sensors.accelerometer.vibration),
             yaml(sensors.gyro.vibration));
  fmt::print("calibration residual: calibrated hover specific force ({:.3f}, {:.3f}, {:.3f}) m/s²,\n"
             "  the start-up calibration's on a floor of roll {:.2f}°, pitch {:.2f}° "
             "(estimator calibration: floor_roll_deg, floor_pitch_deg)\n",
             residual.hover_mean.x(), residual.hover_mean.y(), residual.hover_mean.z(),
             residual.floor_tilt.x() * 180.0 / M_PI, residual.floor_tilt.y() * 180.0 / M_PI);
  fmt::print("wrote {}/vibration.json, {}/vibration_psd.csv\n", a.out, a.out);
}

struct PlantArgs {
  std::string log, mapping, scenario, out;
  CommonOptions common;
};

nlohmann::ordered_json ErrorsJson(const PredictionResult& r) {
  nlohmann::ordered_json j = nlohmann::json::array();
  for (std::size_t i = 0; i < r.plant.size(); ++i) {
    auto one = [](const PredictionError& e) {
      return nlohmann::ordered_json{{"position", e.position}, {"velocity", e.velocity}, {"vertical_velocity", e.vertical_velocity},
                                    {"attitude", e.attitude}};
    };
    j.push_back({{"horizon_s", r.plant[i].horizon}, {"starts", r.plant[i].starts}, {"plant", one(r.plant[i])},
                 {"constant_velocity", one(r.constant_velocity[i])}});
  }
  return j;
}

void PrintErrors(const PredictionResult& r) {
  fmt::print("{:>9} {:>7}   {:>21} {:>21} {:>21}\n", "horizon", "starts", "position [m]", "velocity [m/s]", "attitude [rad]");
  fmt::print("{:>9} {:>7}   {:>10} {:>10} {:>10} {:>10} {:>10} {:>10}\n", "", "", "plant", "const v", "plant", "const v", "plant", "const v");
  for (std::size_t i = 0; i < r.plant.size(); ++i) {
    const PredictionError &p = r.plant[i], &c = r.constant_velocity[i];
    fmt::print("{:>8.3f}s {:>7}   {:>10.4f} {:>10.4f} {:>10.4f} {:>10.4f} {:>10.4f} {:>10.4f}\n", p.horizon, p.starts, p.position,
               c.position, p.velocity, c.velocity, p.attitude, c.attitude);
  }
}

void Predict(const PlantArgs& a) {
  const FlightLog log = LoadFlightLog(a.log, a.mapping);
  const Scenario scenario = LoadScenario(a.scenario, MakeLoadOptions(a.common));
  const VehicleParams& v = scenario.plant();
  const PredictionResult r = PredictAgainstLog(log, v, {1.0, v.motor_time_constant, 0.0, TrimTorque(log, v)});
  nlohmann::ordered_json j;
  j["log"] = log.file;
  j["vehicle"] = scenario.config().vehicle.name;
  j["horizons"] = ErrorsJson(r);
  const DirectoryLock lock(a.out);
  WriteFileAtomic((fs::path(a.out) / "prediction.json").string(), j.dump(2) + "\n");
  fmt::print("predictions from the logged state with the logged motor commands, vehicle {}:\n", scenario.config().vehicle.name);
  PrintErrors(r);
  fmt::print("wrote {}/prediction.json\n", a.out);
}

void Fit(const PlantArgs& a) {
  const FlightLog log = LoadFlightLog(a.log, a.mapping);
  const Scenario scenario = LoadScenario(a.scenario, MakeLoadOptions(a.common));
  const PlantFit fit = FitPlant(log, scenario.plant());
  nlohmann::ordered_json j;
  j["log"] = log.file;
  j["vehicle"] = scenario.config().vehicle.name;
  j["residuals"] = fit.residuals;
  j["evaluations"] = fit.evaluations;
  j["rms_residual_before"] = fit.rms_before;
  j["rms_residual_after"] = fit.rms_after;
  nlohmann::ordered_json ps;
  for (const FittedParameter& p : fit.parameters) ps[p.name] = {{"value", p.value}, {"sigma", p.sigma}, {"shipped", p.shipped}, {"unit", p.unit}};
  j["parameters"] = ps;
  j["equivalent_mass"] = {{"value", fit.equivalent_mass}, {"sigma", fit.equivalent_mass_sigma}, {"shipped", scenario.plant().mass}};
  j["horizons"] = ErrorsJson(fit.after);
  j["horizons_shipped"] = ErrorsJson(fit.before);
  const DirectoryLock lock(a.out);
  WriteFileAtomic((fs::path(a.out) / "fit.json").string(), j.dump(2) + "\n");
  WriteFileAtomic((fs::path(a.out) / "prediction.json").string(),
                  nlohmann::ordered_json{{"log", log.file}, {"vehicle", scenario.config().vehicle.name + " (fitted)"}, {"horizons", ErrorsJson(fit.after)}}.dump(2) + "\n");
  fmt::print("fit of {} to {} ({} residuals, {} evaluations; RMS {:.4f} -> {:.4f}):\n", scenario.config().vehicle.name, log.file,
             fit.residuals, fit.evaluations, fit.rms_before, fit.rms_after);
  for (const FittedParameter& p : fit.parameters)
    fmt::print("  {:<20} {:>10.4g} ± {:<10.2g} {:<5} (shipped {:.4g})\n", p.name, p.value, p.sigma, p.unit, p.shipped);
  fmt::print("  {:<20} {:>10.4g} ± {:<10.2g} {:<5} (shipped {:.4g}; mass and thrust enter as b/m only)\n", "equivalent mass",
             fit.equivalent_mass, fit.equivalent_mass_sigma, "kg", scenario.plant().mass);
  fmt::print("with the fitted parameters:\n");
  PrintErrors(fit.after);
  fmt::print("wrote {}/fit.json, {}/prediction.json\n", a.out, a.out);
}

struct FlyArgs {
  std::string log, mapping, scenario, out;
  double start = -1.0;
  CommonOptions common;
};

nlohmann::ordered_json StepsJson(const std::vector<StepResponse>& steps) {
  nlohmann::ordered_json j = nlohmann::json::array();
  for (const StepResponse& s : steps)
    j.push_back({{"time_s", s.time}, {"size", s.size}, {"rise_time_s", std::isnan(s.rise_time) ? nlohmann::ordered_json() : nlohmann::ordered_json(s.rise_time)},
                 {"overshoot_percent", s.overshoot}});
  return j;
}

void FlyLog(const FlyArgs& a) {
  const FlightLog log = LoadFlightLog(a.log, a.mapping);
  const Scenario scenario = LoadScenario(a.scenario, MakeLoadOptions(a.common));
  // From the first hover window's start (the take-off phase and its settling are the flight
  // software's own take-off logic, which mambosim does not have), unless --start says otherwise.
  const std::vector<TimeWindow> hover = HoverWindows(log);
  if (a.start < 0.0 && hover.empty())
    throw ConfigError(log.file, 0, "reference",
                      "no hover window (a constant reference held for long enough) to start from: give --start");
  const double start = a.start >= 0.0 ? a.start : hover.front().start - log.t[0];
  const Eigen::Index k0 = log.IndexAt(log.t[0] + start);
  if (k0 + 1 >= log.size())  // at least one period to fly and compare
    throw ConfigError("--start", 0, "",
                      fmt::format("{} s is at or past the log's last sample ({} s after its first): nothing to fly",
                                  FormatShortestString(start), FormatShortestString(log.t[log.size() - 1] - log.t[0])));
  const LogReference ref(log, start);
  const Eigen::MatrixXd& p_log = log.Channel("estimate.position", "fly-log");
  const Eigen::MatrixXd& e_log = log.Channel("estimate.euler", "fly-log");
  const Eigen::MatrixXd& cmd_log = log.Channel("commands.motors", "fly-log");
  const Eigen::MatrixXd& p_ref = log.Channel("reference.position", "fly-log");
  const Eigen::MatrixXd& yaw_ref = log.Channel("reference.yaw", "fly-log");
  SimOptions o = scenario.sim();
  o.duration = static_cast<double>(log.size() - 1 - k0) * o.ts;
  // Hovering at rest where the log's estimate is at the start, with the logged heading.
  const HoverReference start_point(p_log.row(k0).transpose(), e_log(k0, 2));
  const State x0 = InitialStateOnReference(scenario.plant(), start_point, 0.0);
  auto controller = scenario.MakeController();
  const SimResult sim = Simulate(scenario.plant(), *controller, ref, x0, o);
  const Eigen::Index n = std::min<Eigen::Index>(log.size() - k0, static_cast<Eigen::Index>(sim.log.size()));
  Eigen::VectorXd t(n), zr(n), zl(n), zs(n), yr(n), yl(n), ys(n);
  std::string csv = "t,z_ref,z_log,z_sim,yaw_ref,yaw_log,yaw_sim,x_log,y_log,x_sim,y_sim,cmd_log,cmd_sim\n";
  double drift_log = 0.0, drift_sim = 0.0;
  const double samples = static_cast<double>(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Index k = k0 + i;
    const Sample& s = sim.log[static_cast<std::size_t>(i)];
    t[i] = log.t[k];
    zr[i] = -p_ref(k, 2);
    zl[i] = -p_log(k, 2);
    zs[i] = -s.x.p_I.z();
    yr[i] = yaw_ref(k, 0);
    yl[i] = e_log(k, 2);
    ys[i] = EulerZyxFromQuaternion(s.x.q_IB).z();
    drift_log += (p_log.row(k).head<2>() - p_log.row(k0).head<2>()).squaredNorm();
    drift_sim += (s.x.p_I.head<2>() - x0.p_I.head<2>()).squaredNorm();
    csv += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{}\n", FormatShortestString(t[i]), FormatShortestString(p_ref(k, 2)),
                       FormatShortestString(p_log(k, 2)), FormatShortestString(s.x.p_I.z()), FormatShortestString(yr[i]),
                       FormatShortestString(yl[i]), FormatShortestString(ys[i]), FormatShortestString(p_log(k, 0)),
                       FormatShortestString(p_log(k, 1)), FormatShortestString(s.x.p_I.x()), FormatShortestString(s.x.p_I.y()),
                       FormatShortestString(cmd_log.row(k).mean()), FormatShortestString(s.motor_cmd.mean()));
  }
  // The hover command: the mean motor command over the hover windows.
  double hc_log = 0.0, hc_sim = 0.0;
  double hn = 0.0;
  for (const TimeWindow& w : hover)
    for (Eigen::Index k = std::max(k0, log.IndexAt(w.start)); k < std::min(k0 + n, log.IndexAt(w.end)); ++k, hn += 1.0) {
      hc_log += cmd_log.row(k).mean();
      hc_sim += sim.log[static_cast<std::size_t>(k - k0)].motor_cmd.mean();
    }
  const auto alt_log = StepResponses(t, zr, zl, 0.05), alt_sim = StepResponses(t, zr, zs, 0.05);
  const auto yaw_log = StepResponses(t, yr, yl, 0.05), yaw_sim = StepResponses(t, yr, ys, 0.05);
  nlohmann::ordered_json j;
  j["log"] = log.file;
  j["scenario"] = scenario.config().name;
  j["status"] = ToString(sim.status);
  j["start_s"] = log.t[k0];
  j["hover_command"] = {{"log", hn > 0.0 ? hc_log / hn : 0.0}, {"sim", hn > 0.0 ? hc_sim / hn : 0.0}};
  j["altitude_steps"] = {{"log", StepsJson(alt_log)}, {"sim", StepsJson(alt_sim)}};
  j["yaw_steps"] = {{"log", StepsJson(yaw_log)}, {"sim", StepsJson(yaw_sim)}};
  j["horizontal_drift_rms_m"] = {{"log", std::sqrt(drift_log / samples)}, {"sim", std::sqrt(drift_sim / samples)}};
  const DirectoryLock lock(a.out);
  WriteFileAtomic((fs::path(a.out) / "comparison.csv").string(), csv);
  WriteFileAtomic((fs::path(a.out) / "comparison.json").string(), j.dump(2) + "\n");
  fmt::print("flew {}'s reference from t = {:.3f} s with {} ({}):\n", log.file, log.t[k0], scenario.config().name, ToString(sim.status));
  fmt::print("  hover motor command: log {:.1f}, simulated {:.1f}\n", hn > 0.0 ? hc_log / hn : 0.0, hn > 0.0 ? hc_sim / hn : 0.0);
  auto print_steps = [](const char* what, const std::vector<StepResponse>& l, const std::vector<StepResponse>& s) {
    for (std::size_t i = 0; i < l.size() && i < s.size(); ++i)
      fmt::print("  {} step {:+.2f} at {:.2f} s: rise {:.2f} s (sim {:.2f} s), overshoot {:.0f} % (sim {:.0f} %)\n", what, l[i].size,
                 l[i].time, l[i].rise_time, s[i].rise_time, l[i].overshoot, s[i].overshoot);
  };
  print_steps("altitude", alt_log, alt_sim);
  print_steps("yaw", yaw_log, yaw_sim);
  fmt::print("  horizontal drift (RMS distance from the start): log {:.3f} m, simulated {:.3f} m\n", std::sqrt(drift_log / samples),
             std::sqrt(drift_sim / samples));
  fmt::print("wrote {}/comparison.csv, {}/comparison.json\n", a.out, a.out);
}

}  // namespace

void AddLogCommands(CLI::App& app) {
  auto fa = std::make_shared<FlyArgs>();
  CLI::App* fly = app.add_subcommand("fly-log", "Fly a flight log's own reference with a scenario's vehicle, controller and "
                                                "effects, and compare with the real flight");
  fly->add_option("log", fa->log, "Flight log (.mat MAT v5, or .csv)")->required();
  fly->add_option("--mapping", fa->mapping, "Mapping file")->required()->check(kNonEmpty);
  fly->add_option("--scenario", fa->scenario, "Scenario flown (its reference is replaced by the log's)")->required()->check(kNonEmpty);
  fly->add_option("--out", fa->out, "Output directory (comparison.csv, comparison.json)")->required()->check(kNonEmpty);
  fly->add_option("--start", fa->start, "Log time to start from, s after its first sample (default: the first hover "
                                        "window's start)")
      ->check(kNonNegativeFinite);
  AddCommonOptions(fly, fa->common);
  fly->callback([fa] { FlyLog(*fa); });

  for (const char* name : {"predict", "fit"}) {
    auto pa = std::make_shared<PlantArgs>();
    const bool fit = std::string(name) == "fit";
    CLI::App* cmd = app.add_subcommand(
        name, fit ? "Fit thrust scale, motor time constant and drag to a flight log's predictions (NLopt), with uncertainty"
                  : "Predict 0.1/0.25/0.5 s ahead from a flight log's state with its motor commands, against constant velocity");
    cmd->add_option("log", pa->log, "Flight log (.mat MAT v5, or .csv)")->required();
    cmd->add_option("--mapping", pa->mapping, "Mapping file")->required()->check(kNonEmpty);
    cmd->add_option("--scenario", pa->scenario, "Scenario whose plant (vehicle) predicts")->required()->check(kNonEmpty);
    cmd->add_option("--out", pa->out, fit ? "Output directory (fit.json, prediction.json)" : "Output directory (prediction.json)")
        ->required()->check(kNonEmpty);
    AddCommonOptions(cmd, pa->common);
    cmd->callback([pa, fit] { fit ? Fit(*pa) : Predict(*pa); });
  }

  auto va = std::make_shared<VibrationArgs>();
  CLI::App* vib = app.add_subcommand(
      "vibration", "Measure a flight log's in-flight IMU vibration in hover, fit the vibration model, compare with the simulated sensors");
  vib->add_option("log", va->log, "Flight log (.mat MAT v5, or .csv)")->required();
  vib->add_option("--mapping", va->mapping, "Mapping file")->required()->check(kNonEmpty);
  vib->add_option("--scenario", va->scenario, "Scenario whose sensors are simulated with the fitted vibration")->required()->check(kNonEmpty);
  vib->add_option("--out", va->out, "Output directory (vibration.json, vibration_psd.csv)")->required()->check(kNonEmpty);
  vib->add_option("--seconds", va->seconds, "Length of the simulated hover, s")->check(CLI::Range(1.0, 3600.0));
  AddCommonOptions(vib, va->common);
  vib->callback([va] { Vibration(*va); });

  auto ra = std::make_shared<ReplayArgs>();
  CLI::App* replay = app.add_subcommand(
      "replay", "Feed a flight log's raw sensors through a scenario's estimator and compare with the onboard estimate");
  replay->add_option("log", ra->log, "Flight log (.mat MAT v5, or .csv)")->required();
  replay->add_option("--mapping", ra->mapping, "Mapping file (e.g. configs/logs/rolling_spider.yaml)")->required()->check(kNonEmpty);
  replay->add_option("--scenario", ra->scenario, "Scenario whose estimator and sensors replay the log "
                                                 "(e.g. scenarios/rolling_spider_flight.yaml)")->required()->check(kNonEmpty);
  replay->add_option("--out", ra->out, "Output directory (replay.csv, replay.json)")->required()->check(kNonEmpty);
  replay->add_option("--from", ra->from, "Compare from this time in s (default: after the take-off phase)");
  AddCommonOptions(replay, ra->common);
  replay->callback([ra] { Replay(*ra); });
}

}  // namespace mambosim::app
