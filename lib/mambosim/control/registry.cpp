#include <mambosim/control/registry.h>

#include <mambosim/control/baselines.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <mutex>
#include <set>
#include <stdexcept>

#include <fmt/format.h>

#include <mambosim/control/pid.h>
#include <mambosim/control/plugin_loader.h>
#include <mambosim/control/tgelqr.h>

namespace mambosim {

namespace {

bool IsName(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
  });
}

// The shipped controllers, registered like a library user's.
ControllerRegistration PidRegistration() {
  ControllerRegistration r;
  r.type = "pid";
  r.doc = "the Simulink flight control system's cascaded PID (docs/design.md §5.1)";
  r.defaults = PidParams{};
  r.visit = [](Archive& a, std::any& p) { a.Section("gains", [&p](Archive& s) { VisitPidParams(s, std::any_cast<PidParams&>(p)); }, true,
                                                               {"", "the loops' gains"}); };
  r.design = [](const std::any& p, const ControllerContext& context) -> ControllerMaker {
    PidParams params = std::any_cast<const PidParams&>(p);
    params.ts = context.control_period;  // its forward-Euler integrators run at the control period
    PidController check(params, context.model);
    return [params, model = context.model] { return std::make_unique<PidController>(params, model); };
  };
  return r;
}

ControllerRegistration TgElqrRegistration() {
  ControllerRegistration r;
  r.type = "tgelqr";
  r.doc = "the paper's trajectory-generation error-state LQR (docs/design.md §5.2)";
  r.defaults = TgElqrParams{};
  r.visit = [](Archive& a, std::any& p) { VisitTgElqrParams(a, std::any_cast<TgElqrParams&>(p)); };
  r.design = [](const std::any& p, const ControllerContext& context) -> ControllerMaker {
    const TgElqrParams& params = std::any_cast<const TgElqrParams&>(p);
    // The hover CARE is solved once here; every run's controller reuses the design.
    const std::shared_ptr<const TgElqrHoverDesign> design = TgElqrController(params, context.model).hover_design();
    return [params, model = context.model, design] { return std::make_unique<TgElqrController>(params, model, design); };
  };
  return r;
}

void CheckRegistration(const ControllerRegistration& r) {
  if (!IsName(r.type)) throw std::invalid_argument("controller type '" + r.type + "': expected letters, digits and _");
  if (!r.visit || !r.design || !r.defaults.has_value())
    throw std::invalid_argument("controller type '" + r.type + "': no factory function");
}

}  // namespace

/// A ControllerFactory as a registration: `params:` holds each declared number once.
ControllerRegistration FromFactory(ControllerFactory factory);

namespace {

struct Registry {
  // The shipped controllers, then the geometric baselines (docs/design.md §5.3), from the start.
  Registry() {
    for (ControllerRegistration r : {PidRegistration(), TgElqrRegistration()}) entries.push_back(std::move(r));
    for (ControllerRegistration& r : BaselineControllerRegistrations()) entries.push_back(std::move(r));
    entries.push_back(PluginControllerRegistration());  // `type: plugin`: a shared library's controller
  }
  std::mutex mutex;
  std::deque<ControllerRegistration> entries;  // a deque: pointers to entries survive later additions
};

Registry& TheRegistry() {
  static Registry r;
  return r;
}

}  // namespace

void RegisterController(ControllerRegistration r) {
  CheckRegistration(r);
  Registry& reg = TheRegistry();
  const std::lock_guard<std::mutex> lock(reg.mutex);
  for (const auto& e : reg.entries)
    if (e.type == r.type) throw std::invalid_argument("controller type '" + r.type + "' is registered already");
  reg.entries.push_back(std::move(r));
}

