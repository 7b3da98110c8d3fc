// The controller registry: a library user's controller (the example's geometric controller,
// examples/custom_controller) selected by name in YAML, overridden by --set, swept, and flown.

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

#include "../examples/custom_controller/geometric_controller.h"
#include <mambosim/control/indi.h>
#include <mambosim/control/pid.h>
#include <mambosim/control/se3.h>
#include <mambosim/control/registry.h>
#include <mambosim/sim/timeseries.h>
#include <mambosim/scenario/config.h>
#include <mambosim/scenario/output.h>
#include <mambosim/sweep/baseline.h>
#include <mambosim/sweep/runner.h>
#include <mambosim/sweep/sweep.h>
#include "test_helpers.h"

namespace mambosim {
namespace {

namespace fs = std::filesystem;

const std::string kGeometricYaml = testing::SourcePath("examples/custom_controller/geometric.yaml");

class RegistryTest : public testing::TempDirTest {
 protected:
  static void SetUpTestSuite() {
    if (!FindRegisteredController("geometric")) example::RegisterGeometricController();
  }
};

TEST_F(RegistryTest, RefusesBuiltInDuplicateAndMalformedRegistrations) {
  auto factory = [](const std::string& type, std::vector<ControllerParameter> params = {}) {
    ControllerFactory f;
    f.type = type;
    f.parameters = std::move(params);
    f.make = [](const ControllerParameters&, const VehicleParams&) -> std::unique_ptr<Controller> { return nullptr; };
    return f;
  };
  EXPECT_THROW(RegisterController(factory("pid")), std::invalid_argument);
  EXPECT_THROW(RegisterController(factory("geometric")), std::invalid_argument);  // registered in SetUp
  EXPECT_THROW(RegisterController(factory("a.b")), std::invalid_argument);
  EXPECT_THROW(RegisterController(factory("ok1", {{"k", 1.0}, {"k", 2.0}})), std::invalid_argument);
  EXPECT_THROW(RegisterController(factory("ok2", {{"k", 5.0, 0.0, 1.0}})), std::invalid_argument);
  // The one rule for declared numbers (ParameterDeclarationProblem, as a plugin's): finite
  // bounds and default, each message naming the parameter.
  const auto refusal = [&](std::vector<ControllerParameter> params) {
    try {
      RegisterController(factory("ok4", std::move(params)));
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_NE(refusal({{"k", 1.0, 0.0, inf}}).find("parameter 'k': default 1 outside [0, inf] (min ≤ default ≤ max, all "
                                                 "finite)"), std::string::npos) << refusal({{"k", 1.0, 0.0, inf}});
  EXPECT_NE(refusal({{"k", std::nan(""), 0.0, 1.0}}).find("parameter 'k': default nan"), std::string::npos);
  EXPECT_NE(refusal({{"k", 1.0}, {"k", 2.0}}).find("controller type 'ok4': parameter 'k' declared twice"),
            std::string::npos);
  EXPECT_NE(refusal({{"a", 1.0}, {"b c", 1.0}}).find("parameter 2 ('b c'): expected a name"), std::string::npos);
  EXPECT_EQ(ParameterDeclarationProblem({{"k", 1.0, 0.0, 1.0}, {"k2", -1.0}}), "");
  ControllerFactory no_make = factory("ok3");
  no_make.make = nullptr;
  EXPECT_THROW(RegisterController(no_make), std::invalid_argument);
  EXPECT_EQ(FindRegisteredController("ok1"), nullptr);
}

// ---- A typed registration: the parameter kinds a controller from elsewhere (a plugin) declares. ----

enum class ProbeMode { kPlain, kFancy };
struct ProbeParams {
  std::string library;                   // a file, relative to the YAML file naming it
  std::string label = "probe";
  std::map<std::string, double> extra;   // an open mapping of numbers
  Vector3d weights = Vector3d::Ones();
  double scale = 1.0;
  ProbeMode mode = ProbeMode::kPlain;
  bool verbose = false;
  PidParams gains;                       // the shipped PID's, flown as they are
};

void VisitProbe(Archive& a, ProbeParams& p) {
  a.Path("library", p.library, true, {"", "a shared library"});
  a.String("label", p.label, false);
  a.NumberMap("extra", p.extra);
  a.Section("tuning", [&p](Archive& s) {
    s.Vec3("weights", p.weights, kPositive);
    s.Number("scale", p.scale, Range(0.0, 10.0), false, {"", "a factor"});
    s.Check(p.scale <= 5.0 * p.weights.x(), "scale", "must not exceed 5 weights[0]");
  }, false);
  a.Enum("mode", p.mode, {{"plain", ProbeMode::kPlain}, {"fancy", ProbeMode::kFancy}}, false);
  a.Bool("verbose", p.verbose, false);
  a.Section("gains", [&p](Archive& s) { VisitPidParams(s, p.gains); });
}

void RegisterProbe() {
  if (FindRegisteredController("probe")) return;
  RegisterController<ProbeParams>("probe", "a test's typed controller", VisitProbe,
                                  [](const ProbeParams& p, const ControllerContext& context) {
                                    PidParams g = p.gains;
                                    g.ts = context.control_period;
                                    return std::make_unique<PidController>(g, context.model);
                                  });
}

TEST_F(RegistryTest, TypedParametersReadValidateRoundTripAndFlyAsTheBuiltIn) {
  RegisterProbe();
  // GIVEN a controller file in its own folder naming a library one folder up, with the PID's gains
  fs::create_directories(dir_ / "ctl");
  fs::create_directories(dir_ / "lib");
  std::ofstream(dir_ / "lib" / "libprobe.so") << "not really a library\n";
  std::string gains;
  {
    std::ifstream pid(testing::SourcePath("configs/controllers/pid.yaml"));
    std::string line;
    bool in_gains = false;
    while (std::getline(pid, line)) {
      if (line.rfind("gains:", 0) == 0) in_gains = true;
      else if (!line.empty() && line[0] != ' ' && line[0] != '#') in_gains = false;
      if (in_gains) gains += line + "\n";
    }
  }
  const fs::path file = dir_ / "ctl" / "probe.yaml";
  std::ofstream(file) << "type: probe\nlibrary: ../lib/libprobe.so\nextra: {b: 2, a: 1.5}\n"
                      << "tuning: {weights: [1, 2, 3], scale: 4}\nmode: fancy\n" << gains;
  // WHEN it is loaded THEN every kind is read, the path made absolute from the file's folder
  const ScenarioConfig c = testing::LoadShipped("hover", file.string());
  const auto& p = c.controller.Params<ProbeParams>();
  EXPECT_EQ(p.library, (dir_ / "lib" / "libprobe.so").lexically_normal().string());
  EXPECT_EQ(p.label, "probe");
  EXPECT_EQ(p.extra, (std::map<std::string, double>{{"a", 1.5}, {"b", 2.0}}));
  EXPECT_EQ(p.weights, Vector3d(1, 2, 3));
  EXPECT_EQ(p.scale, 4.0);
  EXPECT_EQ(p.mode, ProbeMode::kFancy);
  EXPECT_FALSE(p.verbose);
  // AND resolved.yaml reads back to the same configuration, from another folder
  const std::string resolved = ResolvedYaml(c);
  EXPECT_NE(resolved.find("library: \"" + p.library + "\""), std::string::npos) << resolved;
  EXPECT_NE(resolved.find("extra:\n    a: 1.5\n    b: 2\n"), std::string::npos) << resolved;
  fs::create_directories(dir_ / "elsewhere");
  const fs::path again = dir_ / "elsewhere" / "resolved.yaml";
  std::ofstream(again) << resolved;
  EXPECT_EQ(ResolvedYaml(LoadScenarioConfig(again.string())), resolved);
  // AND it flies exactly as the built-in PID with the same gains (the context's control period
  // reaches it as the built-in's does)
  const RunResult probe = RunScenario(c);
  const RunResult pid = RunScenario(testing::LoadShipped("hover", "pid"));
  EXPECT_EQ(TimeseriesCsv(probe.sim.log, 1), TimeseriesCsv(pid.sim.log, 1));

  // Errors name the key, its file and line.
  const auto error = [&](const std::vector<std::string>& overrides) {
    try {
      testing::LoadShipped("hover", file.string(), overrides);
    } catch (const ConfigError& e) {
      return e;
    }
    ADD_FAILURE() << "accepted";
    return ConfigError("", 0, "", "");
  };
  EXPECT_EQ(error({"controller.tuning.scale=11"}).key(), "controller.tuning.scale");
  const ConfigError relation = error({"controller.tuning.weights=[0.5, 1, 1]"});
  EXPECT_EQ(relation.key(), "controller.tuning.scale");
  EXPECT_NE(std::string(relation.what()).find("must not exceed 5 weights[0]"), std::string::npos) << relation.what();
  EXPECT_EQ(error({"controller.mode=odd"}).key(), "controller.mode");
  EXPECT_EQ(error({"controller.extra.k=x"}).key(), "controller.extra.k");
  const ConfigError missing = error({"controller.library=nosuch.so"});
  EXPECT_EQ(missing.key(), "controller.library");
  EXPECT_NE(std::string(missing.what()).find("cannot open"), std::string::npos) << missing.what();
  std::ofstream(dir_ / "ctl" / "bad.yaml") << "type: probe\nlibrary: missing.so\n" << gains;
  const ConfigError in_file = testing::ScenarioLoadError(testing::SourcePath("scenarios/hover.yaml"), [&] {
    LoadOptions o;
    o.controller = (dir_ / "ctl" / "bad.yaml").string();
    return o;
  }());
  EXPECT_EQ(in_file.file(), (dir_ / "ctl" / "bad.yaml").string());
  EXPECT_EQ(in_file.line(), 2);
  EXPECT_EQ(in_file.key(), "controller.library");
}

TEST_F(RegistryTest, AnUnknownTypeListsTheRegisteredOnes) {
  const fs::path unknown = dir_ / "cascade.yaml";
  std::ofstream(unknown) << "type: cascade\n";
  const ConfigError e = testing::ScenarioLoadError(testing::SourcePath("scenarios/hover.yaml"), [&] {
    LoadOptions o;
    o.controller = unknown.string();
    return o;
  }());
  EXPECT_EQ(e.key(), "controller.type");
  EXPECT_EQ(e.line(), 1);
  const std::string what = e.what();
  EXPECT_NE(what.find("'cascade'"), std::string::npos) << what;
  EXPECT_NE(what.find("pid, tgelqr"), std::string::npos) << what;
  EXPECT_NE(what.find("RegisterController"), std::string::npos) << what;
}

TEST_F(RegistryTest, RegisteredTypeLoadsWithDefaultsAndRoundTripsThroughResolvedYaml) {
  // GIVEN the example's controller file, and the same controller with no params section.
  const ScenarioConfig c = testing::LoadShipped("paper_lemniscate", kGeometricYaml);
  EXPECT_EQ(c.controller.type, "geometric");
  EXPECT_EQ(c.controller.name, "geometric");
  ASSERT_EQ(c.controller.Params<ControllerParameters>().size(), 4u);
  EXPECT_EQ(c.controller.Params<ControllerParameters>().at("attitude_omega"), 20.0);
  const fs::path bare = dir_ / "bare.yaml";
  std::ofstream(bare) << "type: geometric\n";
  const ScenarioConfig d = testing::LoadShipped("paper_lemniscate", bare.string());
  EXPECT_EQ(d.controller.Params<ControllerParameters>(), c.controller.Params<ControllerParameters>());  // the file states the defaults
  // WHEN resolved.yaml is written and read back THEN it names the type and every parameter.
  const std::string resolved = ResolvedYaml(c);
  EXPECT_NE(resolved.find("type: geometric"), std::string::npos) << resolved;
  EXPECT_NE(resolved.find("position_omega: 2"), std::string::npos) << resolved;
  const fs::path again = dir_ / "resolved.yaml";
  std::ofstream(again) << resolved;
  EXPECT_EQ(ResolvedYaml(LoadScenarioConfig(again.string())), resolved);
}

TEST_F(RegistryTest, ParametersAreStrictKeysWithRangesAndOverrides) {
  const ScenarioConfig c =
      testing::LoadShipped("paper_lemniscate", kGeometricYaml, {"controller.params.position_omega=3.5"});
  EXPECT_EQ(c.controller.Params<ControllerParameters>().at("position_omega"), 3.5);
  try {
    testing::LoadShipped("paper_lemniscate", kGeometricYaml, {"controller.params.position_omega=100"});
    ADD_FAILURE() << "an out-of-range parameter was accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "controller.params.position_omega");
    EXPECT_NE(std::string(e.what()).find("[0.1, 50]"), std::string::npos) << e.what();
  }
  try {
    testing::LoadShipped("paper_lemniscate", kGeometricYaml, {"controller.params.gain=1"});
    ADD_FAILURE() << "an undeclared parameter was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown key"), std::string::npos) << e.what();
  }
  const fs::path unknown = dir_ / "unknown.yaml";
  std::ofstream(unknown) << "type: nosuch\n";
  try {
    testing::LoadShipped("paper_lemniscate", unknown.string());
    ADD_FAILURE() << "an unregistered type was accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.line(), 1);
    EXPECT_NE(std::string(e.what()).find("pid, tgelqr, se3, mellinger, indi, plugin, geometric"), std::string::npos) << e.what();
  }
}

TEST_F(RegistryTest, GeometricBaselinesDeclareTypedParametersOnce) {
  // GIVEN the shipped se3 and indi files THEN their params are their own structs, as the files say
  const ScenarioConfig se3 = testing::LoadShipped("hover", "se3", {"controller.params.position_damping=0.7"});
  EXPECT_EQ(se3.controller.Params<Se3Params>().gains.position_damping, 0.7);
  EXPECT_EQ(se3.controller.Params<Se3Params>().gains.attitude_frequency_yaw, 8.0);
  const ScenarioConfig indi = testing::LoadShipped("hover", "indi");
  EXPECT_EQ(indi.controller.Params<IndiParams>().filter_damping, 0.55);
  // AND a file without params takes the struct's defaults, which are the shipped file's values
  const fs::path bare = dir_ / "bare_indi.yaml";
  std::ofstream(bare) << "type: indi\n";
  const IndiParams d = testing::LoadShipped("hover", bare.string()).controller.Params<IndiParams>();
  EXPECT_EQ(d.filter_frequency, indi.controller.Params<IndiParams>().filter_frequency);
  EXPECT_EQ(d.gains.position_frequency_xy, indi.controller.Params<IndiParams>().gains.position_frequency_xy);
  // AND resolved.yaml writes every key and reads back to the same configuration
  const std::string resolved = ResolvedYaml(indi);
  EXPECT_NE(resolved.find("  params:\n    position_frequency_xy: 2.5\n"), std::string::npos) << resolved;
  EXPECT_NE(resolved.find("    filter_damping: 0.55\n"), std::string::npos) << resolved;
  const fs::path again = dir_ / "resolved.yaml";
  std::ofstream(again) << resolved;
  EXPECT_EQ(ResolvedYaml(LoadScenarioConfig(again.string())), resolved);
  // AND a value out of its bounds is an error naming file, line and key
  const fs::path bad = dir_ / "bad_se3.yaml";
  std::ofstream(bad) << "type: se3\nparams:\n  position_frequency_z: 2.5\n  attitude_damping: 11\n";
  const ConfigError e = testing::ScenarioLoadError(testing::SourcePath("scenarios/hover.yaml"), [&] {
    LoadOptions o;
    o.controller = bad.string();
    return o;
  }());
  EXPECT_EQ(e.file(), bad.string());
  EXPECT_EQ(e.line(), 4);
  EXPECT_EQ(e.key(), "controller.params.attitude_damping");
  EXPECT_NE(std::string(e.what()).find("[0.01, 10]"), std::string::npos) << e.what();
  // AND an undeclared key is refused, listing the declared ones
  try {
    testing::LoadShipped("hover", "mellinger", {"controller.params.filter_frequency=20"});
    ADD_FAILURE() << "mellinger accepted the INDI filter's key";
  } catch (const ConfigError& u) {
    EXPECT_EQ(u.key(), "controller.params.filter_frequency");
    EXPECT_NE(std::string(u.what()).find("position_frequency_xy"), std::string::npos) << u.what();
  }
}

TEST_F(RegistryTest, RegisteredControllerTracksThePaperLemniscate) {
  // GIVEN the paper's lemniscate WHEN the geometric controller (with acceleration feed-forward)
  // flies it THEN it completes and tracks far better than the feed-forward-free PID (0.45 m).
  constexpr double kTrackingTolM = 0.05;  // m: feed-forward tracking of a smooth 1.5 m figure-eight
  const RunResult r = RunScenario(testing::LoadShipped("paper_lemniscate", kGeometricYaml));
  EXPECT_EQ(r.report.status, RunStatus::kCompleted) << r.report.message;
  EXPECT_EQ(r.report.controller, "geometric");
  EXPECT_LT(r.report.metrics.rmse_position_3d, kTrackingTolM);
  // A slower position loop tracks worse: the parameter reaches the controller.
  const RunResult slow = RunScenario(
      testing::LoadShipped("paper_lemniscate", kGeometricYaml, {"controller.params.position_omega=0.5"}));
  EXPECT_GT(slow.report.metrics.rmse_position_3d, r.report.metrics.rmse_position_3d);
}

TEST_F(RegistryTest, SweepsOverARegisteredControllersParameters) {
  const fs::path sweep = dir_ / "omega.yaml";
  std::ofstream(sweep) << "scenario: " << testing::SourcePath("scenarios/paper_lemniscate.yaml") << "\ncontroller: "
                       << kGeometricYaml << "\noverrides: {duration: 2}\n"
                       << "grid: {controller.params.position_omega: [1.0, 3.0]}\n";
  SweepOptions o;
  o.out_dir = (dir_ / "out").string();
  o.progress = false;
  o.jobs = 1;
  const SweepOutcome s = RunSweep(LoadSweep(sweep.string()), o);
  EXPECT_EQ(s.rows, 2);
  EXPECT_EQ(s.completed, 2);
}

TEST_F(RegistryTest, RegressionBaselinesNameARegisteredController) {
  // GIVEN a baseline case flown with the registered controller, its value recorded from one run.
  const fs::path file = dir_ / "geometric.yaml";
  auto write = [&](const std::string& value) {
    std::ofstream(file) << "scenario: " << testing::SourcePath("scenarios/paper_lemniscate.yaml") << "\ncontroller: "
                        << kGeometricYaml << "\noverrides: {duration: 2}\nmetrics:\n  rmse_position_3d_m: {value: " << value
                        << ", rel_tol: 1.0e-3, abs_tol: 1.0e-6}\n";
  };
  write("null");
  const BaselineCase unrecorded = LoadBaseline(file.string());
  CheckBaselineCase(unrecorded, {});
  const RunOutcome first = RunBaselineCase(unrecorded, {});
  ASSERT_EQ(first.status, "completed") << first.message;
  const double rmse = first.report.metrics.rmse_position_3d;
  // WHEN it is checked against that value, and against one 1 % off THEN the first passes, the second regresses.
  write(FormatNumber(rmse));
  const BaselineCase c = LoadBaseline(file.string());
  EXPECT_TRUE(CheckBaseline(c, RunBaselineCase(c, {})).pass);
  write(FormatNumber(rmse * 1.01));
  const BaselineCase off = LoadBaseline(file.string());
  EXPECT_FALSE(CheckBaseline(off, RunBaselineCase(off, {})).pass);
}

}  // namespace
}  // namespace mambosim
