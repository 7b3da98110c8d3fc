// The controller registry's contract over every registered type (control/registry.h): each has a
// doc line, holds hover started on the reference, and round-trips through resolved.yaml — the
// file reloads to the same configuration and flies the same run bit for bit. A type registered
// without a configuration here fails the first test: the contract covers every implementation.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <mambosim/control/registry.h>
#include <mambosim/scenario/config.h>
#include <mambosim/scenario/output.h>
#include <mambosim/sim/timeseries.h>

namespace mambosim {
namespace {
namespace fs = std::filesystem;

std::string SourcePath(const std::string& relative) { return std::string(MAMBOSIM_SOURCE_DIR) + "/" + relative; }

/// A controller file for each built-in type: the shipped one, and for `plugin` the example C
/// plugin (examples/plugins/geometric.c) as the build made it.
std::map<std::string, std::string> ControllerFiles(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const char* type : {"pid", "tgelqr", "se3", "mellinger", "indi"})
    files[type] = SourcePath(std::string("configs/controllers/") + type + ".yaml");
  const fs::path plugin = dir / "plugin.yaml";
  std::ofstream(plugin) << "type: plugin\nlibrary: " << MAMBOSIM_TEST_PLUGIN_DIR << "/libgeometric_c.so\n"
                        << "name: geometric_c\n"
                        << "params: {position_omega: 2.0, position_zeta: 0.9, attitude_omega: 20.0, attitude_zeta: 0.8}\n";
  files["plugin"] = plugin.string();
  return files;
}

LoadOptions Options(const std::string& controller, std::vector<std::string> overrides = {}) {
  LoadOptions o;
  o.controller = controller;
  o.overrides = std::move(overrides);
  return o;
}

// A regulator, not a hold of the start: at most a fifth of the 17 cm offset is left after 8 s.
// The slowest shipped loop is TG-ELQR's with the paper's Bryson weights (position errors of
// 1–2 m tolerated, docs/design.md §5.2), 1.2 cm left; the PID's 0.4 cm, the geometric ones' < 1 µm.
constexpr double kReturned = 0.035;  // m

class ControllerContract : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("mambosim_controller_contract_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    files_ = ControllerFiles(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
  std::map<std::string, std::string> files_;
};

TEST_F(ControllerContract, EveryRegisteredTypeHasADocAndHoldsHover) {
  const std::vector<std::string> types = RegisteredControllerTypes();
  ASSERT_GE(types.size(), 6u);
  for (const std::string& type : types) {
    SCOPED_TRACE(type);
    ASSERT_TRUE(files_.count(type)) << "registered type '" << type << "' has no configuration in this contract";
    EXPECT_FALSE(FindRegisteredController(type)->doc.empty());
    // GIVEN hover, started on the reference, flown by this type for 4 s
    const Scenario s = LoadScenario(SourcePath("scenarios/hover.yaml"), Options(files_.at(type), {"duration=4"}));
    EXPECT_EQ(s.config().controller.type, type);
    // WHEN it flies THEN it completes, within 1 mm of the point throughout
    const RunResult r = RunScenario(s);
    ASSERT_EQ(r.report.status, RunStatus::kCompleted) << r.report.message;
    EXPECT_LT(r.report.metrics.max_position_error, 1e-3);
    // AND displaced by 10 cm on every axis it returns towards the point: within kReturned after 8 s
    const RunResult back = RunScenario(LoadScenario(
        SourcePath("scenarios/hover.yaml"),
        Options(files_.at(type), {"duration=8", "initial_state.position_offset=[0.1, -0.1, 0.1]"})));
    ASSERT_EQ(back.report.status, RunStatus::kCompleted) << back.report.message;
    std::printf("%-10s offset 17.3 cm: %.3g m after 8 s\n", type.c_str(), back.report.metrics.final_position_error);
    EXPECT_LT(back.report.metrics.final_position_error, kReturned);
  }
}

TEST_F(ControllerContract, EveryRegisteredTypeRoundTripsThroughResolvedYaml) {
  for (const std::string& type : RegisteredControllerTypes()) {
    SCOPED_TRACE(type);
    ASSERT_TRUE(files_.count(type));
    // GIVEN a short flight of the lemniscate with an edit of the controller model
    const Scenario s = LoadScenario(SourcePath("scenarios/paper_lemniscate.yaml"),
                                    Options(files_.at(type), {"duration=1.5", "controller.model.mass=0.065"}));
    const std::string resolved = ResolvedYaml(s.config());
    EXPECT_NE(resolved.find("  type: " + type + "\n"), std::string::npos) << resolved;
    // WHEN resolved.yaml is loaded from another folder
    const fs::path elsewhere = dir_ / ("resolved_" + type);
    fs::create_directories(elsewhere);
    std::ofstream(elsewhere / "resolved.yaml") << resolved;
    const Scenario again = LoadScenario((elsewhere / "resolved.yaml").string());
    // THEN it writes the same configuration and flies the same run, bit for bit
    EXPECT_EQ(ResolvedYaml(again.config()), resolved);
    const RunResult a = RunScenario(s), b = RunScenario(again);
    ASSERT_EQ(a.report.status, RunStatus::kCompleted) << a.report.message;
    EXPECT_TRUE(TimeseriesCsv(a.sim.log, 1) == TimeseriesCsv(b.sim.log, 1));
    EXPECT_EQ(a.report.metrics.rmse_position_3d, b.report.metrics.rmse_position_3d);
  }
}

}  // namespace
}  // namespace mambosim
