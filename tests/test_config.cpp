// Strict configuration: every bad input is one clear error naming file, key path and line, and
// resolved.yaml reproduces a run bit for bit (docs/design.md §7).
#include <filesystem>
#include <fstream>
#include <functional>

#include <sys/stat.h>

#include <gtest/gtest.h>

#include <mambosim/trajectory/min_snap.h>

#include <mambosim/scenario/output.h>
#include "mambo_table.h"
#include "test_helpers.h"

namespace mambosim {
namespace {
namespace fs = std::filesystem;
using testing::LoadShipped;
using testing::ScenarioLoadError;
using testing::SourcePath;

class ConfigErrors : public testing::TempDirTest {
 protected:
  // A scenario that uses the shipped vehicle and controller, with `body` appended.
  std::string Write(const std::string& body, const std::string& name = "s.yaml") {
    const fs::path p = dir_ / name;
    std::ofstream(p) << "vehicle: " << SourcePath("configs/vehicles/mambo.yaml") << "\n"
                     << "controller: " << SourcePath("configs/controllers/pid.yaml") << "\n"
                     << body;
    return p.string();
  }
  static constexpr const char* kGood =
      "duration: 2.0\n"
      "reference:\n"
      "  type: hover\n"
      "  position: [0, 0, -1]\n";
};

TEST_F(ConfigErrors, GoodFileLoads) { EXPECT_NO_THROW(LoadScenarioConfig(Write(kGood))); }

TEST_F(ConfigErrors, UnknownKeyNamesFileKeyAndLine) {
  const std::string p = Write(std::string(kGood) + "  amplitud: 3\n");
  const ConfigError e = ScenarioLoadError(p);
  EXPECT_EQ(e.file(), p);
  EXPECT_EQ(e.key(), "reference.amplitud");
  EXPECT_EQ(e.line(), 7);
  EXPECT_NE(std::string(e.what()).find("unknown key"), std::string::npos) << e.what();
  EXPECT_NE(std::string(e.what()).find("position"), std::string::npos) << "lists the known keys: " << e.what();
}

TEST_F(ConfigErrors, WrongType) {
  const ConfigError e = ScenarioLoadError(Write("duration: fast\nreference: {type: hover, position: [0, 0, -1]}\n"));
  EXPECT_EQ(e.key(), "duration");
  EXPECT_EQ(e.line(), 3);
  EXPECT_NE(std::string(e.what()).find("'fast'"), std::string::npos) << e.what();
  const ConfigError v = ScenarioLoadError(Write("duration: 2\nreference: {type: hover, position: [0, -1]}\n"));
  EXPECT_EQ(v.key(), "reference.position");
  EXPECT_NE(std::string(v.what()).find("3 numbers"), std::string::npos) << v.what();
}

TEST_F(ConfigErrors, OutOfRangeAndNonFinite) {
  const ConfigError e = ScenarioLoadError(Write(std::string(kGood) + "integrator: {rtol: 0.5}\n"));
  EXPECT_EQ(e.key(), "integrator.rtol");
  EXPECT_EQ(e.line(), 7);
  const ConfigError neg = ScenarioLoadError(Write("duration: -1\nreference: {type: hover, position: [0, 0, -1]}\n"));
  EXPECT_EQ(neg.key(), "duration");
  const ConfigError inf = ScenarioLoadError(Write("duration: .inf\nreference: {type: hover, position: [0, 0, -1]}\n"));
  EXPECT_EQ(inf.key(), "duration");
  const ConfigError nan = ScenarioLoadError(Write("duration: 1\nreference: {type: hover, position: [0, .nan, -1]}\n"));
  EXPECT_EQ(nan.key(), "reference.position[1]");
}

TEST_F(ConfigErrors, ErrorsInsideIncludedFilesNameThatFile) {
  // A vehicle file with a bad mass: the error names the vehicle file and its line.
  const fs::path vehicle = dir_ / "bad_vehicle.yaml";
  std::string text = testing::ReadFile(SourcePath("configs/vehicles/mambo.yaml"));
  const auto at = text.find("mass: 0.063");
  text.replace(at, 11, "mass: -0.063");
  std::ofstream(vehicle) << text;
  const fs::path scen = dir_ / "s.yaml";
  std::ofstream(scen) << "vehicle: bad_vehicle.yaml\ncontroller: " << SourcePath("configs/controllers/pid.yaml") << "\n" << kGood;
  const ConfigError e = ScenarioLoadError(scen.string());
  EXPECT_EQ(e.file(), vehicle.string());
  EXPECT_EQ(e.key(), "vehicle.mass");
  EXPECT_EQ(e.line(), static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(at), '\n')) + 1);
}

