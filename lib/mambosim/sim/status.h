#pragma once
/// How a run ended: the one status vocabulary of metrics.json, summary.csv, journal.csv, the
/// baselines and the tools (README "Run statuses").

#include <optional>
#include <string>
#include <string_view>

namespace mambosim {

enum class RunStatus {
  kCompleted,         // the full duration, in the air or not touching the ground
  kDiverged,          // a state bound was passed (TerminationBounds), or the state went non-finite
  kCrashed,           // a ground strike (contact off), the body below the plane, or a hard impact
  kIntegratorFailed,  // CVODE gave up
  kControllerFailed,  // the controller (or estimator) threw, or its output was non-finite
  kLanded,            // the full duration, ending on the ground (contact on)
  // A sweep's or a regression's run that never flew or whose outputs were lost:
  kConfigError,       // its configuration was rejected
  kIoError,           // its outputs could not be written (--resume flies it again)
  kError,             // anything else went wrong
};

/// The status's name: "completed", "diverged", ..., "config_error", "io_error", "error".
std::string ToString(RunStatus status);
/// The status called `name`, or none.
std::optional<RunStatus> ParseRunStatus(std::string_view name);
/// The run went its full duration (completed, or landed).
inline bool RanToEnd(RunStatus s) { return s == RunStatus::kCompleted || s == RunStatus::kLanded; }
/// The same for a status read from a file by its name (an unknown name did not run to its end).
inline bool RanToEnd(std::string_view name) {
  const std::optional<RunStatus> s = ParseRunStatus(name);
  return s && RanToEnd(*s);
}

}  // namespace mambosim
