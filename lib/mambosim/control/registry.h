#pragma once
/// The controller registry: every controller a scenario can name with `controller.type` — the
/// built-in ones (pid, tgelqr; the geometric baselines se3, mellinger, indi of
/// control/baselines.h) and a library user's — is registered here, with its parameters
/// declared once through an Archive (mambosim/schema/archive.h): the same declaration reads and
/// validates them (errors name file, line and key), writes them to resolved.yaml and documents
/// them; --set and sweep parameters override them like any other key.
///
/// A registration is a type name, a default parameter value of the type's own struct, a visit
/// function declaring the controller section's keys (after the common `type`, `name` and
/// `model`), and a design function. Registering a struct type P:
///
///   struct MyGains { double kp = 1.0; Vector3d kr = Vector3d::Ones(); };
///   void VisitMyGains(Archive& a, MyGains& g) {
///     a.Section("gains", [&](Archive& s) {
///       s.Number("kp", g.kp, kPositive, true, {"1/s", "position gain"});
///       s.Vec3("kr", g.kr, kPositive, true, {"1/s²", "attitude gains"});
///     });
///   }
///   RegisterController<MyGains>("mine", "my controller", VisitMyGains,
///       [](const MyGains& g, const ControllerContext& ctx) { return std::make_unique<Mine>(g, ctx.model); });
///
/// A controller loaded from elsewhere (a shared library) declares a file path, a string and an
/// open mapping of numbers, e.g. `{type: plugin, library: lib.so, name: mine, params: {k: 1}}`:
///   a.Path("library", p.library); a.String("name", p.name); a.NumberMap("params", p.params);
/// (Path resolves relative to the YAML file that names it.) A scenario's configuration holds the
/// parameters as a value (ControllerConfig::params, a std::any of P), so code edits them typed:
/// `config.controller.Params<PidParams>().xy_p = 0.3`.
///
/// Process-wide by necessity (a sweep or `regress` loads every run's configuration from a file by
/// name): register before loading scenarios; registering is thread-safe, and entries are never
/// removed. The simpler ControllerFactory (numbers under `params:`) registers through the same.

#include <any>
#include <functional>
#include <map>
#include <memory>
#include <stdexcept>
#include <optional>
#include <string>
#include <vector>

#include <mambosim/control/controller.h>
#include <mambosim/schema/archive.h>