TEST_F(ConfigErrors, MissingRequiredKey) {
  const ConfigError e = ScenarioLoadError(Write("reference: {type: hover, position: [0, 0, -1]}\n"));
  EXPECT_EQ(e.key(), "duration");
  EXPECT_NE(std::string(e.what()).find("missing required key"), std::string::npos);
}

TEST_F(ConfigErrors, YamlSyntaxError) {
  const ConfigError e = ScenarioLoadError(Write("duration: 2\nreference: {type: hover, position: [0, 0, -1]\n"));
  EXPECT_NE(std::string(e.what()).find("YAML syntax error"), std::string::npos) << e.what();
  EXPECT_GT(e.line(), 0);
}

TEST_F(ConfigErrors, MissingFiles) {
  const ConfigError e = ScenarioLoadError((dir_ / "nope.yaml").string());
  EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos);
  const fs::path scen = dir_ / "s.yaml";
  std::ofstream(scen) << "vehicle: no_such_vehicle.yaml\n" << kGood;
  const ConfigError v = ScenarioLoadError(scen.string());
  EXPECT_EQ(v.file(), scen.string());
  EXPECT_EQ(v.key(), "vehicle");
  EXPECT_NE(std::string(v.what()).find("no_such_vehicle.yaml"), std::string::npos);
}

TEST_F(ConfigErrors, BadEnumListsTheChoices) {
  const ConfigError e = ScenarioLoadError(Write(std::string(kGood) + "integrator: {method: rk4}\n"));
  EXPECT_EQ(e.key(), "integrator.method");
  EXPECT_NE(std::string(e.what()).find("adams, bdf"), std::string::npos) << e.what();
}

TEST_F(ConfigErrors, OverridesAreValidatedAndNamed) {
  LoadOptions o;
  o.overrides = {"vehicle.mas=0.07"};
  const ConfigError e = ScenarioLoadError(Write(kGood), o);
  EXPECT_EQ(e.key(), "vehicle.mas");
  EXPECT_EQ(e.file(), "--set vehicle.mas=0.07");
  o.overrides = {"vehicle.mass=heavy"};
  EXPECT_EQ(ScenarioLoadError(Write(kGood), o).file(), "--set vehicle.mass=heavy");
  o.overrides = {"vehicle.mass=0.07"};
  EXPECT_DOUBLE_EQ(LoadScenarioConfig(Write(kGood), o).vehicle.mass, 0.07);
  o.overrides = {"novalue"};
  EXPECT_NE(std::string(ScenarioLoadError(Write(kGood), o).what()).find("KEY=VALUE"), std::string::npos);
}

TEST_F(ConfigErrors, OutputFormatIsCsvOrNpy) {
  const ConfigError e = ScenarioLoadError(Write(std::string(kGood) + "output:\n  format: hdf5\n"));
  EXPECT_EQ(e.key(), "output.format");
  EXPECT_EQ(e.line(), 8);
  EXPECT_NE(std::string(e.what()).find("expected one of csv, npy"), std::string::npos) << e.what();
  EXPECT_EQ(LoadScenarioConfig(Write(kGood)).output.format, TimeseriesFormat::kCsv);
  EXPECT_EQ(LoadScenarioConfig(Write(std::string(kGood) + "output: {format: npy}\n")).output.format, TimeseriesFormat::kNpy);
}

TEST_F(ConfigErrors, ControllerSelectionByName) {
  LoadOptions o;
  o.controller = "no_such_controller";
  o.search_dirs = {MAMBOSIM_SOURCE_DIR};
  EXPECT_NE(std::string(ScenarioLoadError(Write(kGood), o).what()).find("no_such_controller"), std::string::npos);
  o.controller = "pid";
  EXPECT_EQ(LoadScenarioConfig(Write(kGood), o).controller.name, "pid");
}

// --controller NAME is looked for in the scenario's folder, its parent and the search directories
// given, nowhere else: not in a grandparent, not in the current directory unless it is given.
TEST_F(ConfigErrors, ControllerNamesAreLookedForInExplicitDirectoriesOnly) {
  fs::create_directories(dir_ / "project" / "scenarios" / "deep");
  fs::create_directories(dir_ / "other" / "configs" / "controllers");
  fs::create_directories(dir_ / "configs" / "controllers");
  fs::copy_file(SourcePath("configs/controllers/tgelqr.yaml"), dir_ / "configs" / "controllers" / "mine.yaml");
  fs::copy_file(SourcePath("configs/controllers/tgelqr.yaml"), dir_ / "other" / "configs" / "controllers" / "theirs.yaml");
  const std::string deep = Write(kGood, "project/scenarios/deep/s.yaml");
  LoadOptions o;
  o.controller = "mine";
  // GIVEN mine.yaml three folders above the scenario THEN it is not found, and the error lists
  // the folders searched
  const std::string what = ScenarioLoadError(deep, o).what();
  EXPECT_NE(what.find((dir_ / "project" / "scenarios" / "deep").string()), std::string::npos) << what;
  EXPECT_NE(what.find((dir_ / "project" / "scenarios").string() + " "), std::string::npos) << what;
  EXPECT_EQ(what.find((dir_ / "project").string() + ","), std::string::npos) << what;
  // WHEN its folder is given as a search directory THEN it is
  o.search_dirs = {dir_.string()};
  EXPECT_EQ(LoadScenarioConfig(deep, o).controller.name, "mine");
  // AND the scenario's parent folder is searched without being given
  fs::create_directories(dir_ / "project" / "configs" / "controllers");
  fs::copy_file(SourcePath("configs/controllers/pid.yaml"), dir_ / "project" / "configs" / "controllers" / "near.yaml");
  o.controller = "near";
  o.search_dirs = {};
  EXPECT_EQ(LoadScenarioConfig(Write(kGood, "project/scenarios/s.yaml"), o).controller.name, "near");
  o.controller = "theirs";
  EXPECT_THROW(LoadScenarioConfig(Write(kGood, "project/scenarios/s.yaml"), o), ConfigError);
}

