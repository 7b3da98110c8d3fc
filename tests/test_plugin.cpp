// Controller plugins (docs/plugins.md): the C ABI of <mambosim/plugin.h> loaded with dlopen, one
// instance per run behind the Controller interface. The geometric controller written in C
// (examples/plugins/geometric.c), in C++ as a plugin (geometric.cpp through <mambosim/plugin_cpp.h>)
// and in C++ built in (geometric_scalar.h, registered) flies bit-identical runs; hostile plugins
// give clear errors before anything flies, or a run status with their message.

#include <cmath>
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

const std::vector<double> kGeometricDefaults = {2.0, 0.9, 20.0, 0.8};

// The geometric controller as each implementation: "c", "cpp" (plugins) or "builtin".
std::unique_ptr<Controller> MakeGeometric(const std::string& which, const Scenario& s,
                                          const std::vector<double>& gains = kGeometricDefaults) {
  if (which == "builtin")
    return std::make_unique<example::GeometricScalar>(gains[0], gains[1], gains[2], gains[3], s.model());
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

TEST(Plugin, GainsReachThePluginAndChangeTheFlight) {
  // GIVEN the C plugin with the default gains and with a slower position loop
  const Scenario s = LoadScenarioShipped("paper_lemniscate");
  const auto a = MakeGeometric("c", s);
  const auto b = MakeGeometric("c", s, {1.0, 0.9, 20.0, 0.8});
  const auto b_builtin = MakeGeometric("builtin", s, {1.0, 0.9, 20.0, 0.8});
  const SimResult ra = Fly(s, *a), rb = Fly(s, *b);
  // THEN the flights differ, and the slower one is the built-in's with those gains
  ASSERT_EQ(ra.log.size(), rb.log.size());
  EXPECT_NE(ra.log.back().x.p_I, rb.log.back().x.p_I);
  ExpectSameLog(rb, Fly(s, *b_builtin), "position_omega 1");
}

TEST(Plugin, DeclaredParametersAndVehicleReachCreate) {
  const auto type = PluginControllerType::Load(PluginPath("geometric_c"), "geometric_c");
  ASSERT_EQ(type->parameters().size(), 4u);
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
  EXPECT_NE(abi.find("ABI version 999, this mambosim loads version 1"), std::string::npos) << abi;
  // A controller the library does not have: the ones it has are listed.
  const std::string name = LoadError(PluginPath("geometric_c"), "geometric");
  EXPECT_NE(name.find("no controller 'geometric' in the library (it has: geometric_c)"), std::string::npos) << name;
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
                        Case{"hostile_throwing", "throwing", "matrix not positive definite in the observer update"}}) {
    // GIVEN a plugin that misbehaves from t = 0.5 s WHEN it flies
    const auto type = PluginControllerType::Load(PluginPath(c.library), c.controller);
    const auto controller = type->Make(std::vector<double>(type->parameters().size(), 1.0), s.model(), 0.005);
    const SimResult r = Fly(s, *controller);
    // THEN the run ends controller_failed at 0.5 s with the plugin's message, the log up to it kept
    EXPECT_EQ(r.status, RunStatus::kControllerFailed) << c.library;
    EXPECT_NE(r.message.find(c.message), std::string::npos) << c.library << ": " << r.message;
    EXPECT_NE(r.message.find("t = 0.5000 s"), std::string::npos) << r.message;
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
  const auto builtin = MakeGeometric("builtin", s, {1.5, 0.9, 20.0, 0.8});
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
  ExpectSameLog(Fly(s, *made), Fly(s, *MakeGeometric("builtin", s, {1.5, 0.9, 20.0, 0.8})), "--set a plugin gain");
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

}  // namespace
}  // namespace mambosim