std::string ParameterDeclarationProblem(const std::vector<ControllerParameter>& parameters) {
  std::set<std::string> names;
  for (std::size_t i = 0; i < parameters.size(); ++i) {
    const ControllerParameter& p = parameters[i];
    if (!IsName(p.name)) {
      std::string shown = p.name;  // a library's bytes: only printable ASCII quoted
      for (char& ch : shown)
        if (ch < 0x20 || ch > 0x7E) ch = '?';
      return fmt::format("parameter {} ('{}'): expected a name of letters, digits and _", i + 1, shown);
    }
    if (!names.insert(p.name).second) return "parameter '" + p.name + "' declared twice";
    if (!(std::isfinite(p.min) && std::isfinite(p.max) && p.min <= p.default_value && p.default_value <= p.max))
      return fmt::format("parameter '{}': default {} outside [{}, {}] (min ≤ default ≤ max, all finite)", p.name,
                         p.default_value, p.min, p.max);
  }
  return "";
}

void RegisterController(ControllerFactory factory) { RegisterController(FromFactory(std::move(factory))); }

ControllerRegistration FromFactory(ControllerFactory factory) {
  if (!IsName(factory.type))
    throw std::invalid_argument("controller type '" + factory.type + "': expected letters, digits and _");
  if (!factory.make) throw std::invalid_argument("controller type '" + factory.type + "': no factory function");
  if (const std::string why = ParameterDeclarationProblem(factory.parameters); !why.empty())
    throw std::invalid_argument("controller type '" + factory.type + "': " + why);
  ControllerParameters defaults;
  for (const auto& p : factory.parameters) defaults.emplace(p.name, p.default_value);
  ControllerRegistration r;
  r.type = factory.type;
  r.defaults = std::move(defaults);
  // `params:` holds each declared number once, absent ones at their default.
  r.visit = [parameters = factory.parameters](Archive& a, std::any& p) {
    auto& values = std::any_cast<ControllerParameters&>(p);
    a.Section("params", [&](Archive& s) {
      for (const ControllerParameter& d : parameters) {
        double& v = values.emplace(d.name, d.default_value).first->second;
        s.Number(d.name.c_str(), v, Range(d.min, d.max), false);
      }
    }, false);
  };
  r.design = [make = std::move(factory.make), type = factory.type](const std::any& p,
                                                                   const ControllerContext& context) -> ControllerMaker {
    const auto& params = std::any_cast<const ControllerParameters&>(p);
    const std::unique_ptr<Controller> one = make(params, context.model);
    if (!one) throw std::invalid_argument("controller type '" + type + "': its factory made none");
    CheckSensorInput(*one, context);
    return [make, params, model = context.model] { return make(params, model); };
  };
  return r;
}

void CheckSensorInput(const Controller& controller, const ControllerContext& context) {
  if (controller.reads_sensors() && !context.sensors)
    throw SensorsUnavailable("controller '" + controller.Name() +
                             "' reads the raw sensor readings (a flight code with its own estimator), and this scenario "
                             "has no onboard sensors: estimator.type is truth (give it an onboard estimator, e.g. "
                             "estimator: configs/estimators/simulink.yaml)");
}

const ControllerRegistration* FindRegisteredController(const std::string& type) {
  Registry& r = TheRegistry();
  const std::lock_guard<std::mutex> lock(r.mutex);
  for (const auto& e : r.entries)
    if (e.type == type) return &e;
  return nullptr;
}

std::vector<std::string> RegisteredControllerTypes() {
  Registry& r = TheRegistry();
  const std::lock_guard<std::mutex> lock(r.mutex);
  std::vector<std::string> types;
  for (const auto& e : r.entries) types.push_back(e.type);
  return types;
}

std::string UnknownControllerMessage(const std::string& type) {
  std::string all;
  for (const std::string& t : RegisteredControllerTypes()) all += (all.empty() ? "" : ", ") + t;
  return "unknown controller type '" + type + "'; the registered types are " + all +
         " (a controller in a shared library is type: plugin with its library: and name:, docs/plugins.md; a "
         "library user's is registered with RegisterController, mambosim/control/registry.h, before the scenario "
         "is loaded)";
}

}  // namespace mambosim
