#include <mambosim/control/plugin_loader.h>

#include <dlfcn.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <mutex>
#include <set>

#include <fmt/format.h>

#include <mambosim/control/command.h>

namespace mambosim {
namespace {

// The ABI's levels are the engine's, by number (control/command.h).
static_assert(static_cast<int>(CommandLevel::kMotors) == MAMBOSIM_COMMAND_MOTORS &&
                  static_cast<int>(CommandLevel::kRotorSpeeds) == MAMBOSIM_COMMAND_ROTOR_SPEEDS &&
                  static_cast<int>(CommandLevel::kWrench) == MAMBOSIM_COMMAND_WRENCH &&
                  static_cast<int>(CommandLevel::kThrustRates) == MAMBOSIM_COMMAND_THRUST_RATES &&
                  static_cast<int>(CommandLevel::kAttitude) == MAMBOSIM_COMMAND_ATTITUDE &&
                  static_cast<int>(CommandLevel::kVelocity) == MAMBOSIM_COMMAND_VELOCITY &&
                  static_cast<int>(CommandLevel::kPosition) == MAMBOSIM_COMMAND_POSITION,
              "<mambosim/plugin.h>'s command levels must number control/command.h's");

constexpr std::size_t kErrorSize = 1024;  // bytes of a plugin's error message buffer

// The process keeps every library it loaded: a handle per path, never closed (a run's instance
// may outlive the scenario that loaded it, and unloading code that set thread-local destructors
// is unsafe). dlopen itself is thread-safe; the map is guarded.
void* OpenLibrary(const std::string& library) {
  static std::mutex mutex;
  static std::map<std::string, void*> handles;
  const std::lock_guard<std::mutex> lock(mutex);
  if (const auto it = handles.find(library); it != handles.end()) return it->second;
  dlerror();
  void* handle = dlopen(library.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    const char* why = dlerror();
    throw PluginError(fmt::format("cannot load the plugin library: {}", why ? why : "dlopen failed"));
  }
  handles.emplace(library, handle);
  return handle;
}

std::string Message(const char* buffer, const char* fallback) {
  const std::size_t n = strnlen(buffer, kErrorSize);
  return n ? std::string(buffer, n) : std::string(fallback);
}

void Put(const Vector3d& v, double* a) {
  a[0] = v.x();
  a[1] = v.y();
  a[2] = v.z();
}

/// One run's instance of a plugin controller behind the Controller interface.
class PluginController final : public Controller {
 public:
  PluginController(std::shared_ptr<const PluginControllerType> type, const mambosim_controller* c, void* self,
                   const VehicleParams& model)
      : type_(std::move(type)), c_(c), self_(self), model_(model),
        level_(static_cast<CommandLevel>(c->command_level)) {}
  ~PluginController() override { c_->destroy(self_); }
  PluginController(const PluginController&) = delete;
  PluginController& operator=(const PluginController&) = delete;

  Wrench Step(double t, const State& x, const FlatOutput& ref) override {
    if (level_ != CommandLevel::kWrench)
      throw std::runtime_error(fmt::format("plugin controller '{}' commands at level {}, not a wrench", type_->name(),
                                           ToString(level_)));
    const mambosim_command out = Call(t, x, ref);
    Wrench w;
    w.thrust = out.u[0];
    w.tau_B = Vector3d(out.u[1], out.u[2], out.u[3]);
    return w;
  }
  CommandLevel level() const override { return level_; }
  Command StepCommand(double t, const State& x, const FlatReference& ref) override {
    const mambosim_command out = Call(t, x, ref.flat);
    return {level_, Vector4d(out.u[0], out.u[1], out.u[2], out.u[3])};
  }
  void Allocated(const Allocation& allocation) override {
    if (!c_->allocated) return;
    mambosim_allocation a{};
    for (int i = 0; i < 4; ++i) a.motor_cmd[i] = allocation.motor_cmd[i];
    a.saturated = allocation.saturated ? 1 : 0;
    c_->allocated(self_, &a);
  }
  bool reads_sensors() const override { return c_->input == MAMBOSIM_INPUT_SENSORS; }
  void ReadSensors(const SensorReadings& readings) override {
    ToPluginSensors(readings, in_.sensors);
    in_.has_sensors = 1;
  }
  const VehicleParams& model() const override { return model_; }
  void Reset() override { c_->reset(self_); }
  std::string Name() const override { return type_->name(); }