TEST_F(ConfigErrors, WaypointErrorsAndInfeasibleTrajectoriesAreConfigErrors) {
  const std::string head = "duration: 5\nreference:\n  type: waypoints\n";
  const ConfigError one = ScenarioLoadError(Write(head + "  waypoints: [[0, 0, -1]]\n"));
  EXPECT_EQ(one.key(), "reference");
  EXPECT_NE(std::string(one.what()).find("at least 2 waypoints"), std::string::npos) << one.what();
  const ConfigError dup = ScenarioLoadError(Write(head + "  waypoints: [[0, 0, -1], [1, 0, -1], [1, 0, -1]]\n"));
  EXPECT_NE(std::string(dup.what()).find("[2]"), std::string::npos) << dup.what();
  const ConfigError times = ScenarioLoadError(Write(head + "  waypoints: [[0, 0, -1], [1, 0, -1], [2, 0, -1]]\n  times: [0, 2, 2]\n"));
  EXPECT_NE(std::string(times.what()).find("times[2]"), std::string::npos) << times.what();
  // A 2 m climb in 1 s needs more thrust than the Mambo has: said where and by how much.
  const ConfigError fast = ScenarioLoadError(Write(head + "  waypoints: [[0, 0, -0.5], [0, 0, -2.5]]\n  times: [0, 1]\n"));
  EXPECT_EQ(fast.key(), "reference");
  EXPECT_NE(std::string(fast.what()).find("cannot fly"), std::string::npos) << fast.what();
  EXPECT_NE(std::string(fast.what()).find("exceeds the maximum"), std::string::npos) << fast.what();
  EXPECT_NE(std::string(fast.what()).find("%"), std::string::npos) << fast.what();
}

TEST_F(ConfigErrors, ReviewFindingsAreConfigErrors) {
  // Spin must be ±1; a duplicated key is not silently dropped; duration is whole periods;
  // the metrics window must overlap the run.
  LoadOptions o;
  o.overrides = {"vehicle.spin=[1, 0, 1, -1]"};
  EXPECT_EQ(ScenarioLoadError(Write(kGood), o).key(), "vehicle.spin[1]");
  o.overrides = {"vehicle.spin=[1, 1, 1, 1]"};
  EXPECT_NE(std::string(ScenarioLoadError(Write(kGood), o).what()).find("singular allocation"), std::string::npos);
  const ConfigError dup = ScenarioLoadError(Write(std::string(kGood) + "duration: 3.0\n"));
  EXPECT_EQ(dup.key(), "duration");
  EXPECT_EQ(dup.line(), 7);
  EXPECT_NE(std::string(dup.what()).find("twice"), std::string::npos);
  o.overrides = {"duration=0.0126"};
  EXPECT_EQ(ScenarioLoadError(Write(kGood), o).key(), "duration");
  o.overrides = {"duration=1", "control_period=0.3"};
  EXPECT_EQ(ScenarioLoadError(Write(kGood), o).key(), "duration");
  o.overrides = {"metrics.start=50"};
  EXPECT_EQ(ScenarioLoadError(Write(kGood), o).key(), "metrics.start");
}

