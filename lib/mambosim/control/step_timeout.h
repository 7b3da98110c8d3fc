#pragma once
/// A bound on the wall time of one control step (`controller.timeout`, `--controller-timeout`):
/// a controller whose step takes longer ends its run controller_failed, naming the step's time and
/// the bound, instead of stalling a sweep. The step is measured after it returns: code that never
/// returns (an endless loop in a plugin) cannot be stopped from inside the process, so fly
/// untrusted code in its own process (docs/plugins.md).

#include <memory>

#include <mambosim/control/controller.h>

namespace mambosim {

/// `controller` with every Step/StepCommand timed (std::chrono::steady_clock) against `seconds`;
/// otherwise it is `controller`, call for call (the same commands, bit for bit).
std::unique_ptr<Controller> WithStepTimeout(std::unique_ptr<Controller> controller, double seconds);

}  // namespace mambosim