 private:
  // The plugin's step on this instant's estimate and reference.
  mambosim_command Call(double t, const State& x, const FlatOutput& ref) {
    in_.t = t;
    Put(x.p_I, in_.estimate.p_I);
    Put(x.v_I, in_.estimate.v_I);
    in_.estimate.q_IB[0] = x.q_IB.w();
    in_.estimate.q_IB[1] = x.q_IB.x();
    in_.estimate.q_IB[2] = x.q_IB.y();
    in_.estimate.q_IB[3] = x.q_IB.z();
    Put(x.w_B, in_.estimate.w_B);
    mambosim_reference& r = in_.reference;
    Put(ref.p_I, r.p_I);
    Put(ref.v_I, r.v_I);
    Put(ref.a_I, r.a_I);
    Put(ref.j_I, r.j_I);
    Put(ref.s_I, r.s_I);
    r.yaw = ref.yaw;
    r.yaw_rate = ref.yaw_rate;
    r.yaw_accel = ref.yaw_accel;
    mambosim_command out{};
    error_[0] = '\0';
    if (c_->step(self_, &in_, &out, error_, kErrorSize) != 0)
      throw std::runtime_error(fmt::format("plugin controller '{}' failed: {}", type_->name(),
                                           Message(error_, "step() returned an error without a message")));
    return out;
  }