TEST_F(ConfigErrors, EstimatorKeysAreCheckedAgainstTheEstimatorType) {
  // Sensor keys with the truth estimator would do nothing: an error naming the key.
  const ConfigError truth = ScenarioLoadError(Write(std::string(kGood) + "estimator:\n  type: truth\n  gyro: {noise_density: 1.0e-4}\n"));
  EXPECT_EQ(truth.key(), "estimator.gyro");
  EXPECT_EQ(truth.line(), 9);
  EXPECT_NE(std::string(truth.what()).find("no effect"), std::string::npos) << truth.what();
  // The truth-only sensor: section's noise with an estimator in the loop.
  const ConfigError both = ScenarioLoadError(Write(std::string(kGood) + "estimator: {type: simulink}\nsensor: {position_noise: 0.01}\n"));
  EXPECT_EQ(both.key(), "sensor");
  // A sensor faster than the control loop reads.
  const ConfigError fast = ScenarioLoadError(Write(std::string(kGood) + "estimator:\n  type: simulink\n  optical_flow: {rate: 300}\n"));
  EXPECT_EQ(fast.key(), "estimator.optical_flow.rate");
  EXPECT_EQ(fast.line(), 9);
  // Motion-capture estimation without the motion capture.
  const ConfigError mocap = ScenarioLoadError(Write(std::string(kGood) + "estimator: {type: mocap}\n"));
  EXPECT_EQ(mocap.key(), "estimator.mocap.enabled");
  // Through --set, the error names the override.
  LoadOptions o;
  o.overrides = {"estimator.sonar.dropout_probability=1.5"};
  const ConfigError set = ScenarioLoadError(Write(std::string(kGood) + "estimator: {type: simulink}\n"), o);
  EXPECT_EQ(set.key(), "estimator.sonar.dropout_probability");
  EXPECT_NE(set.file().find("--set"), std::string::npos) << set.file();
}

TEST_F(ConfigErrors, RelationsBetweenValuesAreCheckedAndBlameTheOverride) {
  // Each value alone is in range; together they are not (issue: sonar range 5..1 m was accepted,
  // and feet above the centre of mass).
  const ConfigError sonar =
      ScenarioLoadError(Write(std::string(kGood) + "estimator:\n  type: simulink\n  sonar: {min_range: 5, max_range: 1}\n"));
  EXPECT_EQ(sonar.key(), "estimator.sonar.min_range");
  EXPECT_NE(std::string(sonar.what()).find("estimator.sonar.min_range (5 m) must be below max_range (1 m)"), std::string::npos) << sonar.what();
  LoadOptions o;
  o.overrides = {"ground.foot_height=-1"};
  EXPECT_EQ(ScenarioLoadError(Write(std::string(kGood) + "ground: {}\n"), o).key(), "ground.foot_height");
  // A relation broken by an override names the override, not the other value's file line.
  o.overrides = {"vehicle.command_min=500"};
  const ConfigError cmd = ScenarioLoadError(Write(kGood), o);
  EXPECT_EQ(cmd.file(), "--set vehicle.command_min=500");
  EXPECT_EQ(cmd.line(), 0);
  EXPECT_EQ(cmd.key(), "vehicle.command_min");
  o.overrides = {"estimator.sonar.max_range=0.1"};
  const ConfigError range = ScenarioLoadError(
      Write(std::string(kGood) + "estimator:\n  type: simulink\n  sonar: {min_range: 0.2}\n"), o);
  EXPECT_EQ(range.file(), "--set estimator.sonar.max_range=0.1");
}

TEST_F(ConfigErrors, WaypointCountIsBoundedAndShortSegmentsAreChecked) {
  const std::string head = "duration: 5\nreference:\n  type: waypoints\n  waypoints: [";
  std::string many;
  for (std::size_t i = 0; i <= kMaxWaypoints; ++i) many += (i ? ", [" : "[") + std::to_string(i % 7) + ", 0, -1]";
  const ConfigError big = ScenarioLoadError(Write(head + many + "]\n"));
  EXPECT_EQ(big.key(), "reference");
  EXPECT_NE(std::string(big.what()).find("at most 10000 waypoints, got 10001"), std::string::npos) << big.what();
  // Two 1 ms segments between 5 ms control instants: the samples see only the holds.
  const ConfigError fast = ScenarioLoadError(Write(head + "[0, 0, -1], [0.1, 0, -1], [0.2, 0, -1]]\n  times: [0, 0.001, 0.002]\n"));
  EXPECT_EQ(fast.key(), "reference");
  EXPECT_NE(std::string(fast.what()).find("cannot fly"), std::string::npos) << fast.what();
  // Inputs whose arithmetic would not be finite (an error said "commanded acceleration (-nan, ...)"
  // with no key): bounded, and named.
  const std::string three = head + "[0, 0, -1], [0.1, 0, -1], [0.2, 0, -1]]\n";
  for (const auto& [text, needle] : std::vector<std::pair<std::string, std::string>>{
           {three + "  time_factor: 1e300\n", "time_factor = 1e+300 is above its bound 1000"},
           {three + "  min_segment_time: 1e300\n", "min_segment_time = 1e+300 s is above its bound"},
           {three + "  times: [0, 1e-300, 2e-300]\n", "times[1] − times[0] = 1e-300 s is shorter than 1e-06 s"},
           {head + "[0, 0, -1], [1e300, 0, -1]]\n", "waypoints_I[1]"}}) {
    const ConfigError e = ScenarioLoadError(Write(text));
    EXPECT_EQ(e.key(), "reference") << e.what();
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find("nan"), std::string::npos) << e.what();
  }
}

