#pragma once
// Shared test fixtures: load the shipped configs (the real ones, not copies), a fresh directory
// per test, whole-file reads, an open-loop controller.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include <mambosim/control/controller.h>
#include <mambosim/scenario/config.h>
#include <mambosim/model/mixer.h>

namespace mambosim::testing {

inline std::string SourcePath(const std::string& rel) { return std::string(MAMBOSIM_SOURCE_DIR) + "/" + rel; }

inline ScenarioConfig LoadShipped(const std::string& scenario, const std::string& controller = "",
                                  const std::vector<std::string>& overrides = {}) {
  LoadOptions o;
  o.controller = controller;
  o.overrides = overrides;
  o.search_dirs = {MAMBOSIM_SOURCE_DIR};
  return LoadScenarioConfig(SourcePath("scenarios/" + scenario + ".yaml"), o);
}

/// Holds one set of motor commands forever: the plant's open-loop response. It commands the
/// wrench that `model`'s mixer maps back to `cmd` (to round-off: the allocation matrix times its
/// inverse is the identity to ~1e-16 relative), so the engine's allocator holds `cmd`.
class ConstantCommand final : public Controller {
 public:
  ConstantCommand(const VehicleParams& model, const Vector4d& cmd)
      : model_(model),
        wrench_(Mixer(model).WrenchFromThrusts(cmd * (model.thrust_coefficient * model.command_to_speed_sq))) {}
  Wrench Step(double, const State&, const FlatOutput&) override { return wrench_; }
  const VehicleParams& model() const override { return model_; }
  void Reset() override {}
  std::string Name() const override { return "constant"; }

 private:
  VehicleParams model_;
  Wrench wrench_;
};

inline VehicleParams MamboParams() { return BuildVehicle(LoadShipped("hover").vehicle); }

/// The ConfigError that loading the scenario file `path` throws (fails the test if none).
inline ConfigError ScenarioLoadError(const std::string& path, const LoadOptions& o = {}) {
  try {
    LoadScenarioConfig(path, o);
  } catch (const ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "no ConfigError for " << path;
  return ConfigError("", 0, "", "");
}

/// The whole contents of a file ("" if it cannot be read).
inline std::string ReadFile(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// A fixture whose tests each get an empty directory dir_, removed afterwards.
class TempDirTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() /
           ("mambosim_" + std::string(info->test_suite_name()) + "_" + info->name() + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::filesystem::path dir_;
};

}  // namespace mambosim::testing
