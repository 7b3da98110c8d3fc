// The controller registry: a library user's controller (the example's geometric controller,
// examples/custom_controller) selected by name in YAML, overridden by --set, swept, and flown.

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <gtest/gtest.h>

#include "../examples/custom_controller/geometric_controller.h"
#include <mambosim/control/registry.h>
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
  ControllerFactory no_make = factory("ok3");
  no_make.make = nullptr;
  EXPECT_THROW(RegisterController(no_make), std::invalid_argument);
  EXPECT_EQ(FindRegisteredController("ok1"), nullptr);
}

TEST_F(RegistryTest, RegisteredTypeLoadsWithDefaultsAndRoundTripsThroughResolvedYaml) {
  // GIVEN the example's controller file, and the same controller with no params section.
  const ScenarioConfig c = testing::LoadShipped("paper_lemniscate", kGeometricYaml);
  EXPECT_EQ(c.controller.type, ControllerType::kRegistered);
  EXPECT_EQ(c.controller.registered_type, "geometric");
  EXPECT_EQ(c.controller.name, "geometric");
  ASSERT_EQ(c.controller.params.size(), 4u);
  EXPECT_EQ(c.controller.params.at("attitude_omega"), 20.0);
  const fs::path bare = dir_ / "bare.yaml";
  std::ofstream(bare) << "type: geometric\n";
  const ScenarioConfig d = testing::LoadShipped("paper_lemniscate", bare.string());
  EXPECT_EQ(d.controller.params, c.controller.params);  // the file states the defaults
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
  EXPECT_EQ(c.controller.params.at("position_omega"), 3.5);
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
    EXPECT_NE(std::string(e.what()).find("pid, tgelqr, se3, mellinger, indi, geometric"), std::string::npos) << e.what();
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