TEST_F(ConfigErrors, EveryFileValuedSectionTakesAFileThroughSet) {
  // --set vehicle=FILE and --set controller=FILE load the file as --set estimator=FILE does (and as
  // the scenario's own `vehicle: FILE` does), instead of "expected a mapping".
  const fs::path heavy = dir_ / "heavy.yaml";
  {
    std::ifstream in(SourcePath("configs/vehicles/mambo.yaml"));
    std::ofstream out(heavy);
    std::string line;
    while (std::getline(in, line)) out << (line.rfind("mass:", 0) == 0 ? "mass: 0.07" : line) << "\n";
  }
  LoadOptions o;
  o.overrides = {"vehicle=" + heavy.string()};
  const ScenarioConfig c = LoadScenarioConfig(Write(kGood), o);
  EXPECT_EQ(c.vehicle.mass, 0.07);
  o.overrides = {"vehicle=" + heavy.string(), "vehicle.mass=0.08"};  // a later key changes the file's value
  EXPECT_EQ(LoadScenarioConfig(Write(kGood), o).vehicle.mass, 0.08);
  o.overrides = {"controller=" + SourcePath("configs/controllers/tgelqr.yaml")};
  EXPECT_EQ(LoadScenarioConfig(Write(kGood), o).controller.type, "tgelqr");
  o.overrides = {"vehicle=" + (dir_ / "missing.yaml").string()};
  EXPECT_NE(std::string(ScenarioLoadError(Write(kGood), o).what()).find("missing.yaml"), std::string::npos);
}

TEST(Config, SectionErrorsCausedByOverridesNameThem) {
  try {
    LoadShipped("waypoints_minsnap", "", {"reference.yaw_deg=[0, 30, -170, 90]"});
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("--set reference.yaw_deg="), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("4 entries for 7 waypoints"), std::string::npos) << e.what();
  }
}

TEST_F(ConfigErrors, SectionAndTypeErrorsCausedByAnOverrideNameIt) {
  // Issue 25 item 10: each of these broke a section as a whole (a singular allocation, a duration
  // that is no whole number of periods, the keys of another reference or controller type, an
  // unreadable file) and was blamed on a file line the override never touched. The README: an
  // override's error names the override.
  const std::string hover = SourcePath("scenarios/hover.yaml");
  const auto blame = [&](const std::string& override_spec) {
    LoadOptions o;
    o.overrides = {override_spec};
    o.search_dirs = {MAMBOSIM_SOURCE_DIR};
    return ScenarioLoadError(hover, o);
  };
  for (const auto& [spec, key] : std::vector<std::pair<std::string, std::string>>{
           {"vehicle.spin=[1,1,1,1]", "vehicle.spin"},
           {"control_period=0.003", "control_period"},
           {"reference.type=circle", "reference.type"},
           {"controller.type=tgelqr", "controller.type"},
           {"vehicle.command_min=500", "vehicle.command_min"}}) {
    const ConfigError e = blame(spec);
    EXPECT_EQ(e.file(), "--set " + spec) << e.what();
    EXPECT_EQ(e.line(), 0) << e.what();
    EXPECT_EQ(e.key(), key) << e.what();
  }
  // The error still says what is wrong (the other type's key, the relation).
  EXPECT_NE(std::string(blame("reference.type=circle").what()).find("at reference."), std::string::npos);
  EXPECT_NE(std::string(blame("control_period=0.003").what()).find("whole number"), std::string::npos);
  // A file named by --set that cannot be read (a FIFO would block; a directory is not a file) is
  // that override's error, not the scenario's.
  const fs::path fifo = dir_ / "fifo.yaml";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  for (const std::string& spec : {"estimator=" + fifo.string(), "vehicle=" + dir_.string()}) {
    const ConfigError e = blame(spec);
    EXPECT_EQ(e.file(), "--set " + spec) << e.what();
  }
  // Once read, a file named by --set is blamed on its own lines.
  const fs::path bad = dir_ / "bad_vehicle.yaml";
  {
    std::ifstream in(SourcePath("configs/vehicles/mambo.yaml"));
    std::ofstream out(bad);
    std::string line;
    while (std::getline(in, line)) out << (line.rfind("mass:", 0) == 0 ? "mass: -1" : line) << "\n";
  }
  const ConfigError e = blame("vehicle=" + bad.string());
  EXPECT_EQ(e.file(), bad.string()) << e.what();
  EXPECT_GT(e.line(), 0) << e.what();
  EXPECT_EQ(e.key(), "vehicle.mass") << e.what();
  // Two overrides inside a section that is wrong as a whole: both are named.
  LoadOptions two;
  two.overrides = {"vehicle.spin=[1,1,1,1]", "vehicle.mass=0.07"};
  two.search_dirs = {MAMBOSIM_SOURCE_DIR};
  const ConfigError both = ScenarioLoadError(hover, two);
  EXPECT_NE(both.file().find("--set vehicle.spin="), std::string::npos) << both.what();
  EXPECT_NE(both.file().find("--set vehicle.mass="), std::string::npos) << both.what();
}

