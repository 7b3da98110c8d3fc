// Validation: relations between keys (internal/validate.h), and the output names.
#include <mambosim/scenario/internal/validate.h>

#include <cmath>
#include <utility>

#include <fmt/format.h>

#include <mambosim/model/mixer.h>
#include <mambosim/scenario/internal/schema.h>

namespace mambosim {
namespace detail {

/// `controller.model: nominal`: the controller's mass and inertia from the nominal vehicle. Other
/// vehicle values must not differ from it (the model cannot represent them).
void ApplyNominalModel(ScenarioConfig& c, const yaml::Node& nominal_tree, const Provenance& prov) {
  VehicleConfig nominal;
  Reader r(nominal_tree, "vehicle", prov);
  VisitVehicle(r, nominal);
  r.Finish();
  const VehicleConfig& v = c.vehicle;
  std::vector<std::string> differ;
  auto check = [&](const char* key, bool same) {
    if (!same) differ.emplace_back(key);
  };
  check("arm_length", v.arm_length == nominal.arm_length);
  check("rotor_height", v.rotor_height == nominal.rotor_height);
  check("rotor_radius", v.rotor_radius == nominal.rotor_radius);
  check("air_density", v.air_density == nominal.air_density);
  check("thrust_coefficient", v.thrust_coefficient == nominal.thrust_coefficient);
  check("torque_coefficient", v.torque_coefficient == nominal.torque_coefficient);
  check("spin", v.spin == nominal.spin);
  check("command_to_speed_sq", v.command_to_speed_sq == nominal.command_to_speed_sq);
  check("command_min", v.command_min == nominal.command_min);
  check("command_max", v.command_max == nominal.command_max);
  check("motor_time_constant", v.motor_time_constant == nominal.motor_time_constant);
  check("gravity", v.gravity == nominal.gravity);
  if (!differ.empty()) {
    std::string list;
    for (const auto& d : differ) list += (list.empty() ? "vehicle." : ", vehicle.") + d;
    const std::string origin = prov.Origin("vehicle." + differ.front()).origin;
    throw ConfigError(origin, 0, "controller.model",
                      fmt::format("nominal covers the vehicle's mass and inertia only, but {} differ{} from the "
                                  "nominal vehicle; set controller.model.mass/inertia/thrust_scale instead",
                                  list, differ.size() == 1 ? "s" : ""));
  }
  c.controller.model.mass = nominal.mass;
  c.controller.model.inertia_diag = nominal.inertia_diag;
  c.controller.model.thrust_scale.reset();
}

void ValidateConfiguration(const ScenarioConfig& c, const Reader& reader, const yaml::Node& root) {
  // Names become output directories (runs/<scenario>-<controller>/).
  if (const std::string why = PathNameProblem(c.name); !why.empty())
    reader.Fail("name", root["name"], root["name"].IsDefined() ? why : "the file name's stem " + why);
  if (const std::string why = PathNameProblem(c.controller.name); !why.empty())
    reader.Fail("controller.name", root["controller"]["name"], why);
  if (c.vehicle.command_min >= c.vehicle.command_max)
    reader.FailRelation({"vehicle.command_max", "vehicle.command_min"}, root["vehicle"]["command_max"],
                        fmt::format("vehicle.command_max ({}) must exceed vehicle.command_min ({})", c.vehicle.command_max,
                                    c.vehicle.command_min));
  // Relations between sensor values: each value alone is in range, together they must make sense.
  if (const std::string why = RangeSensorProblem(c.sim.sensing.suite.sonar); !why.empty())
    reader.FailRelation({"estimator.sonar.min_range", "estimator.sonar.max_range"}, root["estimator"]["sonar"]["min_range"],
                        "estimator.sonar." + why);
  if (c.metrics.end < c.metrics.start)
    reader.FailRelation({"metrics.end", "metrics.start"}, root["metrics"]["end"],
                        fmt::format("metrics.end ({} s) must not be before metrics.start ({} s)", c.metrics.end,
                                    c.metrics.start));
  if (c.metrics.start > c.sim.duration)
    reader.FailRelation({"metrics.start", "duration"}, root["metrics"]["start"],
                        fmt::format("metrics.start ({} s) is after the end of the run (duration {} s)", c.metrics.start,
                                    c.sim.duration));
  // The engine steps whole control periods: a duration between two of them is ambiguous.
  const double periods = c.sim.duration / c.sim.ts;
  if (std::round(periods) > kMaxControlPeriods)
    reader.FailRelation({"duration", "control_period"}, root["duration"],
                        fmt::format("duration {} s is {:.6g} control periods of {} s; at most {:g} fit one run",
                                    c.sim.duration, periods, c.sim.ts, kMaxControlPeriods));
  if (std::abs(periods - std::round(periods)) > 1e-9 * std::max(1.0, periods) || std::round(periods) < 1.0)
    reader.FailRelation({"duration", "control_period"}, root["duration"],
                        fmt::format("duration must be a whole number (≥ 1) of control periods ({} s), got {} s = {} "
                                    "periods", c.sim.ts, c.sim.duration, periods));
  if (c.sim.sensing.estimator.type != EstimatorType::kTruth) {
    const TruthPathParams& so = c.sim.sensing.truth;
    if (so.delay_steps != 0 || so.position_noise > 0 || so.velocity_noise > 0 || so.attitude_noise > 0 ||
        so.rate_noise > 0)
      reader.FailRelation({"sensor", "estimator.type"}, root["sensor"],
                          "noise and delay of the sensor: section act on the true state only (estimator.type: "
                          "truth); with an estimator, configure its sensors under estimator:");
    // Sensors are sampled on the control grid: at most one reading per control period.
    const SensorSuiteParams& s = c.sim.sensing.suite;
    for (const auto& [name, sensor] : {std::pair<const char*, const InertialSensorParams*>{"gyro", &s.gyro},
                                       {"accelerometer", &s.accelerometer}}) {
      if (const std::string why = InertialSensorProblem(*sensor); !why.empty())
        reader.FailRelation({fmt::format("estimator.{}.vibration.frequency", name), fmt::format("estimator.{}.rate", name)},
                            root["estimator"][name]["vibration"]["frequency"], fmt::format("estimator.{}.{}", name, why));
    }
    for (const auto& [name, rate] : SensorRates(s)) {
      if (rate * c.sim.ts > 1.0 + 1e-9) {
        const yaml::Node& section = root["estimator"][name];
        reader.FailRelation({fmt::format("estimator.{}.rate", name), "control_period"},
                            section.IsDefined() ? section["rate"] : root["estimator"],
                            fmt::format("estimator.{}.rate {} Hz is above the control rate {} Hz (control_period {} s; "
                                        "sensors are read once per control period)",
                                        name, rate, 1.0 / c.sim.ts, c.sim.ts));
      }
    }
    if (const std::string why = EstimatorProblem(c.sim.sensing.estimator, s); !why.empty())
      reader.FailRelation({"estimator.mocap.enabled", "estimator.type"}, root["estimator"], why);
  }
  // Build the reference now so bad waypoint data is reported as a configuration error, and
  // check that the vehicle can fly it: F = m ‖g e3 − a‖ within its rotor thrust range.
  if (c.ground) {
    if (!c.sim.termination.ground_z)
      reader.FailRelation({"ground", "termination.ground_z"}, root["ground"],
                          "ground contact needs the plane: termination.ground_z is null");
  }
  if (c.initial_state.mode == InitialMode::kOnGround && !c.ground)
    reader.FailRelation({"initial_state.mode", "ground"}, root["initial_state"]["mode"],
                        "initial_state.mode: on_ground needs the `ground` section (contact)");
  if (c.takeoff && c.initial_state.mode != InitialMode::kOnGround)
    reader.FailRelation({"takeoff", "initial_state.mode"}, root["takeoff"],
                        "a take-off starts on the ground: set initial_state.mode: on_ground");
}

void ValidatePlant(const ScenarioConfig& c, const Reader& reader, const yaml::Node& root, const VehicleParams& vehicle,
                   const VehicleParams& model) {
  if (c.plant_mismatch.motor_time_constant != 1.0 && c.vehicle.motor_time_constant == 0.0)
    reader.FailRelation({"plant_mismatch.motor_time_constant", "vehicle.motor_time_constant"},
                        root["plant_mismatch"]["motor_time_constant"], "the vehicle has no motor lag (vehicle.motor_time_constant: 0, the static map): a factor cannot "
                "give the plant one; set vehicle.motor_time_constant instead");
  if (c.wind) {
    const WindParams& w = *c.wind;
    if (w.dryden)
      if (const std::string why = DrydenProblem(*w.dryden); !why.empty())
        reader.FailRelation({"wind.dryden"}, root["wind"]["dryden"], why);
    if (w.mean_I != Vector3d::Zero() && c.sim.effects.disturbance.wind_I != Vector3d::Zero())
      reader.FailRelation({"wind.mean", "disturbance.wind"}, root["wind"]["mean"],
                          "wind.mean and disturbance.wind are both set: give the constant wind once");
  }
  // Wind acts only through the air-relative velocity; a wind nothing feels is a mistake.
  const bool has_wind = c.wind || c.sim.effects.disturbance.wind_I != Vector3d::Zero();
  const bool wind_coupled = c.sim.effects.disturbance.drag_coefficient > 0.0 || (c.sim.effects.aerodynamics && c.sim.effects.aerodynamics->any());
  if (has_wind && !wind_coupled) {
    const char* key = c.wind ? "wind" : "disturbance.wind";
    reader.FailRelation({key, "disturbance.drag_coefficient", "aerodynamics"},
                        c.wind ? root["wind"] : root["disturbance"]["wind"], "nothing couples the wind to the vehicle: set disturbance.drag_coefficient > 0 (linear body drag) "
                "or switch on aerodynamics");
  }
  if (Eigen::FullPivLU<Matrix4d>(AllocationMatrix(vehicle)).rank() < 4)
    reader.FailRelation({"vehicle"}, root["vehicle"],
                        "rotor geometry and spin directions cannot produce independent thrust, roll, pitch and yaw "
                        "(singular allocation matrix)");
  if (Eigen::FullPivLU<Matrix4d>(AllocationMatrix(model)).rank() < 4)
    reader.FailRelation({"controller.model", "vehicle"}, root["controller"],
                        "the controller's vehicle model has a singular allocation matrix");
}

}  // namespace detail

std::string PathNameProblem(const std::string& name) {
  if (name.empty()) return "must not be empty (it names the output directory)";
  if (name.find('/') != std::string::npos) return fmt::format("'{}' must not contain '/' (it names one output directory)", name);
  if (name.find("..") != std::string::npos) return fmt::format("'{}' must not contain '..' (it names one output directory)", name);
  if (name == ".") return "'.' is the directory itself, not a name for one";
  if (name.size() > kMaxNameBytes)
    return fmt::format("is {} bytes long, at most {} (runs/<scenario>-<controller>/ and sweeps/<name>-shard-K-of-N/ "
                       "must fit a file name's 255 bytes)",
                       name.size(), kMaxNameBytes);
  for (const char ch : name) {
    const auto u = static_cast<unsigned char>(ch);
    if (u < 0x20 || u == 0x7f)
      return fmt::format("must not contain control characters (byte 0x{:02X}; it names an output directory)", u);
  }
  return "";
}

}  // namespace mambosim
