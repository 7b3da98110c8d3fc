// Controller plugins (docs/plugins.md): the C ABI of <mambosim/plugin.h> loaded with dlopen, one
// instance per run behind the Controller interface. The geometric controller written in C
// (examples/plugins/geometric.c), in C++ as a plugin (geometric.cpp through <mambosim/plugin_cpp.h>)
// and in C++ built in (geometric_scalar.h, registered) flies bit-identical runs; hostile plugins
// give clear errors before anything flies, or a run status with their message.

#include <dlfcn.h>
#include <sys/stat.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "../examples/plugins/geometric_scalar.h"
#include <mambosim/control/command.h>
#include <mambosim/control/plugin_loader.h>
#include <mambosim/control/registry.h>
#include <mambosim/io/text_file.h>
#include <mambosim/scenario/config.h>
#include <mambosim/scenario/output.h>
#include "test_helpers.h"

namespace mambosim {
namespace {

namespace fs = std::filesystem;

std::string PluginPath(const std::string& name) { return std::string(MAMBOSIM_TEST_PLUGIN_DIR) + "/lib" + name + ".so"; }

// The message of the PluginError that loading `name`'s controller `controller` throws.
std::string LoadError(const std::string& library, const std::string& controller = "hostile") {
  try {
    PluginControllerType::Load(library, controller);
  } catch (const PluginError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no PluginError for " << library;
  return "";
}

const std::vector<double> kGeometricDefaults = {2.0, 0.9, 20.0, 0.8, 0.0};

// The geometric controller as each implementation: "c", "cpp" (plugins) or "builtin".
std::unique_ptr<Controller> MakeGeometric(const std::string& which, const Scenario& s,
                                          const std::vector<double>& gains = kGeometricDefaults) {
  if (which == "builtin")
    return std::make_unique<example::GeometricScalar>(gains[0], gains[1], gains[2], gains[3], s.model(), gains[4],
                                                      s.config().sim.ts);
  const auto type = PluginControllerType::Load(PluginPath("geometric_" + which), "geometric_" + which);
  return type->Make(gains, s.model(), s.config().sim.ts);
}

SimResult Fly(const Scenario& s, Controller& c) {
  return Simulate(s.plant(), c, s.reference(), BuildInitialState(s.config(), s.plant(), s.reference()),
                  s.config().sim);
}

Scenario LoadScenarioShipped(const std::string& name, const std::vector<std::string>& overrides = {}) {
  LoadOptions o;
  o.overrides = overrides;
  o.search_dirs = {MAMBOSIM_SOURCE_DIR};
  return LoadScenario(testing::SourcePath("scenarios/" + name + ".yaml"), o);
}

void ExpectSameLog(const SimResult& a, const SimResult& b, const std::string& what) {
  ASSERT_EQ(a.status, b.status) << what;
  ASSERT_EQ(a.log.size(), b.log.size()) << what;
  for (std::size_t k = 0; k < a.log.size(); ++k) {
    const Sample& x = a.log[k];
    const Sample& y = b.log[k];
    // Bit for bit: the same arithmetic in the same order gives the same doubles.
    ASSERT_EQ(x.u.thrust, y.u.thrust) << what << " at t = " << x.t;
    ASSERT_EQ(x.u.tau_B, y.u.tau_B) << what << " at t = " << x.t;
    ASSERT_EQ(x.x.p_I, y.x.p_I) << what << " at t = " << x.t;
    ASSERT_EQ(x.x.q_IB.coeffs(), y.x.q_IB.coeffs()) << what << " at t = " << x.t;
  }
}

TEST(Plugin, CAndCppPluginsFlyTheBuiltInControllerBitForBit) {
  for (const char* scenario : {"paper_lemniscate", "hardware_like_indoor"}) {
    // GIVEN one scenario and the geometric controller three times (C plugin, C++ plugin, built in)
    const Scenario s = LoadScenarioShipped(scenario);
    const auto builtin = MakeGeometric("builtin", s);
    const SimResult expected = Fly(s, *builtin);
    ASSERT_EQ(expected.status, RunStatus::kCompleted) << scenario << ": " << expected.message;
    for (const char* which : {"c", "cpp"}) {
      // WHEN each plugin flies it THEN every command and state is the built-in's, to the bit
      const auto plugin = MakeGeometric(which, s);
      EXPECT_EQ(plugin->Name(), std::string("geometric_") + which);
      ExpectSameLog(Fly(s, *plugin), expected, std::string(scenario) + " with geometric_" + which);
    }
  }
}

TEST(Plugin, TheAltitudeIntegratorFliesTheHeavierWeakerPlantAndStaysBitForBit) {
  // GIVEN hardware_like_indoor (a 10 % heavier plant with 10 % weaker rotors than the model: 22 %
  // more thrust needed) and the geometric controller without and with its altitude integrator
  const Scenario s = LoadScenarioShipped("hardware_like_indoor");
  const std::vector<double> with_ki = {2.0, 0.9, 20.0, 0.8, 4.0};
  const auto rmse = [](const SimResult& r) {
    double sum = 0.0;
    for (const Sample& k : r.log) sum += (k.x.p_I - k.ref.p_I).squaredNorm();
    return std::sqrt(sum / static_cast<double>(r.log.size()));
  };
  const SimResult pd = Fly(s, *MakeGeometric("builtin", s));
  const SimResult pid = Fly(s, *MakeGeometric("builtin", s, with_ki));
  ASSERT_EQ(pid.status, RunStatus::kCompleted) << pid.message;
  // THEN the PD sags about 0.22 g / ω_p² ≈ 0.54 m and tracks to a metre; the integrator to 0.1 m
  // (20 seeds: 1.01 m and 0.0995 m mean)
  EXPECT_GT(rmse(pd), 0.5);
  EXPECT_LT(rmse(pid), 0.15);
  // AND the C and C++ plugins fly the integrator bit for bit as the class built in
  for (const char* which : {"c", "cpp"}) ExpectSameLog(Fly(s, *MakeGeometric(which, s, with_ki)), pid, which);
}

TEST(Plugin, GainsReachThePluginAndChangeTheFlight) {
  // GIVEN the C plugin with the default gains and with a slower position loop
  const Scenario s = LoadScenarioShipped("paper_lemniscate");
  const auto a = MakeGeometric("c", s);
  const auto b = MakeGeometric("c", s, {1.0, 0.9, 20.0, 0.8, 0.0});
  const auto b_builtin = MakeGeometric("builtin", s, {1.0, 0.9, 20.0, 0.8, 0.0});
  const SimResult ra = Fly(s, *a), rb = Fly(s, *b);
  // THEN the flights differ, and the slower one is the built-in's with those gains
  ASSERT_EQ(ra.log.size(), rb.log.size());
  EXPECT_NE(ra.log.back().x.p_I, rb.log.back().x.p_I);
  ExpectSameLog(rb, Fly(s, *b_builtin), "position_omega 1");
}

TEST(Plugin, DeclaredParametersAndVehicleReachCreate) {
  const auto type = PluginControllerType::Load(PluginPath("geometric_c"), "geometric_c");
  ASSERT_EQ(type->parameters().size(), 5u);
  EXPECT_EQ(type->parameters()[0].name, "position_omega");
  EXPECT_EQ(type->parameters()[0].default_value, 2.0);
  EXPECT_EQ(type->parameters()[2].max, 200.0);
  // A wrong count of values is refused, not read past the end.
  EXPECT_THROW(type->Make({1.0}, testing::MamboParams(), 0.005), PluginError);
  // The vehicle the plugin is given is the controller's model, field for field.
  const VehicleParams v = testing::MamboParams();
  const mambosim_vehicle c = ToPluginVehicle(v);
  EXPECT_EQ(c.mass, v.mass);
  EXPECT_EQ(c.inertia[4], v.inertia(1, 1));
  EXPECT_EQ(c.rotor_position_B[2][1], v.rotor_position_B[2].y());
  EXPECT_EQ(c.command_max, v.command_max);
}

TEST(Plugin, EachInstanceIsItsOwnOnManyThreads) {
  // GIVEN one loaded plugin type and the scenario flown alone
  const Scenario s = LoadScenarioShipped("step_x", {"duration=2"});
  const auto type = PluginControllerType::Load(PluginPath("geometric_cpp"), "geometric_cpp");
  const auto alone = type->Make(kGeometricDefaults, s.model(), s.config().sim.ts);
  const SimResult expected = Fly(s, *alone);
  // WHEN four threads fly it at once, each with its own instance THEN each log is the lone one's
  std::vector<SimResult> results(4);
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < results.size(); ++i)
    threads.emplace_back([&, i] {
      const auto c = type->Make(kGeometricDefaults, s.model(), s.config().sim.ts);
      results[i] = Fly(s, *c);
    });
  for (auto& t : threads) t.join();
  for (const SimResult& r : results) ExpectSameLog(r, expected, "a thread's run");
}

TEST(Plugin, BrokenLibrariesAreRefusedWithTheLoadersMessage) {
  // A file that does not exist: dlopen's own message.
  const std::string missing = LoadError("/nonexistent/libnothing.so");
  EXPECT_NE(missing.find("cannot load the plugin library"), std::string::npos) << missing;
  EXPECT_NE(missing.find("No such file"), std::string::npos) << missing;
  // A file that is not a shared library.
  const std::string text = LoadError(testing::SourcePath("examples/plugins/geometric.c"));
  EXPECT_NE(text.find("cannot load the plugin library"), std::string::npos) << text;
  // No entry point: the symbol named, with dlsym's message.
  const std::string no_symbol = LoadError(PluginPath("hostile_no_symbol"));
  EXPECT_NE(no_symbol.find("no symbol mambosim_plugin"), std::string::npos) << no_symbol;
  EXPECT_NE(no_symbol.find("undefined symbol"), std::string::npos) << no_symbol;
  // Another ABI version.
  const std::string abi = LoadError(PluginPath("hostile_abi"));
  EXPECT_NE(abi.find("ABI version 999, this mambosim loads version 2"), std::string::npos) << abi;
  // A controller the library does not have: the ones it has are listed.
  const std::string name = LoadError(PluginPath("geometric_c"), "geometric");
  EXPECT_NE(name.find("no controller 'geometric' in the library (it has: geometric_c)"), std::string::npos) << name;
  // Parameters counted and no array of them: refused before anything reads it.
  const std::string null_params = LoadError(PluginPath("hostile_null_params"));
  EXPECT_NE(null_params.find("declares 1 parameters and no array of them"), std::string::npos) << null_params;
  // A command level that is none of the ABI's.
  const std::string level = LoadError(PluginPath("hostile_level"));
  EXPECT_NE(level.find("declares command level 9, not one of 0 (motors)"), std::string::npos) << level;
  // create() refusing its parameters: its own message.
  const auto create = PluginControllerType::Load(PluginPath("hostile_create"), "hostile");
  try {
    create->Make({20.0}, testing::MamboParams(), 0.005);
    ADD_FAILURE() << "create() refused nothing";
  } catch (const PluginError& e) {
    EXPECT_NE(std::string(e.what()).find("gain 20 is above 10"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(create->Make({5.0}, testing::MamboParams(), 0.005));
}

TEST(Plugin, APluginAtTheAttitudeLevelFliesOnTheInnerLoops) {
  // GIVEN a plugin commanding thrust m g and a level attitude (u = F, roll, pitch, yaw)
  const Scenario s = LoadScenarioShipped("hover", {"duration=3"});
  const auto type = PluginControllerType::Load(PluginPath("hostile_attitude"), "hostile");
  const auto c = type->Make({1.0}, s.model(), s.config().sim.ts);
  EXPECT_EQ(c->level(), CommandLevel::kAttitude);
  // WHEN it flies the hover THEN the FCS's attitude loop holds it level where it started
  const SimResult r = Fly(s, *c);
  ASSERT_EQ(r.status, RunStatus::kCompleted) << r.message;
  constexpr double kHoverDriftM = 1e-6;  // m: on the reference, thrust = weight, level: nothing moves it
  EXPECT_LT((r.log.back().x.p_I - r.log.front().x.p_I).norm(), kHoverDriftM);
  EXPECT_NEAR(r.log.back().u.thrust, s.model().mass * s.model().gravity, 1e-9);
  // AND asked for a wrench it has none
  EXPECT_THROW(c->Step(0.0, State{}, FlatOutput{}), std::runtime_error);
}

TEST(Plugin, MisbehavingStepsEndTheRunWithAStatusAndTheirMessage) {
  const Scenario s = LoadScenarioShipped("step_x", {"duration=2"});
  struct Case {
    const char* library;
    const char* controller;
    const char* message;
  };
  for (const Case& c : {Case{"hostile_nan", "hostile", "non-finite controller output"},
                        Case{"hostile_error", "hostile", "attitude estimate diverged at t = 0.500 s"},
                        Case{"hostile_throwing", "throwing", "matrix not positive definite in the observer update"},
                        // Bytes that are not UTF-8 and an escape sequence are shown as \xNN: metrics.json
                        // holds only UTF-8 (nlohmann threw type_error 316 and `run` lost its outputs).
                        Case{"hostile_bytes", "hostile", "bad \\xFF\\xFE bytes \\x1B[31mred\\x1B[0m"}}) {
    // GIVEN a plugin that misbehaves from t = 0.5 s WHEN it flies
    const auto type = PluginControllerType::Load(PluginPath(c.library), c.controller);
    const auto controller = type->Make(std::vector<double>(type->parameters().size(), 1.0), s.model(), 0.005);
    const SimResult r = Fly(s, *controller);
    // THEN the run ends controller_failed at 0.5 s with the plugin's message, the log up to it kept
    EXPECT_EQ(r.status, RunStatus::kControllerFailed) << c.library;
    EXPECT_NE(r.message.find(c.message), std::string::npos) << c.library << ": " << r.message;
    EXPECT_NE(r.message.find("t = 0.5000 s"), std::string::npos) << r.message;
    EXPECT_EQ(Utf8Problem(r.message), "") << r.message;
    EXPECT_EQ(r.log.size(), 100u) << c.library;  // 0 … 0.495 s
  }
  // AND a well-behaved plugin of the same source flies to the end
  const auto ok = PluginControllerType::Load(PluginPath("hostile_ok"), "hostile")->Make({1.0}, s.model(), 0.005);
  EXPECT_NE(Fly(s, *ok).status, RunStatus::kControllerFailed);
}

// ---- `controller: {type: plugin, ...}` through the scenario loader ----

class PluginYaml : public testing::TempDirTest {
 protected:
  // A controller file naming `library` and `controller`, with `extra` lines.
  std::string ControllerFile(const std::string& library, const std::string& controller, const std::string& extra = "") {
    const std::string path = (dir_ / "plugin.yaml").string();
    std::ofstream(path) << "type: plugin\nlibrary: " << library << "\nname: " << controller << "\n" << extra;
    return path;
  }
  ConfigError Error(const std::string& controller_file, const std::vector<std::string>& overrides = {}) {
    LoadOptions o;
    o.controller = controller_file;
    o.overrides = overrides;
    return testing::ScenarioLoadError(testing::SourcePath("scenarios/step_x.yaml"), o);
  }
};

TEST_F(PluginYaml, APluginFileFliesTheBuiltInControllersRunAndRoundTripsThroughResolvedYaml) {
  // GIVEN the C plugin named by a controller file with one gain changed
  const std::string file = ControllerFile(PluginPath("geometric_c"), "geometric_c", "params: {position_omega: 1.5}\n");
  LoadOptions o;
  o.controller = file;
  o.overrides = {"duration=3"};
  const Scenario s = LoadScenario(testing::SourcePath("scenarios/step_x.yaml"), o);
  EXPECT_EQ(s.config().controller.type, "plugin");
  EXPECT_EQ(s.config().controller.name, "geometric_c");
  // WHEN it flies THEN it is the built-in class with that gain, bit for bit
  const auto made = s.MakeController();
  const auto builtin = MakeGeometric("builtin", s, {1.5, 0.9, 20.0, 0.8, 0.0});
  ExpectSameLog(Fly(s, *made), Fly(s, *builtin), "the plugin from YAML");
  // AND resolved.yaml names the library by its absolute path and every parameter, and reloads
  const std::string resolved = ResolvedYaml(s.config());
  EXPECT_NE(resolved.find("library: \"" + PluginPath("geometric_c") + "\""), std::string::npos) << resolved;
  EXPECT_NE(resolved.find("position_omega: 1.5"), std::string::npos) << resolved;
  EXPECT_NE(resolved.find("attitude_zeta: 0.8"), std::string::npos) << resolved;
  const std::string again = (dir_ / "resolved.yaml").string();
  std::ofstream(again) << resolved;
  EXPECT_EQ(ResolvedYaml(LoadScenarioConfig(again)), resolved);
}

TEST_F(PluginYaml, OverridesReachTheParametersAsForABuiltIn) {
  // GIVEN the plugin with its defaults and a --set of one gain
  const std::string file = ControllerFile(PluginPath("geometric_c"), "geometric_c");
  LoadOptions o;
  o.controller = file;
  o.overrides = {"duration=3", "controller.params.position_omega=1.5"};
  const Scenario s = LoadScenario(testing::SourcePath("scenarios/step_x.yaml"), o);
  // THEN the run is the built-in class's with that gain, and the others at their declared defaults
  const auto made = s.MakeController();
  ExpectSameLog(Fly(s, *made), Fly(s, *MakeGeometric("builtin", s, {1.5, 0.9, 20.0, 0.8, 0.0})), "--set a plugin gain");
}

TEST_F(PluginYaml, TheLibraryIsFoundRelativeToTheFileThatNamesIt) {
  // GIVEN a controller file in ctl/ naming build/libmine.so, read from another directory
  fs::create_directories(dir_ / "ctl" / "build");
  fs::copy_file(PluginPath("geometric_c"), dir_ / "ctl" / "build" / "libmine.so");
  const std::string file = (dir_ / "ctl" / "mine.yaml").string();
  std::ofstream(file) << "type: plugin\nlibrary: build/libmine.so\nname: geometric_c\n";
  LoadOptions o;
  o.controller = file;
  // THEN the library is ctl/build/libmine.so
  const ScenarioConfig c = LoadScenarioConfig(testing::SourcePath("scenarios/step_x.yaml"), o);
  EXPECT_EQ(c.controller.name, "geometric_c");
  EXPECT_EQ(std::any_cast<const PluginControllerParams&>(c.controller.params).library,
            (dir_ / "ctl" / "build" / "libmine.so").string());
}

TEST_F(PluginYaml, EveryLoadFailureIsAConfigErrorAtTheKeyWithTheLoadersMessage) {
  {  // a missing file: the line of library:
    const ConfigError e = Error(ControllerFile((dir_ / "libnothing.so").string(), "x"));
    EXPECT_EQ(e.key(), "controller.library") << e.what();
    EXPECT_EQ(e.line(), 2) << e.what();
    EXPECT_NE(std::string(e.file()).find("plugin.yaml"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("libnothing.so"), std::string::npos) << e.what();
  }
  {  // not a shared library: dlopen's message
    const ConfigError e = Error(ControllerFile(testing::SourcePath("examples/plugins/geometric.c"), "x"));
    EXPECT_EQ(e.key(), "controller.library") << e.what();
    EXPECT_NE(std::string(e.what()).find("cannot load the plugin library"), std::string::npos) << e.what();
  }
  {  // no entry point: dlsym's message
    const ConfigError e = Error(ControllerFile(PluginPath("hostile_no_symbol"), "hostile"));
    EXPECT_EQ(e.key(), "controller.library") << e.what();
    EXPECT_EQ(e.line(), 2) << e.what();
    EXPECT_NE(std::string(e.what()).find("undefined symbol"), std::string::npos) << e.what();
  }
  {  // another ABI
    const ConfigError e = Error(ControllerFile(PluginPath("hostile_abi"), "hostile"));
    EXPECT_NE(std::string(e.what()).find("ABI version 999"), std::string::npos) << e.what();
  }
  {  // a controller the library does not have
    const ConfigError e = Error(ControllerFile(PluginPath("geometric_c"), "geometric"));
    EXPECT_NE(std::string(e.what()).find("it has: geometric_c"), std::string::npos) << e.what();
  }
  {  // no name
    std::ofstream((dir_ / "noname.yaml").string()) << "type: plugin\nlibrary: " << PluginPath("hostile_ok") << "\n";
    const ConfigError e = Error((dir_ / "noname.yaml").string());
    EXPECT_EQ(e.key(), "controller.name") << e.what();
  }
  {  // an unknown parameter: its own line and key
    const ConfigError e = Error(ControllerFile(PluginPath("hostile_ok"), "hostile", "params:\n  gian: 2\n"));
    EXPECT_EQ(e.key(), "controller.params.gian") << e.what();
    EXPECT_EQ(e.line(), 5) << e.what();
  }
  {  // out of the declared range
    const ConfigError e = Error(ControllerFile(PluginPath("hostile_ok"), "hostile", "params: {gain: 1000}\n"));
    EXPECT_EQ(e.key(), "controller.params.gain") << e.what();
    EXPECT_EQ(e.line(), 4) << e.what();
    EXPECT_NE(std::string(e.what()).find("[0, 100]"), std::string::npos) << e.what();
  }
  {  // an override out of range names the --set
    const ConfigError e = Error(ControllerFile(PluginPath("hostile_ok"), "hostile"), {"controller.params.gain=-1"});
    EXPECT_NE(std::string(e.file()).find("--set controller.params.gain=-1"), std::string::npos) << e.what();
  }
  {  // create() refusing: its message, before anything flies
    const ConfigError e = Error(ControllerFile(PluginPath("hostile_create"), "hostile", "params: {gain: 20}\n"));
    EXPECT_NE(std::string(e.what()).find("gain 20 is above 10"), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find("controller.lqr"), std::string::npos) << e.what();
  }
  {  // create() refusing with bytes that are not UTF-8 and an escape sequence: shown as \xNN
    const ConfigError e = Error(ControllerFile(PluginPath("hostile_create"), "hostile", "params: {gain: 60}\n"));
    const std::string what = e.what();
    EXPECT_NE(what.find("gain \\xFF\\xFE \\x1B[31mred\\x1B[0m"), std::string::npos) << what;
    EXPECT_EQ(Utf8Problem(what), "") << what;
    EXPECT_EQ(what.find('\x1b'), std::string::npos) << what;
  }
  {  // a library path that is a directory, a FIFO or a symlink loop: why it cannot be opened,
     // at the library key's line; the FIFO is never opened (nothing blocks)
    fs::create_directories(dir_ / "libdir.so");
    const std::string fifo = (dir_ / "libfifo.so").string();
    ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
    fs::create_symlink(dir_ / "libloop_b.so", dir_ / "libloop_a.so");
    fs::create_symlink(dir_ / "libloop_a.so", dir_ / "libloop_b.so");
    const std::pair<std::string, std::string> cases[] = {
        {"libdir.so", "a directory, not a regular file"},
        {"libfifo.so", "a FIFO (named pipe), not a regular file"},
        {"libloop_a.so", "too many levels of symbolic links"},
        {"libnothing.so", "no such file or directory"}};
    for (const auto& [library, why] : cases) {
      const ConfigError e = Error(ControllerFile((dir_ / library).string(), "hostile"));
      EXPECT_EQ(e.key(), "controller.library") << e.what();
      EXPECT_EQ(e.line(), 2) << e.what();
      EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << library << ": " << e.what();
    }
  }
}

TEST_F(PluginYaml, AStepOverTheControllerTimeoutEndsTheRun) {
  // GIVEN a plugin whose step at t = 0.5 s takes 0.3 s of wall time
  const std::string file = ControllerFile(PluginPath("hostile_sleep"), "hostile");
  LoadOptions o;
  o.controller = file;
  o.overrides = {"duration=1"};
  {  // WHEN flown without a timeout THEN it completes, and resolved.yaml has no timeout key
    const Scenario s = LoadScenario(testing::SourcePath("scenarios/hover.yaml"), o);
    EXPECT_EQ(Fly(s, *s.MakeController()).status, RunStatus::kCompleted);
    EXPECT_EQ(ResolvedYaml(s.config()).find("timeout"), std::string::npos);
  }
  // WHEN flown with controller.timeout 0.1 s
  o.overrides.push_back("controller.timeout=0.1");
  const Scenario s = LoadScenario(testing::SourcePath("scenarios/hover.yaml"), o);
  const SimResult r = Fly(s, *s.MakeController());
  // THEN the run ends controller_failed at that step, saying why, the log up to it kept
  EXPECT_EQ(r.status, RunStatus::kControllerFailed);
  EXPECT_NE(r.message.find("t = 0.5000 s"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("over the timeout of 0.1 s"), std::string::npos) << r.message;
  EXPECT_EQ(r.log.size(), 100u);
  EXPECT_NE(ResolvedYaml(s.config()).find("  timeout: 0.1\n"), std::string::npos);
  // AND a timeout is a positive number
  o.overrides.back() = "controller.timeout=0";
  EXPECT_EQ(testing::ScenarioLoadError(testing::SourcePath("scenarios/hover.yaml"), o).key(), "controller.timeout");
}


// ---- Flight codes on the raw sensors (input MAMBOSIM_INPUT_SENSORS) ----

// The readings the sensor probe (tests/plugins/sensor_probe.cpp) recorded, cleared after.
std::vector<SensorReadings> TakeProbeRecord(SensorSuiteInfo* suite = nullptr) {
  void* handle = dlopen(PluginPath("sensor_probe").c_str(), RTLD_NOW | RTLD_NOLOAD);
  EXPECT_NE(handle, nullptr) << "the probe is not loaded";
  if (!handle) return {};
  using Record = const SensorReadings* (*)(std::size_t*, const SensorSuiteInfo**, int);
  const auto record = reinterpret_cast<Record>(dlsym(handle, "mambosim_test_sensor_record"));
  EXPECT_NE(record, nullptr);
  std::size_t n = 0;
  const SensorSuiteInfo* given = nullptr;
  const SensorReadings* data = record(&n, &given, 0);
  std::vector<SensorReadings> out(data, data + n);
  if (suite) *suite = *given;
  record(&n, &given, 1);
  dlclose(handle);
  return out;
}

// The same bits (a double's == would call −0 and 0 the same).
template <class T>
bool SameBits(const T& a, const T& b) { return std::memcmp(&a, &b, sizeof(T)) == 0; }

TEST(SensorPlugin, ReceivesTheReadingsTheBuiltInEstimatorConsumedToTheBit) {
  // GIVEN hardware_like_indoor (the Simulink estimator on the Mambo's suite: 200 Hz IMU, 25 Hz
  // sonar with drop-outs, 60 Hz flow 4 periods late, 50 Hz barometer) and the probe on its sensors
  const Scenario s = LoadScenarioShipped("hardware_like_indoor", {"duration=6"});
  const std::optional<SensorSuiteInfo> sensors = OnboardSensors(s.config().sim);
  ASSERT_TRUE(sensors.has_value());
  const auto type = PluginControllerType::Load(PluginPath("sensor_probe"), "sensor_probe");
  EXPECT_TRUE(type->reads_sensors());
  TakeProbeRecord();
  const auto probe = type->Make(kGeometricDefaults, s.model(), s.config().sim.ts, &*sensors);
  EXPECT_TRUE(probe->reads_sensors());
  // WHEN it flies (the log keeps, per instant, the readings the estimator was given)
  const SimResult r = Fly(s, *probe);
  ASSERT_EQ(r.status, RunStatus::kCompleted) << r.message;
  SensorSuiteInfo suite;
  const std::vector<SensorReadings> got = TakeProbeRecord(&suite);
  // THEN it was given, at every instant, exactly the readings the estimator consumed
  ASSERT_EQ(got.size(), r.log.size());
  int sonar_fresh = 0, sonar_invalid = 0, flow_fresh = 0, baro_fresh = 0, gyro_fresh = 0;
  for (std::size_t k = 0; k < got.size(); ++k) {
    const SensorReadings& a = got[k];
    const SensorReadings& b = r.log[k].sensors;
    ASSERT_TRUE(r.log[k].estimated);
    const std::string at = "at t = " + std::to_string(r.log[k].t);
    ASSERT_TRUE(SameBits(a.gyro_B, b.gyro_B)) << at;
    ASSERT_TRUE(SameBits(a.accel_B, b.accel_B)) << at;
    ASSERT_TRUE(SameBits(a.sonar_range, b.sonar_range)) << at;
    ASSERT_TRUE(SameBits(a.flow_B, b.flow_B)) << at;
    ASSERT_TRUE(SameBits(a.baro_altitude, b.baro_altitude)) << at;
    ASSERT_TRUE(SameBits(a.mocap_p_I, b.mocap_p_I)) << at;
    ASSERT_TRUE(SameBits(a.mocap_q_IB.coeffs(), b.mocap_q_IB.coeffs())) << at;
    const bool flags_a[12] = {a.gyro_valid, a.gyro_fresh, a.accel_valid, a.accel_fresh, a.sonar_valid, a.sonar_fresh,
                              a.flow_valid, a.flow_fresh, a.baro_valid,  a.baro_fresh,  a.mocap_valid, a.mocap_fresh};
    const bool flags_b[12] = {b.gyro_valid, b.gyro_fresh, b.accel_valid, b.accel_fresh, b.sonar_valid, b.sonar_fresh,
                              b.flow_valid, b.flow_fresh, b.baro_valid,  b.baro_fresh,  b.mocap_valid, b.mocap_fresh};
    for (int i = 0; i < 12; ++i) ASSERT_EQ(flags_a[i], flags_b[i]) << "flag " << i << " " << at;
    sonar_fresh += a.sonar_fresh;
    sonar_invalid += a.sonar_fresh && !a.sonar_valid;
    flow_fresh += a.flow_fresh;
    baro_fresh += a.baro_fresh;
    gyro_fresh += a.gyro_fresh;
  }
  // AND the readings are the suite's, at its rates (6 s: one reading a tick, the first ones late)
  EXPECT_NEAR(gyro_fresh, 6 * 200, 2);
  EXPECT_NEAR(sonar_fresh, 6 * 25, 2);
  EXPECT_NEAR(flow_fresh, 6 * 60, 2);
  EXPECT_NEAR(baro_fresh, 6 * 50, 2);
  EXPECT_GT(sonar_invalid, 0);  // 2 % drop-outs of 150 echoes: the seed gives some
  // AND create() was told of the suite as configured
  EXPECT_EQ(suite.gyro_rate, 200.0);
  EXPECT_EQ(suite.sonar_rate, 25.0);
  EXPECT_EQ(suite.flow_rate, 60.0);
  EXPECT_EQ(suite.baro_rate, 50.0);
  EXPECT_EQ(suite.mocap_rate, 0.0);  // not fitted
  EXPECT_EQ(suite.ground_z, 0.0);
}

TEST_F(PluginYaml, AFlightCodeForwardingTheEstimateIsTheBuiltInRunByteForByte) {
  // GIVEN the geometric controller registered as a controller type of this process (as a built-in
  // is), and the probe that reads the raw sensors and forwards the built-in estimate into it
  static const bool registered = [] {
    ControllerFactory f;
    f.type = "geometric_registered";
    f.parameters = {{"position_omega", 2.0, 0.1, 50.0}, {"position_zeta", 0.9, 0.1, 5.0},
                    {"attitude_omega", 20.0, 1.0, 200.0}, {"attitude_zeta", 0.8, 0.1, 5.0}};
    f.make = [](const ControllerParameters& p, const VehicleParams& model) -> std::unique_ptr<Controller> {
      return std::make_unique<example::GeometricScalar>(p.at("position_omega"), p.at("position_zeta"),
                                                        p.at("attitude_omega"), p.at("attitude_zeta"), model);
    };
    RegisterController(std::move(f));
    return true;
  }();
  ASSERT_TRUE(registered);
  const std::string builtin = (dir_ / "builtin.yaml").string();
  std::ofstream(builtin) << "type: geometric_registered\nname: geometric\nparams: {attitude_omega: 10}\n";
  const std::string probe = ControllerFile(PluginPath("sensor_probe"), "sensor_probe", "params: {attitude_omega: 10}\n");
  for (const char* scenario : {"hardware_like_indoor", "hover"}) {
    std::vector<std::string> overrides = {"duration=8"};
    if (std::string(scenario) == "hover") overrides.push_back("estimator=../configs/estimators/simulink.yaml");
    // WHEN each flies the scenario through the CLI's path (timeseries.csv written as it flies)
    std::string csv[2];
    for (int i = 0; i < 2; ++i) {
      LoadOptions o;
      o.controller = i == 0 ? builtin : probe;
      o.overrides = overrides;
      const Scenario s = LoadScenario(testing::SourcePath(std::string("scenarios/") + scenario + ".yaml"), o);
      const fs::path out = dir_ / (std::string(scenario) + std::to_string(i));
      const RunResult r = RunToDirectory(out.string(), s);
      ASSERT_EQ(r.sim.status, RunStatus::kCompleted) << scenario << ": " << r.sim.message;
      csv[i] = testing::ReadFile((out / "timeseries.csv").string());
    }
    // THEN the time series (true state, commands, estimate and sensor columns) are the same bytes
    ASSERT_GT(csv[0].size(), 100000u) << scenario;
    EXPECT_NE(csv[0].find("sonar_range"), std::string::npos) << scenario << ": no sensor columns";
    EXPECT_TRUE(csv[0] == csv[1]) << scenario << ": the flight code forwarding the estimate flew another flight";
  }
  TakeProbeRecord();
}

TEST_F(PluginYaml, AFlightCodeInAScenarioWithoutSensorsIsRefusedAtTheController) {
  for (const char* library : {"sensor_probe", "hostile_sensors"}) {
    // GIVEN a plugin on the raw sensors and step_x, which flies on the truth (no estimator)
    const std::string name = std::string(library) == "sensor_probe" ? "sensor_probe" : "hostile";
    const ConfigError e = Error(ControllerFile(PluginPath(library), name));
    // THEN it is refused at load, at the controller, saying why and what to give it
    EXPECT_EQ(e.key(), "controller") << e.what();
    EXPECT_NE(std::string(e.file()).find("plugin.yaml"), std::string::npos) << e.what();  // the section's file
    EXPECT_GT(e.line(), 0) << e.what();
    EXPECT_NE(std::string(e.what()).find("reads the raw sensor readings"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("estimator.type is truth"), std::string::npos) << e.what();
  }
  // AND with an onboard estimator the same file loads
  LoadOptions o;
  o.controller = ControllerFile(PluginPath("hostile_sensors"), "hostile");
  o.overrides = {"estimator=../configs/estimators/simulink.yaml"};
  EXPECT_NO_THROW(LoadScenario(testing::SourcePath("scenarios/step_x.yaml"), o));
  // AND flown from code without a suite, it ends its run saying why rather than flying blind
  const Scenario truth = LoadScenarioShipped("step_x", {"duration=1"});
  const auto type = PluginControllerType::Load(PluginPath("hostile_sensors"), "hostile");
  EXPECT_THROW(type->Make({1.0}, truth.model(), 0.005), PluginError);
  SensorSuiteInfo suite;
  const auto c = type->Make({1.0}, truth.model(), 0.005, &suite);
  const SimResult r = Fly(truth, *c);
  EXPECT_EQ(r.status, RunStatus::kControllerFailed);
  EXPECT_NE(r.message.find("no onboard estimator"), std::string::npos) << r.message;
}

TEST_F(PluginYaml, TheWholeFlightCodeExampleHoldsHoverOnTheHardwareLikeSensorsAcrossSeeds) {
  // GIVEN examples/plugins/flight_code (its own estimator and controller on the raw sensors) and
  // hardware_like_indoor's vehicle, sensors, air and mismatch (10 % heavier, 10 % weaker rotors)
  // holding a point 1 m up
  const std::string file = ControllerFile(PluginPath("flight_code"), "flight_code");
  // The bound: the first second's sag while the altitude integrator learns the missing 22 % of
  // thrust (≈ 0.17 m at worst), then centimetres; 5 seeds measured 0.054 … 0.064 m RMSE.
  constexpr double kHoverRmseM = 0.08, kHoverMaxM = 0.25;
  for (int seed = 1; seed <= 5; ++seed) {
    LoadOptions o;
    o.controller = file;
    o.overrides = {"reference={type: hover, position: [0, 0, -1]}", "estimator.seed=" + std::to_string(seed),
                   "wind.dryden.seed=" + std::to_string(seed)};
    o.search_dirs = {MAMBOSIM_SOURCE_DIR};
    const Scenario s = LoadScenario(testing::SourcePath("scenarios/hardware_like_indoor.yaml"), o);
    const auto c = s.MakeController();
    ASSERT_TRUE(c->reads_sensors());
    // WHEN it flies the 25 s
    const SimResult r = Fly(s, *c);
    ASSERT_EQ(r.status, RunStatus::kCompleted) << "seed " << seed << ": " << r.message;
    double sum = 0.0, worst = 0.0;
    for (const Sample& k : r.log) {
      const double e = (k.x.p_I - k.ref.p_I).norm();
      sum += e * e;
      worst = std::max(worst, e);
    }
    // THEN the true position stays within the bounds of the point
    EXPECT_LT(std::sqrt(sum / static_cast<double>(r.log.size())), kHoverRmseM) << "seed " << seed;
    EXPECT_LT(worst, kHoverMaxM) << "seed " << seed;
  }
}

TEST(SensorPlugin, APluginBuiltForTheFirstAbiIsRefused) {
  const std::string abi = LoadError(PluginPath("hostile_abi1"));
  EXPECT_NE(abi.find("built for plugin ABI version 1, this mambosim loads version 2"), std::string::npos) << abi;
}

}  // namespace
}  // namespace mambosim
