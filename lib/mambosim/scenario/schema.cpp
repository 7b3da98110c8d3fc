// The scenario schema (docs/design.md §7): one visitor per struct serves reading, writing and
// documenting; the archives are in internal/archives.h.
#include <mambosim/scenario/internal/schema.h>

#include <cmath>
#include <optional>
#include <type_traits>

#include <fmt/format.h>

namespace mambosim {
namespace detail {
namespace {

template <class A>
void VisitVehicle(A& a, VehicleConfig& c) {
  a.Str("name", c.name, false, {"", "the vehicle's name"});
  a.Num("mass", c.mass, kPositive, true, {"kg", "mass m"});
  a.Vec3("inertia", c.inertia_diag, kPositive, true, {"kg·m²", "diagonal of the inertia J (about x_B, y_B, z_B)"});
  a.Num("arm_length", c.arm_length, kPositive, true, {"m", "hub to rotor; rotors at ±45° (X layout)"});
  a.Num("rotor_height", c.rotor_height, kAny, true, {"m", "z_B of the rotor plane (negative: above the CoM)"});
  a.Num("rotor_radius", c.rotor_radius, kPositive, true, {"m", "rotor radius r"});
  a.Num("air_density", c.air_density, kPositive, true, {"kg/m³", "air density ρ"});
  a.Num("thrust_coefficient", c.thrust_coefficient, kPositive, true, {"", "Ct: b = Ct ρ A r² (A = π r²)"});
  a.Num("torque_coefficient", c.torque_coefficient, kPositive, true, {"", "Cq: k = Cq ρ A r³"});
  a.Array4("spin", c.spin, Range(-1, 1), true, {"", "each rotor's spin, +1 clockwise seen from above, −1 counter-clockwise"});
  if constexpr (A::kReading) {
    for (int i = 0; i < 4; ++i)
      if (c.spin[i] != 1.0 && c.spin[i] != -1.0)
        a.Fail(fmt::format("vehicle.spin[{}]", i), a.Node("spin"), "expected +1 (clockwise from above) or -1");
  }
  a.Num("command_to_speed_sq", c.command_to_speed_sq, kPositive, true,
        {"(rad/s)²", "rotor speed squared per motor command unit (ω² = c·cmd)"});
  a.Num("command_min", c.command_min, kNonNegative, true, {"", "least motor command"});
  a.Num("command_max", c.command_max, kPositive, true, {"", "greatest motor command (above command_min)"});
  a.Num("motor_time_constant", c.motor_time_constant, Range(0.0, 1.0), true,
        {"s", "first-order motor lag τ_m; 0 = Simulink's static map (rotor speeds leave the ODE state)"});
  a.Num("gravity", c.gravity, kPositive, true, {"m/s²", "gravity g"});
}

const std::vector<std::pair<const char*, TimeseriesFormat>> kTimeseriesFormats = TimeseriesFormatNames();
const std::vector<std::pair<const char*, AttitudeMode>> kAttitudeModes = {{"heading", AttitudeMode::kHeading}, {"minimum_tilt", AttitudeMode::kMinimumTilt}};

template <class A>
void VisitModelOverride(A& a, ModelOverride& m) {
  a.OptNum("mass", m.mass, kPositive, {"kg", "the controller's mass; ~ = the plant's"});
  a.OptVec3("inertia", m.inertia_diag, kPositive, {"kg·m²", "the controller's inertia diagonal; ~ = the plant's"});
  a.OptNum("thrust_scale", m.thrust_scale, kPositive, {"", "multiplies the plant's b and k in the controller's model"});
}

template <class A>
void VisitController(A& a, ControllerConfig& c) {
  if constexpr (A::kReading) {
    a.RegisteredType("type", c.type);
    c.params = FindRegisteredController(c.type)->defaults;
  } else {
    a.Name("type", c.type);
  }
  a.Str("name", c.name, false, {"", "names the output directory runs/<scenario>-<name>/; default: the file stem or the type"});
  const Doc model_doc{"", "the controller's own model of the vehicle (default: the plant's), or `nominal`"};
  if constexpr (A::kReading) {
    const yaml::Node& m = a.Node("model");
    if (m.IsDefined() && m.IsScalar() && !m.IsNull()) {
      if (m.Scalar() != "nominal")
        a.Fail("controller.model", m, fmt::format("expected a mapping (mass, inertia, thrust_scale) or nominal, got '{}'",
                                                  m.Scalar()));
      a.MarkKnown("model");
      c.model.nominal = true;
    } else {
      a.Section("model", c.model, [](auto& s, ModelOverride& mo) { VisitModelOverride(s, mo); }, false, model_doc);
    }
  } else {
    a.Section("model", c.model, [](auto& s, ModelOverride& mo) { VisitModelOverride(s, mo); }, false, model_doc);
  }
  a.OptNum("timeout", c.timeout, kPositive,
           {"s", "a control step taking longer (wall time) ends the run controller_failed; ~ = no bound", kOmitDefault});
  // The type's own keys, declared once with its registration (control/registry.h).
  const ControllerRegistration* r = FindRegisteredController(c.type);
  if (!r) throw std::invalid_argument("controller type '" + c.type + "' is not registered");
  r->visit(a, c.params);
}

template <class A>
void VisitInitialState(A& a, InitialStateConfig& c) {
  a.Enum("mode", c.mode,
         std::vector<std::pair<const char*, InitialMode>>{{"on_reference", InitialMode::kOnReference},
                                                          {"level_hover", InitialMode::kLevelHover},
                                                          {"on_ground", InitialMode::kOnGround}},
         false,
         {"", "on_reference: the reference's full flat state; level_hover: level at its start, rotors at hover "
              "speed; on_ground: at rest on the feet below it (needs ground)"});
  a.Vec3("position_offset", c.position_offset, kAny, false, {"m", "added to the position"});
  a.Vec3("velocity_offset", c.velocity_offset, kAny, false, {"m/s", "added to the velocity"});
  a.Vec3Deg("attitude_offset_deg", c.attitude_offset, kAny, false,
            {"deg", "roll, pitch, yaw, applied on the right (body frame)"});
  a.Vec3("rate_offset", c.rate_offset, kAny, false, {"rad/s", "added to the body rates"});
}

const std::vector<std::pair<const char*, CvodeMethod>> kMethods = {{"adams", CvodeMethod::kAdams}, {"bdf", CvodeMethod::kBdf}};
const std::vector<std::pair<const char*, CvodeRestart>> kRestarts = {{"reinit", CvodeRestart::kReinit}, {"continue", CvodeRestart::kContinue}};
template <class A>
void VisitIntegrator(A& a, CvodeOptions& c) {
  a.Enum("method", c.method, kMethods, false, {"", "adams (fixed-point iteration) or bdf (Newton, dense direct solver)"});
  a.Enum("restart", c.restart, kRestarts, false,
         {"", "continue: CVODE's history kept across the control instants (stop time); reinit: restarted each period"});
  a.Num("rtol", c.rtol, Range(1e-14, 1e-1), false, {"", "relative tolerance"});
  a.Num("atol", c.atol, Bounds{0.0, 1.0, true, false}, false, {"", "absolute tolerance (state units)"});
  a.Num("max_step", c.max_step, kNonNegative, false, {"s", "largest step; 0 = none"});
  a.Long("max_steps", c.max_steps, 1, 100000000, false, {"", "steps per control period before the run fails"});
  a.Int("max_order", c.max_order, 0, 12, false, {"", "0 = CVODE's default (Adams 12, BDF 5)"});
  a.Bool("initial_step_hint", c.initial_step_hint, false, {"", "reinit: start each period with the last step size"});
  a.Bool("fast_vector_ops", c.fast_vector_ops, false, {"", "the optimised N_Vector kernels; false = SUNDIALS' own"});
}

/// A section that may be absent: absent (or null) on reading leaves `v` empty, and the writer
/// writes it only when `v` holds a value.
template <class A, class T, class F>
void OptionalSection(A& a, const char* key, std::optional<T>& v, F&& visit, const Doc& doc) {
  if constexpr (A::kReading) {
    if (a.Has(key)) v.emplace();
  }
  if (A::kReading || v) {
    T none{};
    a.Section(key, v ? *v : none, visit, false, doc);
  }
}

template <class A>
void VisitScenario(A& a, ScenarioConfig& c) {
  a.Str("name", c.name, false, {"", "names the output directory runs/<name>-<controller>/; default: the file stem"});
  a.Num("duration", c.sim.duration, Bounds{0.0, kMaxDuration, true, false}, true,
        {"s", "a whole number of control periods, at most 3600 s and 10⁷ periods"});
  a.Num("control_period", c.sim.ts, Range(1e-5, 1.0), false, {"s", "the controller's period Ts"});
  a.Section("vehicle", c.vehicle, [](auto& s, VehicleConfig& v) { VisitVehicle(s, v); }, true,
            {"", "the vehicle (a file name, a mapping, or a mapping with file: and keys that replace the file's)"});
  a.Section("controller", c.controller, [](auto& s, ControllerConfig& v) { VisitController(s, v); }, true,
            {"", "the controller: a registered type and its keys (file, mapping or file: as for vehicle)"});
  // `type` and the keys of the type it names, declared with the registered types
  // (trajectory/reference_types.h).
  a.Section("reference", c.reference, [](Archive& s, ReferenceParams& v) { VisitReferenceParams(s, v); }, true,
            {"", "the reference trajectory"});
  a.Enum("reference_attitude", c.sim.reference_attitude, kAttitudeModes, false,
         {"", "the reference attitude the metrics and the initial state use"});
  a.Section("initial_state", c.initial_state, [](auto& s, InitialStateConfig& v) { VisitInitialState(s, v); }, false,
            {"", "where the run starts"});
  a.Section("integrator", c.sim.integration.cvode, [](auto& s, CvodeOptions& v) { VisitIntegrator(s, v); }, false,
            {"", "CVODE's options"});
  a.Num("quaternion_tolerance", c.sim.integration.quaternion_tolerance, kPositive, false,
        {"", "renormalise (and restart CVODE) when |1 − |q|| exceeds it"});
  a.Section("termination", [&](Archive& s) { VisitTerminationBounds(s, c.sim.termination); }, false,
            {"", "a run ends diverged or crashed beyond these"});
  a.Section("sensor", [&](Archive& s) { VisitTruthPathParams(s, c.sim.sensing.truth); }, false,
            {"", "what the controller sees with estimator.type: truth"});
  a.Section("estimator", [&](Archive& s) { VisitEstimator(s, c.sim.sensing.estimator, c.sim.sensing.suite); }, false,
            {"", "onboard sensors and estimator in the loop (docs/design.md §11.1–11.2; a file name or a mapping)",
             kOmitDefault});
  a.Section("disturbance", [&](Archive& s) { VisitDisturbanceOptions(s, c.sim.effects.disturbance); }, false,
            {"", "constant external loads"});
  // Hardware-like effects (docs/design.md §11), omitted while off: the resolved configuration of a
  // nominal scenario is what it was before they existed.
  a.Section("plant_mismatch", [&](Archive& s) { VisitPlantMismatch(s, c.plant_mismatch); }, false,
            {"", "the flown plant as factors on the vehicle, which is what the controller believes", kOmitDefault});
  a.Section("actuator", [&](Archive& s) { VisitActuatorOptions(s, c.sim.effects.actuator); }, false,
            {"", "the actuators", kOmitDefault});
  a.OptionalSection("wind", c.wind, VisitWindParams, {"", "a wind model (docs/design.md §11.3); absent = none"});
  a.OptionalSection("ground", c.ground, VisitGroundParams,
                    {"", "contact with the plane termination.ground_z (docs/design.md §11.5); absent = none"});
  OptionalSection(a, "takeoff", c.takeoff, [](auto& s, TakeoffConfig& t) {
    s.Num("duration", t.duration, kPositive, true, {"s", "from rest on the ground to the reference's start"});
  }, {"", "a vertical take-off segment before the reference (needs initial_state.mode: on_ground); absent = none"});
  a.OptionalSection("aerodynamics", c.sim.effects.aerodynamics, VisitAeroParams,
                    {"", "rotor drag, flapping and body drag (docs/design.md §11.4); absent = none"});
  a.Section("metrics", c.metrics, [](auto& s, MetricsWindow& w) {
    s.Num("start", w.start, kNonNegative, false, {"s", "the evaluation window's start"});
    s.NumberOrInfinity("end", w.end, kNonNegative, {"s", "its end; ~ = the end of the run"});
  }, false, {"", "the window the metrics are computed over"});
  a.Section("output", c.output, [](auto& s, OutputConfig& o) {
    s.Int("decimation", o.decimation, 1, 1000000, false, {"", "write every n-th control step to the time series"});
    s.Enum("format", o.format, kTimeseriesFormats, false, {"", "the time series' file format (docs/outputs.md)", kOmitDefault});
  }, false, {"", "the time series written"});
}

}  // namespace

void VisitScenario(Reader& a, ScenarioConfig& c) { VisitScenario<Reader>(a, c); }
void VisitScenario(Writer& a, ScenarioConfig& c) { VisitScenario<Writer>(a, c); }
void VisitScenario(Documenter& a, ScenarioConfig& c) { VisitScenario<Documenter>(a, c); }
void VisitVehicle(Reader& a, VehicleConfig& c) { VisitVehicle<Reader>(a, c); }
void VisitController(Documenter& a, ControllerConfig& c) { VisitController<Documenter>(a, c); }

const Writer::Defaults& ScenarioDefaults() {
  static const Writer::Defaults defaults = [] {
    Writer::Defaults d;
    std::string ignored;
    ScenarioConfig c;
    Writer record(ignored, nullptr, &d);
    VisitScenario(record, c);
    // With estimator.type: truth only the type is written; the estimator's other keys are
    // recorded from the same defaults with an estimator on (the type recorded first is kept).
    c.sim.sensing.estimator.type = EstimatorType::kSimulink;
    Writer record_estimator(ignored, nullptr, &d);
    VisitScenario(record_estimator, c);
    return d;
  }();
  return defaults;
}

}  // namespace detail

std::string ResolvedYaml(const ScenarioConfig& config) {
  ScenarioConfig c = config;
  std::string out = "# mambosim resolved configuration: `mambosim run` on this file reproduces the run.\n";
  detail::Writer w(out, &detail::ScenarioDefaults());
  detail::VisitScenario(w, c);
  return out;
}

}  // namespace mambosim
