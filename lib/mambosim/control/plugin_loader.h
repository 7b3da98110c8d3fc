#pragma once
/// Controllers from shared libraries (docs/plugins.md): a library exporting the C ABI of
/// <mambosim/plugin.h> is loaded once (dlopen), checked (ABI version, symbol, controller name,
/// command level, declared parameters), and each run gets its own instance behind the Controller
/// interface, so a sweep's threads share nothing mutable of the plugin.

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <mambosim/control/controller.h>
#include <mambosim/control/registry.h>
#include <mambosim/plugin.h>

namespace mambosim {

/// Why a plugin cannot be loaded or instantiated; the message names the library and, for a
/// loader failure, carries the dynamic loader's own message (dlerror).
class PluginError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One parameter a plugin controller declares (mambosim_param), under the registry's one rule
/// (ParameterDeclarationProblem).
using PluginParameter = ControllerParameter;

/// A controller of a loaded plugin library. Immutable; shared by every run that flies it.
class PluginControllerType {
 public:
  /// Loads `library` (a path; the process keeps it loaded) and finds controller `name` in it.
  /// PluginError when the file cannot be loaded, has no mambosim_plugin symbol, was built for
  /// another ABI version, has no controller `name`, declares a command level or input this
  /// mambosim cannot fly, malformed parameters or a missing function.
  static std::shared_ptr<const PluginControllerType> Load(const std::string& library, const std::string& name);

  const std::string& library() const { return library_; }
  const std::string& name() const { return name_; }
  const std::vector<PluginParameter>& parameters() const { return parameters_; }

  /// Whether the controller reads the raw sensors (input MAMBOSIM_INPUT_SENSORS: a flight code).
  bool reads_sensors() const { return c_->input == MAMBOSIM_INPUT_SENSORS; }

  /// A new instance for one run (create()), with one value per declared parameter in declaration
  /// order, the controller's vehicle model, the control period and, for a controller on the raw
  /// sensors, the sensor suite (ControllerContext::sensors). PluginError with create()'s message
  /// when it returns none, or when a controller on the sensors is given none.
  std::unique_ptr<Controller> Make(const std::vector<double>& params, const VehicleParams& model,
                                   double control_period, const SensorSuiteInfo* sensors = nullptr) const;

  PluginControllerType(std::string library, std::string name, const mambosim_controller* c,
                       std::vector<PluginParameter> parameters)
      : library_(std::move(library)), name_(std::move(name)), c_(c), parameters_(std::move(parameters)) {}

 private:
  std::string library_, name_;
  const mambosim_controller* c_;  // in the library's static data, which stays loaded
  std::vector<PluginParameter> parameters_;
};

/// The C ABI's vehicle for `v`.
mambosim_vehicle ToPluginVehicle(const VehicleParams& v);

/// The C ABI's sensor suite for `s`, and readings for `r` (has_sensors aside).
mambosim_sensor_suite ToPluginSensorSuite(const SensorSuiteInfo& s);
void ToPluginSensors(const SensorReadings& r, mambosim_sensors& out);

/// `controller: {type: plugin, library: FILE, name: NAME, params: {...}}` as read: the parameters
/// of the registered type `plugin` (ControllerConfig::params holds one).
struct PluginControllerParams {
  std::string library;         // absolute (Archive::Path resolves it relative to the file naming it)
  std::string name;            // the controller in the library (also the run's controller name)
  std::vector<double> values;  // one per declared parameter, in declaration order
  std::shared_ptr<const PluginControllerType> type;  // loaded when the section was read
};

/// The registration of `type: plugin` (the registry's built-ins include it): reading the section
/// loads the library and checks it (a failure is a ConfigError at controller.library with the
/// loader's message), then reads `params:` against the controller's declared parameters (names
/// and ranges: an unknown or out-of-range key is an error at its own line); the design makes one
/// instance (create() refusing is a configuration error) and each run its own.
ControllerRegistration PluginControllerRegistration();

}  // namespace mambosim
