// Config is data (issue 24 item 1): a configuration edited in code flies exactly as the same edit
// given by --set, for every section; an edit LoadScenario would refuse is refused with its key.

#include <functional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <mambosim/control/indi.h>
#include <mambosim/control/mellinger.h>
#include <mambosim/control/pid.h>
#include <mambosim/control/se3.h>
#include <mambosim/control/tgelqr.h>
#include <mambosim/io/config_error.h>
#include <mambosim/sim/timeseries.h>
#include <mambosim/scenario/config.h>
#include <mambosim/scenario/output.h>

namespace mambosim {
namespace {

std::string SourcePath(const std::string& relative) { return std::string(MAMBOSIM_SOURCE_DIR) + "/" + relative; }

LoadOptions Options(const std::string& controller, std::vector<std::string> overrides) {
  LoadOptions o;
  o.controller = controller;
  o.overrides = std::move(overrides);
  o.search_dirs = {MAMBOSIM_SOURCE_DIR};
  return o;
}

struct Flight {
  std::string timeseries, metrics, resolved;
  RunResult result;
};

Flight Fly(const Scenario& s) {
  Flight f;
  f.result = RunScenario(s);
  f.timeseries = TimeseriesCsv(f.result.sim.log, 1);
  RunReport report = f.result.report;
  report.wall_time = 0.0;
  f.metrics = MetricsJson(report);
  f.resolved = ResolvedYaml(s.config());
  return f;
}

/// One section's probe: the same edit as --set and in code, on a scenario made short.
struct Edit {
  const char* section;
  const char* scenario;
  const char* controller;
  std::vector<std::string> base;  // --set for both (a shorter flight)
  std::string set;                // the edit as --set
  std::function<void(ScenarioConfig&)> edit;
};

void ExpectSameFlight(const Edit& e) {
  SCOPED_TRACE(std::string(e.section) + ": --set " + e.set);
  const std::string path = SourcePath(std::string("scenarios/") + e.scenario + ".yaml");
  std::vector<std::string> with_set = e.base;
  with_set.push_back(e.set);
  // GIVEN the edit given by --set, and the same edit made in code on the loaded configuration
  const Flight by_set = Fly(LoadScenario(path, Options(e.controller, with_set)));
  ScenarioConfig edited = LoadScenarioConfig(path, Options(e.controller, e.base));
  const Flight base = Fly(Scenario(edited));
  e.edit(edited);
  // WHEN both fly THEN they fly the same, bit for bit, and resolve to the same configuration
  const Flight in_code = Fly(Scenario(edited));
  EXPECT_EQ(in_code.resolved, by_set.resolved);
  EXPECT_EQ(in_code.metrics, by_set.metrics);
  EXPECT_TRUE(in_code.timeseries == by_set.timeseries);
  // AND the edit changed the flight (or, for metrics and output, what is reported)
  EXPECT_NE(in_code.resolved, base.resolved);
}

const std::vector<std::string> kShort = {"duration=2"};

TEST(ScenarioEdits, EveryConfigSectionEditedInCodeFliesAsTheSameSet) {
  const std::vector<Edit> edits = {
      {"duration", "paper_lemniscate", "pid", {}, "duration=1", [](ScenarioConfig& c) { c.sim.duration = 1.0; }},
      {"control_period", "paper_lemniscate", "pid", kShort, "control_period=0.01",
       [](ScenarioConfig& c) { c.sim.ts = 0.01; }},
      {"vehicle", "paper_lemniscate", "pid", kShort, "vehicle.mass=0.07", [](ScenarioConfig& c) { c.vehicle.mass = 0.07; }},
      {"controller (pid)", "paper_lemniscate", "pid", kShort, "controller.gains.xy.p=0.3",
       [](ScenarioConfig& c) { c.controller.Params<PidParams>().xy_p = 0.3; }},
      {"controller (tgelqr)", "paper_lemniscate", "tgelqr", kShort, "controller.lqr.max_error.z=0.5",
       [](ScenarioConfig& c) { c.controller.Params<TgElqrParams>().max_position_error.z() = 0.5; }},
      {"controller (se3)", "paper_lemniscate", "se3", kShort, "controller.params.position_frequency_xy=3",
       [](ScenarioConfig& c) { c.controller.Params<Se3Params>().gains.position_frequency_xy = 3.0; }},
      {"controller (mellinger)", "paper_lemniscate", "mellinger", kShort, "controller.params.attitude_damping=0.7",
       [](ScenarioConfig& c) { c.controller.Params<MellingerParams>().gains.attitude_damping = 0.7; }},
      {"controller (indi)", "hardware_like", "indi", kShort, "controller.params.filter_frequency=15",
       [](ScenarioConfig& c) { c.controller.Params<IndiParams>().filter_frequency = 15.0; }},
      {"controller.model", "paper_lemniscate", "tgelqr", kShort, "controller.model.mass=0.07",
       [](ScenarioConfig& c) { c.controller.model.mass = 0.07; }},
      {"reference", "paper_lemniscate", "pid", kShort, "reference.amplitude=1",
       [](ScenarioConfig& c) { std::get<LemniscateParams>(c.reference).amplitude = 1.0; }},
      {"reference_attitude", "paper_lemniscate", "tgelqr", kShort, "reference_attitude=minimum_tilt",
       [](ScenarioConfig& c) { c.sim.reference_attitude = AttitudeMode::kMinimumTilt; }},
      {"initial_state", "paper_lemniscate", "pid", kShort, "initial_state.position_offset=[0.1, 0, 0]",
       [](ScenarioConfig& c) { c.initial_state.position_offset = Vector3d(0.1, 0, 0); }},
      {"integrator", "paper_lemniscate", "pid", kShort, "integrator.rtol=1e-7",
       [](ScenarioConfig& c) { c.sim.integration.cvode.rtol = 1e-7; }},
      {"quaternion_tolerance", "paper_lemniscate", "pid", kShort, "quaternion_tolerance=1e-9",
       [](ScenarioConfig& c) { c.sim.integration.quaternion_tolerance = 1e-9; }},
      {"termination", "paper_lemniscate", "pid", kShort, "termination.max_speed=1",
       [](ScenarioConfig& c) { c.sim.termination.max_speed = 1.0; }},
      {"sensor", "paper_lemniscate", "pid", kShort, "sensor.position_noise=0.01",
       [](ScenarioConfig& c) { c.sim.sensing.truth.position_noise = 0.01; }},
      {"estimator", "hardware_like", "pid", kShort, "estimator.attitude_time_constant=0.5",
       [](ScenarioConfig& c) { c.sim.sensing.estimator.attitude_time_constant = 0.5; }},
      {"estimator sensors", "hardware_like", "pid", kShort, "estimator.gyro.noise_density=0.01",
       [](ScenarioConfig& c) { c.sim.sensing.suite.gyro.noise_density = 0.01; }},
      {"disturbance", "paper_lemniscate", "pid", kShort, "disturbance.force=[0.01, 0, 0]",
       [](ScenarioConfig& c) { c.sim.effects.disturbance.force_I = Vector3d(0.01, 0, 0); }},
      {"plant_mismatch", "paper_lemniscate", "pid", kShort, "plant_mismatch.mass=1.2",
       [](ScenarioConfig& c) { c.plant_mismatch.mass = 1.2; }},
      {"actuator", "paper_lemniscate", "pid", kShort, "actuator.delay_steps=2",
       [](ScenarioConfig& c) { c.sim.effects.actuator.delay_steps = 2; }},
      {"wind (gust)", "hardware_like", "pid", kShort, "wind.gust={start_time: 0.5, length: 1, amplitude: [1, 0, 0]}",
       [](ScenarioConfig& c) {
         DiscreteGust g;
         g.start_time = 0.5;
         g.length = 1.0;
         g.amplitude_I = Vector3d(1, 0, 0);
         c.wind->gust = g;
       }},
      {"wind (dryden)", "hardware_like", "pid", kShort, "wind.dryden.seed=7", [](ScenarioConfig& c) { c.wind->dryden->seed = 7; }},
      {"aerodynamics", "hardware_like", "pid", kShort, "aerodynamics.body_drag=0.003",
       [](ScenarioConfig& c) { c.sim.effects.aerodynamics->body_drag = 0.003; }},
      {"ground", "hardware_like_takeoff", "pid", {"duration=4", "metrics.start=0"}, "ground.stiffness=49",
       [](ScenarioConfig& c) { c.ground->stiffness = 49.0; }},
      {"ground effect", "hardware_like_takeoff", "pid", {"duration=4", "metrics.start=0"}, "ground.ground_effect=true",
       [](ScenarioConfig& c) { c.ground->ground_effect = true; }},
      {"takeoff", "hardware_like_takeoff", "pid", {"duration=4", "metrics.start=0"}, "takeoff.duration=2",
       [](ScenarioConfig& c) { c.takeoff->duration = 2.0; }},
      {"metrics", "paper_lemniscate", "pid", kShort, "metrics.start=1", [](ScenarioConfig& c) { c.metrics.start = 1.0; }},
      {"output", "paper_lemniscate", "pid", kShort, "output.decimation=2", [](ScenarioConfig& c) { c.output.decimation = 2; }},
  };
  for (const Edit& e : edits) ExpectSameFlight(e);
}

// The issue's probe: a 3 m/s headwind on hardware_like (the --set RMSE 0.629305 m, the base
// 0.579361 m; the issue quoted 0.626527 and 0.584014 m, flown before hardware_like's sensors took
// the flight log's vibration and calibration and the estimator's flow stopped correcting v_z,
// docs/hardware.md §7), and sim.ts = 0.01 reaching the PID's integrators.
TEST(ScenarioEdits, TheIssuesProbe) {
  constexpr double kPrintedTol = 5e-7;  // m: the issue quotes six decimals
  const std::string path = SourcePath("scenarios/hardware_like.yaml");
  ScenarioConfig c = LoadScenarioConfig(path, Options("", {}));
  const double base = RunScenario(c).report.metrics.rmse_position_3d;
  c.wind->mean_I = Vector3d(3.0, 0.0, 0.0);
  const RunResult in_code = RunScenario(c);
  const RunResult by_set = RunScenario(LoadScenario(path, Options("", {"wind.mean=[3, 0, 0]"})));
  EXPECT_NEAR(base, 0.579361, kPrintedTol);
  EXPECT_NEAR(by_set.report.metrics.rmse_position_3d, 0.629305, kPrintedTol);
  EXPECT_EQ(in_code.report.metrics.rmse_position_3d, by_set.report.metrics.rmse_position_3d);

  ScenarioConfig hover = LoadScenarioConfig(SourcePath("scenarios/hover.yaml"), Options("pid", {}));
  hover.sim.ts = 0.01;
  const Scenario s(hover);
  EXPECT_EQ(dynamic_cast<const PidController&>(*s.MakeController()).params().ts, 0.01);
  EXPECT_EQ(s.config().sim.ts, 0.01);
}

ConfigError ErrorOf(const ScenarioConfig& c) {
  try {
    Scenario s(c);
  } catch (const ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "accepted";
  return ConfigError("", 0, "", "");
}

TEST(ScenarioEdits, AnInvalidEditIsRefusedWithItsKey) {
  const ScenarioConfig good = LoadScenarioConfig(SourcePath("scenarios/paper_lemniscate.yaml"), Options("pid", {}));
  const std::string origin = "configuration 'paper_lemniscate' (built in code)";
  ScenarioConfig c = good;
  c.vehicle.mass = -1.0;
  ConfigError e = ErrorOf(c);
  EXPECT_EQ(e.file(), origin);
  EXPECT_EQ(e.line(), 0);
  EXPECT_EQ(e.key(), "vehicle.mass");
  EXPECT_EQ(std::string(e.what()), origin + ": vehicle.mass: expected a number > 0, got -1");
  c = good;
  c.sim.duration = 1.0025;  // not a whole number of control periods
  EXPECT_EQ(ErrorOf(c).key(), "duration");
  c = good;
  c.controller.Params<PidParams>().thrust_limit_fraction = 1.5;
  EXPECT_EQ(ErrorOf(c).key(), "controller.gains.altitude.thrust_limit_fraction");
  c = good;
  c.sim.environment.wind = WindParams{};  // built from `wind`, not configured
  EXPECT_EQ(ErrorOf(c).key(), "sim.environment.wind");
  c = good;
  c.initial_state.mode = InitialMode::kOnGround;  // needs `ground`
  EXPECT_EQ(ErrorOf(c).key(), "initial_state.mode");
}

// resolved.yaml leaves a key or section declared omit_default out while it holds its default (so a
// nominal configuration is written as before the key existed), and writes it, a section whole, as
// soon as one value differs.
TEST(ScenarioEdits, TheResolvedYamlOmitsOnlyDefaultsDeclaredSo) {
  const auto resolved = [](std::vector<std::string> sets) {
    return ResolvedYaml(LoadScenario(SourcePath("scenarios/hover.yaml"), Options("pid", std::move(sets))).config());
  };
  const std::string nominal = resolved({});
  for (const char* omitted : {"\n  timeout:", "\nplant_mismatch:", "\nactuator:", "\nestimator:", "\n  format:"})
    EXPECT_EQ(nominal.find(omitted), std::string::npos) << omitted << " in\n" << nominal;
  EXPECT_NE(nominal.find("\n  decimation: 1\n"), std::string::npos) << "a default not declared so is written";
  const std::string set = resolved({"controller.timeout=0.5", "plant_mismatch.mass=1.1", "actuator.delay_steps=1",
                                    "output.format=npy"});
  EXPECT_NE(set.find("\n  timeout: 0.5\n"), std::string::npos) << set;
  EXPECT_NE(set.find("\nplant_mismatch:\n  mass: 1.1\n  inertia: 1\n"), std::string::npos) << set;
  EXPECT_NE(set.find("\nactuator:\n  delay_steps: 1\n"), std::string::npos) << set;
  EXPECT_NE(set.find("\n  format: npy\n"), std::string::npos) << set;
  // A value set back to its default leaves its section out again.
  EXPECT_EQ(resolved({"plant_mismatch.mass=1", "actuator.delay_steps=0"}), nominal);
}

}  // namespace
}  // namespace mambosim
