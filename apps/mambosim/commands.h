#pragma once
// Subcommand registration. Each command file adds its CLI11 subcommand and a callback; the
// callback may throw (ConfigError, std::runtime_error), main() turns that into a message and an
// exit code (exit_code.h).

#include <cmath>
#include <exception>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "exit_code.h"
#include <mambosim/io/console.h>
#include <mambosim/scenario/config.h>

namespace mambosim::app {

/// Upper bound of --jobs: more threads than this only cost memory (each run is one thread).
inline constexpr int kMaxJobs = 1024;

/// For options whose empty value would silently mean "not given" (--out "", --shard ""): an error.
inline const CLI::Validator kNonEmpty(
    [](std::string& value) { return value.empty() ? std::string("must not be empty") : std::string(); }, "", "NONEMPTY");

/// For numbers that must be finite and ≥ 0 (CLI11's ranges let NaN through).
inline const CLI::Validator kNonNegativeFinite(
    [](std::string& value) {
      double v = 0.0;
      try {
        std::size_t used = 0;
        v = std::stod(value, &used);
        if (used != value.size()) return std::string("expected a number, got '" + value + "'");
      } catch (const std::exception&) {
        return std::string("expected a number, got '" + value + "'");
      }
      return std::isfinite(v) && v >= 0.0 ? std::string() : std::string("must be a finite number ≥ 0");
    },
    "", "NONNEGATIVE");

/// The options every scenario-taking command shares: --controller and --set.
struct CommonOptions {
  std::string controller;
  std::vector<std::string> overrides;
  double controller_timeout = 0.0;  // s; 0: none (--controller-timeout, i.e. --set controller.timeout=)
};
/// --controller-timeout SECONDS on `cmd`, into `seconds`.
void AddControllerTimeoutOption(CLI::App* cmd, double& seconds);
void AddCommonOptions(CLI::App* cmd, CommonOptions& o);
LoadOptions MakeLoadOptions(const CommonOptions& o);
/// Where a controller name (--controller NAME, a sweep's, tune's or baseline's) is looked for after
/// the scenario's folder and its parent: the current directory, then the installed data
/// (MAMBOSIM_DATA_DIR), each as DIR/configs/controllers/NAME.yaml.
std::vector<std::string> SearchDirs();

/// Set by a subcommand's callback: main() returns it.
int& ExitCode();

void AddRunCommands(CLI::App& app);       // run, validate, compare  (cmd_run.cpp)
void AddAnalysisCommands(CLI::App& app);  // gains, reference        (cmd_analysis.cpp)
void AddSweepCommands(CLI::App& app);     // sweep, merge, regress   (cmd_sweep.cpp)
void AddTuneCommands(CLI::App& app);      // tune                    (cmd_tune.cpp)
void AddBenchCommands(CLI::App& app);     // bench                   (cmd_bench.cpp)
void AddViewCommands(CLI::App& app);      // view                    (cmd_view.cpp)
void AddLogCommands(CLI::App& app);       // replay, vibration, predict, fit, fly-log (cmd_log.cpp)

}  // namespace mambosim::app