TEST(Config, ShippedMamboIsTheDesignTable) {
  // GIVEN configs/vehicles/mambo.yaml as the loader builds it, and docs/design.md §2's table
  const VehicleParams loaded = testing::MamboParams();
  const VehicleParams table = testing::MamboTableParams();
  // THEN they are the same vehicle (the model tests use the table without the loader).
  // Both evaluate the same formulas, possibly in another order: a few ulps.
  constexpr double kRelTol = 1e-14;
  auto near = [&](double a, double b) { return std::abs(a - b) <= kRelTol * std::abs(b); };
  EXPECT_TRUE(near(loaded.mass, table.mass));
  EXPECT_TRUE(loaded.inertia.isApprox(table.inertia, kRelTol));
  for (int i = 0; i < 4; ++i) {
    EXPECT_TRUE(loaded.rotor_position_B[i].isApprox(table.rotor_position_B[i], kRelTol)) << i;
    EXPECT_EQ(loaded.spin[i], table.spin[i]) << i;
  }
  EXPECT_TRUE(near(loaded.thrust_coefficient, table.thrust_coefficient)) << loaded.thrust_coefficient;
  EXPECT_TRUE(near(loaded.torque_coefficient, table.torque_coefficient)) << loaded.torque_coefficient;
  EXPECT_EQ(loaded.command_to_speed_sq, table.command_to_speed_sq);
  EXPECT_EQ(loaded.command_min, table.command_min);
  EXPECT_EQ(loaded.command_max, table.command_max);
  EXPECT_EQ(loaded.motor_time_constant, table.motor_time_constant);
  EXPECT_EQ(loaded.gravity, table.gravity);
}

TEST(Config, PidIntegratorRunsAtTheControlPeriod) {
  const auto ts = [](const Scenario& s) { return dynamic_cast<const PidController&>(*s.MakeController()).params().ts; };
  LoadOptions o;
  o.controller = "pid";
  o.search_dirs = {MAMBOSIM_SOURCE_DIR};
  const std::string hover = SourcePath("scenarios/hover.yaml");
  EXPECT_DOUBLE_EQ(ts(LoadScenario(hover, o)), 0.005);
  o.overrides = {"control_period=0.01"};
  EXPECT_DOUBLE_EQ(ts(LoadScenario(hover, o)), 0.01);
}

// ---- ScenarioLoader: a sweep's cached loads equal LoadScenario's, errors included. ----

// Everything a load decides: the resolved file and the names that are not in it.
std::string Fingerprint(const ScenarioConfig& c) {
  return c.source_file + "\n" + c.name + "\n" + c.controller.name + "\n" + ResolvedYaml(c);
}

TEST(ScenarioLoader, EqualsLoadScenarioOnEveryShippedScenarioAndController) {
  const ScenarioLoader loader;
  for (const char* name : {"hover", "step_x", "step_y", "paper_lemniscate", "lemniscate_aggressive", "circle_yaw",
                           "waypoints_minsnap"}) {
    for (const char* controller : {"pid", "tgelqr", "tgelqr_integral"}) {
      for (const std::vector<std::string>& overrides :
           {std::vector<std::string>{}, {"vehicle.mass=0.0701", "integrator.method=bdf"}, {"vehicle.mass=0.058"}}) {
        LoadOptions o;
        o.controller = controller;
        o.overrides = overrides;
        o.search_dirs = {MAMBOSIM_SOURCE_DIR};
        const std::string path = SourcePath(std::string("scenarios/") + name + ".yaml");
        const std::string want = Fingerprint(LoadScenarioConfig(path, o));
        // Twice: the first fills the cache, the second is served from it.
        EXPECT_EQ(Fingerprint(loader.Load(path, o).config()), want) << name << " " << controller;
        EXPECT_EQ(Fingerprint(loader.Load(path, o).config()), want) << name << " " << controller;
      }
    }
  }
}

// The error each way of loading throws, as "file:line: key: what".
std::string ErrorText(const std::function<void()>& load) {
  try {
    load();
  } catch (const ConfigError& e) {
    return e.file() + ":" + std::to_string(e.line()) + ": " + e.key() + ": " + e.what();
  }
  return "no ConfigError";
}

