#pragma once
// The controller half of the extension _mambosim (bindings_controllers.cpp): Python controllers
// registered as controller types, sweep shards merged, regress and tune.
#include <string>
#include <vector>

#include <pybind11/pybind11.h>

namespace mambosim {

namespace py = pybind11;

struct SweepOutcome;

/// A sweep's or a merge's outcome as the dict mambosim.sweep and mambosim.merge return.
py::dict SweepOutcomeDict(const std::string& name, const SweepOutcome& r);

/// Adds register_python_controller, sweep_name, merge, regress and tune to `m`; `search_dirs`:
/// where controller NAMEs are found.
void BindControllers(py::module_& m, const std::vector<std::string>& search_dirs);

}  // namespace mambosim