  std::shared_ptr<const PluginControllerType> type_;
  const mambosim_controller* c_;
  void* self_;
  VehicleParams model_;
  CommandLevel level_;
  mambosim_step_input in_{};
  char error_[kErrorSize] = {};
};

}  // namespace

mambosim_vehicle ToPluginVehicle(const VehicleParams& v) {
  mambosim_vehicle out{};
  out.mass = v.mass;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out.inertia[3 * r + c] = v.inertia(r, c);
  for (int i = 0; i < 4; ++i) {
    Put(v.rotor_position_B[static_cast<std::size_t>(i)], out.rotor_position_B[i]);
    out.spin[i] = v.spin[static_cast<std::size_t>(i)];
  }
  out.thrust_coefficient = v.thrust_coefficient;
  out.torque_coefficient = v.torque_coefficient;
  out.command_to_speed_sq = v.command_to_speed_sq;
  out.command_min = v.command_min;
  out.command_max = v.command_max;
  out.motor_time_constant = v.motor_time_constant;
  out.gravity = v.gravity;
  return out;
}

mambosim_sensor_suite ToPluginSensorSuite(const SensorSuiteInfo& s) {
  mambosim_sensor_suite out{};
  out.gyro_rate = s.gyro_rate;
  out.accel_rate = s.accel_rate;
  out.sonar_rate = s.sonar_rate;
  out.flow_rate = s.flow_rate;
  out.baro_rate = s.baro_rate;
  out.mocap_rate = s.mocap_rate;
  Put(s.sonar_position_B, out.sonar_position_B);
  Put(s.flow_position_B, out.flow_position_B);
  out.ground_z = s.ground_z;
  return out;
}

void ToPluginSensors(const SensorReadings& r, mambosim_sensors& out) {
  Put(r.gyro_B, out.gyro_B);
  Put(r.accel_B, out.accel_B);
  out.sonar_range = r.sonar_range;
  out.flow_B[0] = r.flow_B.x();
  out.flow_B[1] = r.flow_B.y();
  out.baro_altitude = r.baro_altitude;
  Put(r.mocap_p_I, out.mocap_p_I);
  out.mocap_q_IB[0] = r.mocap_q_IB.w();
  out.mocap_q_IB[1] = r.mocap_q_IB.x();
  out.mocap_q_IB[2] = r.mocap_q_IB.y();
  out.mocap_q_IB[3] = r.mocap_q_IB.z();
  out.gyro_valid = r.gyro_valid;
  out.gyro_fresh = r.gyro_fresh;
  out.accel_valid = r.accel_valid;
  out.accel_fresh = r.accel_fresh;
  out.sonar_valid = r.sonar_valid;
  out.sonar_fresh = r.sonar_fresh;
  out.flow_valid = r.flow_valid;
  out.flow_fresh = r.flow_fresh;
  out.baro_valid = r.baro_valid;
  out.baro_fresh = r.baro_fresh;
  out.mocap_valid = r.mocap_valid;
  out.mocap_fresh = r.mocap_fresh;
}

std::shared_ptr<const PluginControllerType> PluginControllerType::Load(const std::string& library,
                                                                       const std::string& name) {
  void* handle = OpenLibrary(library);
  dlerror();
  void* symbol = dlsym(handle, MAMBOSIM_PLUGIN_SYMBOL);
  if (!symbol) {
    const char* why = dlerror();
    throw PluginError(fmt::format("not a mambosim plugin: no symbol {} ({})", MAMBOSIM_PLUGIN_SYMBOL,
                                  why ? why : "dlsym found nothing"));
  }
  using Entry = const mambosim_plugin_table* (*)(std::uint32_t);
  const mambosim_plugin_table* table = reinterpret_cast<Entry>(symbol)(MAMBOSIM_PLUGIN_ABI_VERSION);
  if (!table) throw PluginError(fmt::format("{}() returned no table", MAMBOSIM_PLUGIN_SYMBOL));
  if (table->abi_version != MAMBOSIM_PLUGIN_ABI_VERSION)
    throw PluginError(fmt::format("built for plugin ABI version {}, this mambosim loads version {} (rebuild it "
                                  "against this mambosim's <mambosim/plugin.h>)",
                                  table->abi_version, MAMBOSIM_PLUGIN_ABI_VERSION));
  std::string names;
  const mambosim_controller* found = nullptr;
  for (std::uint32_t i = 0; i < table->controller_count && table->controllers; ++i) {
    const mambosim_controller& c = table->controllers[i];
    const std::string n = c.name ? c.name : "";
    names += (names.empty() ? "" : ", ") + n;
    if (n == name) found = &c;
  }
  if (!found)
    throw PluginError(fmt::format("no controller '{}' in the library (it has: {})", name,
                                  names.empty() ? "none" : names));
  const mambosim_controller& c = *found;
  if (c.command_level > MAMBOSIM_COMMAND_POSITION)
    throw PluginError(fmt::format("controller '{}' declares command level {}, not one of 0 (motors) … 6 (position) "
                                  "of this mambosim's <mambosim/plugin.h>", name, c.command_level));
  if (c.input != MAMBOSIM_INPUT_ESTIMATE && c.input != MAMBOSIM_INPUT_SENSORS)
    throw PluginError(fmt::format("controller '{}' reads input {}, not one of {} (the estimate) or {} (the raw "
                                  "sensors) of this mambosim's <mambosim/plugin.h>", name, c.input,
                                  static_cast<unsigned>(MAMBOSIM_INPUT_ESTIMATE),
                                  static_cast<unsigned>(MAMBOSIM_INPUT_SENSORS)));
  const std::pair<const char*, bool> functions[] = {
      {"create", c.create != nullptr}, {"reset", c.reset != nullptr}, {"step", c.step != nullptr},
      {"destroy", c.destroy != nullptr}};
  for (const auto& [what, present] : functions)
    if (!present) throw PluginError(fmt::format("controller '{}' has no {}() function", name, what));
  if (c.param_count > 0 && !c.params)
    throw PluginError(fmt::format("controller '{}' declares {} parameters and no array of them", name, c.param_count));
  std::vector<PluginParameter> parameters;
  for (std::uint32_t i = 0; i < c.param_count; ++i) {
    const mambosim_param& p = c.params[i];
    parameters.push_back({p.name ? p.name : "", p.default_value, p.min, p.max});
  }
  if (const std::string why = ParameterDeclarationProblem(parameters); !why.empty())
    throw PluginError(fmt::format("controller '{}': {}", name, why));
  return std::make_shared<const PluginControllerType>(library, name, found, std::move(parameters));
}

std::unique_ptr<Controller> PluginControllerType::Make(const std::vector<double>& params, const VehicleParams& model,
                                                       double control_period, const SensorSuiteInfo* sensors) const {
  if (params.size() != parameters_.size())
    throw PluginError(fmt::format("controller '{}': {} parameter values for {} parameters", name_, params.size(),
                                  parameters_.size()));
  const mambosim_vehicle vehicle = ToPluginVehicle(model);
  mambosim_create_args args{};
  args.model = &vehicle;
  args.control_period = control_period;
  args.params = params.data();
  std::vector<const char*> names;
  for (const PluginParameter& p : parameters_) names.push_back(p.name.c_str());
  args.param_names = names.data();
  args.param_count = static_cast<std::uint32_t>(params.size());
  mambosim_sensor_suite suite{};
  if (reads_sensors()) {
    if (!sensors)
      throw PluginError(fmt::format("controller '{}' reads the raw sensors, and no sensor suite was given", name_));
    suite = ToPluginSensorSuite(*sensors);
    args.sensors = &suite;
  }
  char error[kErrorSize] = {};
  void* self = c_->create(&args, error, kErrorSize);
  if (!self)
    throw PluginError(fmt::format("controller '{}': create() made no instance: {}", name_,
                                  Message(error, "no message")));
  // The instance keeps a copy of the type (its names, for messages); the library stays loaded.
  return std::make_unique<PluginController>(std::make_shared<const PluginControllerType>(*this), c_, self, model);
}

namespace {

void VisitPlugin(Archive& a, PluginControllerParams& p) {
  a.Path("library", p.library, true, {"", "the plugin's shared library, relative to the file naming it"});
  // `name` is the controller section's common key too (the run directory's name): the common part
  // reads and writes it; here it is required and names the controller in the library.
  if (a.reading()) {
    a.String("name", p.name, true, {"", "the controller in the library"});
    try {
      p.type = PluginControllerType::Load(p.library, p.name);
    } catch (const PluginError& e) {
      a.Check(false, "library", fmt::format("{} ({}, controller '{}')", e.what(), p.library, p.name));
      return;
    }
  } else if (!p.type && !p.library.empty()) {
    // A configuration built in code: its declared parameters, if the library loads.
    try {
      p.type = PluginControllerType::Load(p.library, p.name);
    } catch (const PluginError&) {
    }
  }
  if (!p.type) return;
  const std::vector<PluginParameter>& declared = p.type->parameters();
  if (p.values.size() != declared.size()) {
    p.values.clear();
    for (const PluginParameter& d : declared) p.values.push_back(d.default_value);
  }
  a.Section("params", [&](Archive& s) {
    for (std::size_t i = 0; i < declared.size(); ++i)
      s.Number(declared[i].name.c_str(), p.values[i], Range(declared[i].min, declared[i].max), false);
  }, false);
}

}  // namespace

ControllerRegistration PluginControllerRegistration() {
  ControllerRegistration r;
  r.type = "plugin";
  r.doc = "a controller from a shared library (<mambosim/plugin.h>, docs/plugins.md)";
  r.defaults = PluginControllerParams{};
  r.visit = [](Archive& a, std::any& p) { VisitPlugin(a, std::any_cast<PluginControllerParams&>(p)); };
  r.design = [](const std::any& any, const ControllerContext& context) -> ControllerMaker {
    const auto& p = std::any_cast<const PluginControllerParams&>(any);
    try {
      const std::shared_ptr<const PluginControllerType> type = p.type ? p.type : PluginControllerType::Load(p.library, p.name);
      std::vector<double> values = p.values;
      if (values.size() != type->parameters().size()) {  // a configuration built in code without them
        values.clear();
        for (const PluginParameter& d : type->parameters()) values.push_back(d.default_value);
      }
      if (type->reads_sensors() && !context.sensors)
        throw SensorsUnavailable(fmt::format(
            "plugin controller '{}' reads the raw sensor readings (input MAMBOSIM_INPUT_SENSORS: a flight code with its "
            "own estimator), and this scenario has no onboard sensors: estimator.type is truth (give it an onboard "
            "estimator, e.g. estimator: configs/estimators/simulink.yaml)", p.name));
      const SensorSuiteInfo* sensors = context.sensors ? &*context.sensors : nullptr;
      // create() refusing is a configuration error.
      type->Make(values, context.model, context.control_period, sensors);
      return [type, values, context] {
        return type->Make(values, context.model, context.control_period, context.sensors ? &*context.sensors : nullptr);
      };
    } catch (const PluginError& e) {
      throw std::invalid_argument(e.what());
    }
  };
  return r;
}

}  // namespace mambosim