TEST(ScenarioLoader, RejectsWhatLoadScenarioRejectsWithTheSameFileLineAndKey) {
  const ScenarioLoader loader;
  const std::string path = SourcePath("scenarios/paper_lemniscate.yaml");
  auto options = [](std::vector<std::string> overrides) {
    LoadOptions o;
    o.overrides = std::move(overrides);
    o.search_dirs = {MAMBOSIM_SOURCE_DIR};
    return o;
  };
  // A feasible load first, so that the cache holds this reference's thrust samples.
  ASSERT_NO_THROW(loader.Load(path, options({})));
  for (const std::vector<std::string>& overrides : {
           std::vector<std::string>{"vehicle.mass=-1"},
           {"vehicle.mass=0.2"},               // too heavy for its rotors: the cached samples, another mass
           {"reference.amplitude=40"},         // another reference: must not reuse the cached samples
           {"reference.frequency=3"},
           {"reference.bogus=1"},
           {"metrics.start=99"},               // a check whose error carries the file's line
           {"duration=0.0071"}}) {
    const LoadOptions o = options(overrides);
    const std::string want = ErrorText([&] { LoadScenarioConfig(path, o); });
    EXPECT_NE(want, "no ConfigError") << overrides[0];
    EXPECT_EQ(ErrorText([&] { loader.Load(path, o); }), want);
  }
  // Only the reference's thrust samples are shared: a heavier plant is still checked against them.
  EXPECT_NO_THROW(loader.Load(path, options({"reference.amplitude=1.0"})));
  EXPECT_NE(ErrorText([&] { loader.Load(path, options({"reference.amplitude=1.0", "vehicle.mass=0.2"})); }),
            "no ConfigError");
}

TEST_F(ConfigErrors, ScenarioLoaderReportsErrorsInTheFilesWithTheirLines) {
  const std::string path = Write(std::string(kGood) + "metrics:\n  start: 5.0\n");
  const ScenarioLoader loader;
  const std::string want = ErrorText([&] { LoadScenarioConfig(path); });
  EXPECT_NE(want.find(":8: metrics.start"), std::string::npos) << want;
  EXPECT_EQ(ErrorText([&] { loader.Load(path, {}); }), want);
  EXPECT_EQ(ErrorText([&] { loader.Load(path, {}); }), want);
}

TEST(Resolved, ReproducesEveryShippedScenarioBitForBit) {
  const fs::path dir = fs::temp_directory_path() / ("mambosim_resolved_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  for (const char* name : {"hover", "step_x", "paper_lemniscate", "waypoints_minsnap"}) {
    // GIVEN a run with overrides that exercise degrees, optionals and non-default enums
    const std::string yaw = std::string(name) == "waypoints_minsnap" ? "reference.yaw_deg=[0, 10.1, 90, 180, -135, -45, 33.3]"
                                                                     : "reference.yaw_deg=33.3";
    ScenarioConfig c = LoadShipped(name, "", {yaw, "integrator.method=bdf", "duration=3",
                                              "controller.model.mass=0.0651", "sensor.position_noise=0.001"});
    const RunResult a = RunScenario(c);
    const fs::path file = dir / (std::string(name) + ".yaml");
    WriteFileAtomic(file.string(), ResolvedYaml(c));
    // WHEN the resolved file is run
    const ScenarioConfig again = LoadScenarioConfig(file.string());
    const RunResult b = RunScenario(again);
    // THEN the time series are identical to the byte, and so is the resolved file itself.
    EXPECT_EQ(TimeseriesCsv(a.sim.log, 1), TimeseriesCsv(b.sim.log, 1)) << name;
    EXPECT_EQ(ResolvedYaml(c), ResolvedYaml(again)) << name;
  }
  fs::remove_all(dir);
}

TEST(Resolved, StringsWithQuotesBackslashesAndLineBreaksRoundTrip) {
  // GIVEN a vehicle name no plain YAML scalar could hold (scenario and controller names become
  // directory names and may hold no control characters: test_robustness.cpp)
  ScenarioConfig c = LoadShipped("hover");
  c.vehicle.name = "a \"quoted\" C:\\path\n\tline 2 \x01 é";
  // WHEN resolved.yaml is written and read back
  const fs::path file = fs::temp_directory_path() / ("mambosim_quoted_" + std::to_string(::getpid()) + ".yaml");
  WriteFileAtomic(file.string(), ResolvedYaml(c));
  const ScenarioConfig again = LoadScenarioConfig(file.string());
  fs::remove(file);
  // THEN the name comes back byte for byte
  EXPECT_EQ(again.vehicle.name, c.vehicle.name);
}

// ---- Scenario-level vehicle/controller values beside `file:`, and plant-only perturbations. ----

