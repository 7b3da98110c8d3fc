#pragma once
/// The controller registry: a library user's own Controller, registered under a name, is
/// selectable in YAML like the shipped ones (`controller: {type: NAME, params: {...}}`), hence by
/// --set, in sweeps and in regression baselines. The built-in types (pid, tgelqr) are not in it;
/// the geometric baselines (se3, mellinger, indi: control/baselines.h) are, from the start.
///
/// Process-wide by necessity (a sweep or `regress` loads every run's configuration from a file by
/// name), and the project's only registry: register before loading scenarios; registering is
/// thread-safe, and entries are never removed.

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <mambosim/control/controller.h>

namespace mambosim {

/// One number of a registered controller's `params:` section.
struct ControllerParameter {
  std::string name;             // the key: letters, digits and _
  double default_value = 0.0;   // used when the key is absent
  double min = -1e300, max = 1e300;  // the accepted range, both ends included
};

/// A registered controller's parameters by name (every declared parameter present).
using ControllerParameters = std::map<std::string, double>;

/// What a library user registers.
struct ControllerFactory {
  std::string type;                             // the YAML `type`
  std::vector<ControllerParameter> parameters;  // the keys of `params:`, in resolved.yaml order
  /// Builds the controller for the controller's vehicle model (docs/design.md §5: it may differ
  /// from the plant), which its model() returns: the engine's allocator mixes with it. Throws
  /// std::invalid_argument when it cannot be designed (a configuration error).
  std::function<std::unique_ptr<Controller>(const ControllerParameters& params, const VehicleParams& model)> make;
};

/// Make `factory.type` selectable. Throws std::invalid_argument when the type is not a name of
/// letters, digits and _, is a built-in type (pid, tgelqr), is registered already, declares a
/// parameter twice or a default outside its range, or `make` is empty.
void RegisterController(ControllerFactory factory);

/// The registered controller `type`, or nullptr. The pointer stays valid for the process.
const ControllerFactory* FindRegisteredController(const std::string& type);

/// Every registered type, in registration order.
std::vector<std::string> RegisteredControllerTypes();

}  // namespace mambosim
