// mambosim: thin command line — parse → load config → build → run → write. No physics here.

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "io/config.h"
#include "io/output.h"

namespace {
namespace fs = std::filesystem;
using namespace mambosim;

// Exit codes (documented in the README).
constexpr int kExitOk = 0;
constexpr int kExitRunFailed = 1;      // the simulation ended early (diverged, crashed, ...)
constexpr int kExitBadInput = 2;       // configuration or command-line error
constexpr int kExitInternal = 3;       // a bug: an invariant check failed

struct CommonOptions {
  std::string controller;
  std::vector<std::string> overrides;
};

void AddCommon(CLI::App* cmd, CommonOptions& o) {
  cmd->add_option("--controller", o.controller,
                  "Controller: NAME selects configs/controllers/NAME.yaml (pid, tgelqr, ...), or a path");
  cmd->add_option("--set", o.overrides, "Override a config key: dotted.key=value (repeatable)")
      ->allow_extra_args(false);
}

LoadOptions MakeLoadOptions(const CommonOptions& o) {
  LoadOptions lo;
  lo.controller = o.controller;
  lo.overrides = o.overrides;
  lo.search_dirs = {MAMBOSIM_DATA_DIR};
  return lo;
}

int CmdRun(const std::string& scenario, const CommonOptions& common, std::string out_dir, bool quiet) {
  const ScenarioConfig config = LoadScenario(scenario, MakeLoadOptions(common));
  if (out_dir.empty()) out_dir = (fs::path("runs") / fmt::format("{}-{}", config.name, config.controller.name)).string();
  const RunResult result = RunScenario(config);
  WriteRunOutputs(out_dir, config, result);
  const RunReport& r = result.report;
  if (!quiet) {
    fmt::print("{} / {}: {}{}\n", r.scenario, r.controller, ToString(r.status),
               r.message.empty() ? "" : " (" + r.message + ")");
    fmt::print("  simulated {:.3f} s in {:.1f} ms ({:.0f}x real time), CVODE {} steps, {} RHS evaluations\n",
               r.simulated_time, 1e3 * r.wall_time, r.simulated_time / std::max(r.wall_time, 1e-12), r.cvode.steps,
               r.cvode.rhs_evals);
    fmt::print("  position RMSE {:.4g} m (x {:.4g}, y {:.4g}, z {:.4g}), max {:.4g} m, attitude RMS {:.3g} deg\n",
               r.metrics.rmse_position_3d, r.metrics.rmse_position.x(), r.metrics.rmse_position.y(),
               r.metrics.rmse_position.z(), r.metrics.max_position_error, r.metrics.rms_attitude_error_deg);
    fmt::print("  outputs: {}/{{timeseries.csv,metrics.json,resolved.yaml}}\n", out_dir);
  }
  return r.status == RunStatus::kCompleted ? kExitOk : kExitRunFailed;
}

int CmdValidate(const std::vector<std::string>& scenarios, const CommonOptions& common) {
  for (const auto& s : scenarios) {
    const ScenarioConfig c = LoadScenario(s, MakeLoadOptions(common));
    fmt::print("{}: ok ({} / {}, {} s)\n", s, c.name, c.controller.name, c.sim.duration);
  }
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"mambosim: closed-loop flight simulator of the Parrot Mambo minidrone"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "mambosim 0.1.0");

  CommonOptions run_common;
  std::string run_scenario, run_out;
  bool run_quiet = false;
  CLI::App* run = app.add_subcommand("run", "Fly one scenario; write timeseries.csv, metrics.json, resolved.yaml");
  run->add_option("scenario", run_scenario, "Scenario YAML file")->required();
  AddCommon(run, run_common);
  run->add_option("--out", run_out, "Output directory (default runs/<scenario>-<controller>/)");
  run->add_flag("--quiet", run_quiet, "No summary on stdout");

  CommonOptions val_common;
  std::vector<std::string> val_scenarios;
  CLI::App* validate = app.add_subcommand("validate", "Check scenario configurations without running them");
  validate->add_option("scenarios", val_scenarios, "Scenario YAML files")->required();
  AddCommon(validate, val_common);

  CLI11_PARSE(app, argc, argv);
  try {
    if (*run) return CmdRun(run_scenario, run_common, run_out, run_quiet);
    if (*validate) return CmdValidate(val_scenarios, val_common);
  } catch (const ConfigError& e) {
    fmt::print(stderr, "mambosim: error: {}\n", e.what());
    return kExitBadInput;
  } catch (const std::logic_error& e) {
    fmt::print(stderr, "mambosim: internal error: {}\n", e.what());
    return kExitInternal;
  } catch (const std::exception& e) {
    fmt::print(stderr, "mambosim: error: {}\n", e.what());
    return kExitBadInput;
  }
  return kExitOk;
}