class NominalModel : public testing::TempDirTest {
 protected:
  std::string Write(const std::string& vehicle, const std::string& controller) {
    const fs::path p = dir_ / "s.yaml";
    std::ofstream(p) << "duration: 10.0\n"
                     << "vehicle: {file: " << SourcePath("configs/vehicles/mambo.yaml") << vehicle << "}\n"
                     << "controller: {file: " << SourcePath("configs/controllers/pid.yaml") << controller << "}\n"
                     << "reference: {type: hover, position: [0, 0, -1]}\n";
    return p.string();
  }
  static constexpr double kMambo = 0.063;         // kg, configs/vehicles/mambo.yaml
};

TEST_F(NominalModel, KeysBesideFileOverrideTheFileAndModelNominalKeepsIt) {
  // GIVEN the shipped Mambo with a heavier mass written in the scenario, and model: nominal.
  const ScenarioConfig c = LoadScenarioConfig(Write(", mass: 0.07245", ", model: nominal"));
  // THEN the plant is heavier while the controller believes the file's vehicle.
  EXPECT_EQ(c.vehicle.mass, 0.07245);
  ASSERT_TRUE(c.controller.model.mass.has_value());
  EXPECT_EQ(*c.controller.model.mass, kMambo);
  EXPECT_EQ(*c.controller.model.inertia_diag, LoadShipped("hover").vehicle.inertia_diag);
  // Without it the controller learns the plant (the model section is empty).
  EXPECT_FALSE(LoadScenarioConfig(Write(", mass: 0.07245", "")).controller.model.mass.has_value());
}

TEST_F(NominalModel, OneSetLinePerturbsOnlyThePlant) {
  const ScenarioConfig c = LoadShipped("hover", "pid", {"vehicle.mass=0.07245", "vehicle.inertia=[6e-5, 7e-5, 1.1e-4]",
                                                        "controller.model=nominal"});
  EXPECT_EQ(c.vehicle.mass, 0.07245);
  EXPECT_EQ(c.vehicle.inertia_diag.x(), 6e-5);
  EXPECT_EQ(*c.controller.model.mass, kMambo);
  EXPECT_EQ(c.controller.model.inertia_diag->x(), LoadShipped("hover").vehicle.inertia_diag.x());
  // resolved.yaml holds the model as numbers and reproduces it.
  const fs::path r = dir_ / "resolved.yaml";
  std::ofstream(r) << ResolvedYaml(c);
  const ScenarioConfig again = LoadScenarioConfig(r.string());
  EXPECT_EQ(*again.controller.model.mass, kMambo);
  EXPECT_EQ(again.vehicle.mass, 0.07245);
}

TEST_F(NominalModel, ErrorsNameTheScenarioLineAndKey) {
  const std::string p = Write(", mas: 0.07", "");
  try {
    LoadScenarioConfig(p);
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), p);
    EXPECT_EQ(e.line(), 2);
    EXPECT_EQ(e.key(), "vehicle.mas");
  }
  try {
    LoadScenarioConfig(Write(", mass: -1", ""));
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), p);
    EXPECT_EQ(e.line(), 2);
    EXPECT_EQ(e.key(), "vehicle.mass");
  }
  try {  // the model cannot represent a changed geometry: an error, not a silent learn
    LoadShipped("hover", "pid", {"vehicle.arm_length=0.07", "controller.model=nominal"});
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("vehicle.arm_length"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("--set vehicle.arm_length=0.07"), std::string::npos) << e.what();
  }
  try {
    LoadShipped("hover", "pid", {"controller.model=nominl"});
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("or nominal"), std::string::npos) << e.what();
  }
}

TEST_F(NominalModel, HoverSagsByTheWeightTheControllerDoesNotKnow) {
  // GIVEN the Simulink PID hovering a plant 15 % heavier than its model. Its altitude loop
  // F = 0.8 (z_ref − z) − 0.3 v_z − m_model g (docs/design.md §5.1) balances the weight m g at
  // z − z_ref = (m − m_model) g / 0.8: 0.1159 m lower (NED: +z).
  const ScenarioConfig nominal = LoadScenarioConfig(Write(", mass: 0.07245", ", model: nominal"));
  const ScenarioConfig learned = LoadScenarioConfig(Write(", mass: 0.07245", ""));
  const double sag = (0.07245 - kMambo) * nominal.vehicle.gravity / nominal.controller.Params<PidParams>().z_p;
  // The mixer's 1530.7268 = 1/(b · 13840.8) has 8 digits (thrust off by ~1e-8 relative) and the
  // altitude loop (ω_n ≈ 3.3 rad/s, ζ ≈ 0.6) has settled to e^(−20) after 10 s: 1e-6 m is ample.
  constexpr double kSettledTol = 1e-6;  // m
  const RunResult n = RunScenario(nominal);
  const RunResult l = RunScenario(learned);
  EXPECT_NEAR(n.report.metrics.final_position_error, sag, kSettledTol);
  EXPECT_LT(l.report.metrics.final_position_error, kSettledTol);
}

}  // namespace
}  // namespace mambosim
