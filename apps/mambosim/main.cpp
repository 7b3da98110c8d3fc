// mambosim: thin command line — parse → load config → build → run → write. No physics here.

#include <filesystem>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "commands.h"
#include <mambosim/io/console.h>
#include <mambosim/io/io_error.h>

namespace mambosim::app {

int& ExitCode() {
  static int code = kExitOk;
  return code;
}

void AddCommonOptions(CLI::App* cmd, CommonOptions& o) {
  cmd->add_option("--controller", o.controller,
                  "Controller: NAME selects configs/controllers/NAME.yaml (pid, tgelqr, ...), or a path")
      ->check(CLI::Validator(
          [](std::string& name) { return name.empty() ? std::string("expected a controller name or path, got ''") : std::string(); },
          "NAME"));
  cmd->add_option("--set", o.overrides, "Override a config key: dotted.key=value (repeatable)")
      ->allow_extra_args(false);
  AddControllerTimeoutOption(cmd, o.controller_timeout);
}

void AddControllerTimeoutOption(CLI::App* cmd, double& seconds) {
  cmd->add_option("--controller-timeout", seconds,
                  "End a run controller_failed when one control step takes longer than SECONDS of wall time "
                  "(--set controller.timeout=SECONDS)")
      ->check(CLI::PositiveNumber);
}

std::vector<std::string> SearchDirs() { return {std::filesystem::current_path().string(), MAMBOSIM_DATA_DIR}; }

LoadOptions MakeLoadOptions(const CommonOptions& o) {
  LoadOptions lo;
  lo.controller = o.controller;
  lo.overrides = o.overrides;
  if (o.controller_timeout > 0.0) lo.overrides.push_back(fmt::format("controller.timeout={}", o.controller_timeout));
  lo.search_dirs = SearchDirs();
  return lo;
}

}  // namespace mambosim::app

namespace {

// The command's exit code, unless its output on stdout was lost (a full disk, /dev/full, a closed
// descriptor): then the output a 0 or 1 would vouch for is missing, and that is an I/O error.
int WithOutputFlushed(int code) {
  try {
    mambosim::FlushOutput();
  } catch (...) {
    const int io = mambosim::app::ExitForException(std::current_exception());
    return code == mambosim::app::kExitOk || code == mambosim::app::kExitRunFailed ? io : code;
  }
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace mambosim;
  ReserveStandardDescriptors();
  CLI::App app{"mambosim: closed-loop flight simulator of the Parrot Mambo minidrone"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "mambosim 0.1.0");
  app::AddRunCommands(app);
  app::AddAnalysisCommands(app);
  app::AddSweepCommands(app);
  app::AddTuneCommands(app);
  app::AddBenchCommands(app);
  app::AddViewCommands(app);
  app::AddLogCommands(app);
  InstallInterruptHandlers(app::Interrupts());
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return WithOutputFlushed(rc == 0 ? app::kExitOk : app::kExitBadInput);
  } catch (...) {
    return WithOutputFlushed(app::ExitForException(std::current_exception()));
  }
  return WithOutputFlushed(app::ExitCode());
}