namespace mambosim {

/// What a controller is designed for: the controller's own model of the vehicle (docs/design.md
/// §5: it may differ from the plant; the engine's allocator mixes with it) and the scenario's
/// control period.
struct ControllerContext {
  VehicleParams model;
  double control_period = 0.005;  // s
  /// The onboard sensors when an estimator other than the truth flies (estimator.type ≠ truth),
  /// else none: a controller that reads the raw sensors (Controller::reads_sensors) cannot be
  /// designed without them (std::invalid_argument, a configuration error).
  std::optional<SensorSuiteInfo> sensors;
};

/// A controller that reads the raw sensors (Controller::reads_sensors) designed for a scenario
/// without them (ControllerContext::sensors empty): a configuration error naming estimator.type.
class SensorsUnavailable : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Throws SensorsUnavailable when `controller` reads the raw sensors and `context` has none. Every
/// design calls it on the one controller it makes at load.
void CheckSensorInput(const Controller& controller, const ControllerContext& context);

/// Makes a fresh controller for one run (one instance per run, so runs on several threads share
/// nothing mutable). Called from several threads at once: it must not change what it captured.
using ControllerMaker = std::function<std::unique_ptr<Controller>()>;

/// One controller type, as the registry holds it (type-erased; RegisterController<P> makes one).
struct ControllerRegistration {
  std::string type;   // the YAML `controller.type`: letters, digits and _
  std::string doc;    // one line, for the configuration reference
  std::any defaults;  // the parameters before a file is read: a P
  /// Declares every key of the controller section after type, name and model (`params` holds a P).
  std::function<void(Archive& a, std::any& params)> visit;
  /// Designs the controller once per scenario (what is costly, e.g. an LQR's CARE) and returns
  /// the maker of each run's controller. Throws std::invalid_argument when it cannot be designed
  /// (a configuration error, reported at load with the controller section's file and line).
  std::function<ControllerMaker(const std::any& params, const ControllerContext& context)> design;
};

/// Make `r.type` selectable. Throws std::invalid_argument when the type is not a name of letters,
/// digits and _, is registered already (the built-in ones included), or a function is empty.
void RegisterController(ControllerRegistration r);

/// The registration of struct P: `visit` declares its keys; `make` builds a run's controller. The
/// design at load makes one controller (so that one that cannot be made is a configuration error).
template <class P>
ControllerRegistration MakeControllerRegistration(
    std::string type, std::string doc, std::function<void(Archive&, P&)> visit,
    std::function<std::unique_ptr<Controller>(const P&, const ControllerContext&)> make, P defaults = P{}) {
  ControllerRegistration r;
  r.type = std::move(type);
  r.doc = std::move(doc);
  r.defaults = std::move(defaults);
  if (visit) r.visit = [visit](Archive& a, std::any& p) { visit(a, std::any_cast<P&>(p)); };
  if (make) {
    r.design = [make, type = r.type](const std::any& p, const ControllerContext& context) -> ControllerMaker {
      const P params = std::any_cast<const P&>(p);
      const std::unique_ptr<Controller> one = make(params, context);
      if (!one) throw std::invalid_argument("controller type '" + type + "': its factory made none");
      CheckSensorInput(*one, context);
      return [make, params, context] { return make(params, context); };
    };
  }
  return r;
}

/// Registers struct P (MakeControllerRegistration).
template <class P>
void RegisterController(std::string type, std::string doc, std::function<void(Archive&, P&)> visit,
                        std::function<std::unique_ptr<Controller>(const P&, const ControllerContext&)> make,
                        P defaults = P{}) {
  RegisterController(MakeControllerRegistration<P>(std::move(type), std::move(doc), std::move(visit), std::move(make),
                                                   std::move(defaults)));
}

/// The registered controller `type`, or nullptr. The pointer stays valid for the process.
const ControllerRegistration* FindRegisteredController(const std::string& type);

/// Every registered type, the built-in ones first, then in registration order.
std::vector<std::string> RegisteredControllerTypes();

/// The registry's error for an unknown type, listing the registered ones.
std::string UnknownControllerMessage(const std::string& type);

// ---- The simple form: a controller whose parameters are numbers under `params:` ----

/// One number of a registered controller's `params:` section.
struct ControllerParameter {
  std::string name;             // the key: letters, digits and _
  double default_value = 0.0;   // used when the key is absent
  double min = -1e300, max = 1e300;  // the accepted range, both ends included
};

/// The one rule for declared numbers (a ControllerFactory's, a plugin's `mambosim_param`s): each
/// name letters, digits and _, declared once, and min ≤ default ≤ max, all three finite. "" if
/// `parameters` keep it, else the first breach ("parameter 'k' declared twice", ...).
std::string ParameterDeclarationProblem(const std::vector<ControllerParameter>& parameters);

/// A simple controller's parameters by name (every declared parameter present); its
/// ControllerConfig::params holds one.
using ControllerParameters = std::map<std::string, double>;

/// A controller with numbers under `params:`, registered as a ControllerRegistration.
struct ControllerFactory {
  std::string type;                             // the YAML `type`
  std::vector<ControllerParameter> parameters;  // the keys of `params:`, in resolved.yaml order
  /// Builds the controller for the controller's vehicle model, which its model() returns.
  /// Throws std::invalid_argument when it cannot be designed (a configuration error).
  std::function<std::unique_ptr<Controller>(const ControllerParameters& params, const VehicleParams& model)> make;
};

/// Make `factory.type` selectable. Throws std::invalid_argument as RegisterController above, and
/// when a parameter is declared twice, is not a name, or has its default outside its range.
void RegisterController(ControllerFactory factory);

}  // namespace mambosim
