#pragma once
/// Scenario configuration: YAML → config structs with strict validation (docs/design.md §7). Read through
/// the YAML archive (mambosim/io/yaml.h). Every error names the file, the key path and the line.

#include <any>
#include <array>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <mambosim/control/pid.h>
#include <mambosim/control/registry.h>
#include <mambosim/control/tgelqr.h>
#include <mambosim/io/config_error.h>
#include <mambosim/io/timeseries.h>
#include <mambosim/metrics/metrics.h>
#include <mambosim/sim/engine.h>
#include <mambosim/trajectory/min_snap.h>
#include <mambosim/trajectory/reference.h>
#include <mambosim/trajectory/reference_types.h>

namespace mambosim {

/// The longest run (s): an hour, against a Mambo battery's ~8 minutes of flight. Every size a run
/// has (samples, timeseries.csv rows, the bench's in-memory log) follows from duration and
/// control_period, so they are bounded too.
inline constexpr double kMaxDuration = 3600.0;
/// The most control periods in one run (duration / control_period): 2·10⁶ is an hour at 200 Hz;
/// the cap keeps a finer control_period from making an hour unbounded in samples.
inline constexpr double kMaxControlPeriods = 1e7;

/// Why `name` cannot be an output directory's name ("" if it can). Scenario, controller and
/// sweep names become runs/<scenario>-<controller>/ and sweeps/<name>/, one path component each:
/// a name must not be empty, be ".", be longer than kMaxNameBytes, or contain '/', "..", or
/// control characters (bytes below 0x20, and 0x7F).
std::string PathNameProblem(const std::string& name);
/// The longest name: two of them and a dash (runs/<scenario>-<controller>/), or one and its shard
/// suffix (-shard-K-of-N), stay within the 255 bytes of a file name.
inline constexpr std::size_t kMaxNameBytes = 100;

/// Vehicle as configured (configs/vehicles/*.yaml); BuildVehicle derives b, k and D_i.
struct VehicleConfig {
  std::string name;
  double mass = 0.0;                        // kg
  Vector3d inertia_diag = Vector3d::Zero(); // kg·m²
  double arm_length = 0.0;                  // m, hub to rotor; rotors at ±45° (X layout)
  double rotor_height = 0.0;                // m, z_B of the rotor plane (negative: above)
  double rotor_radius = 0.0;                // m
  double air_density = 0.0;                 // kg/m³
  double thrust_coefficient = 0.0;          // Ct (dimensionless)
  double torque_coefficient = 0.0;          // Cq (dimensionless)
  std::array<double, 4> spin{};             // +1 clockwise seen from above
  double command_to_speed_sq = 0.0;         // (rad/s)² per command unit
  double command_min = 0.0, command_max = 0.0;
  double motor_time_constant = 0.0;         // s
  double gravity = 0.0;                     // m/s²
};

/// The controller's own model of the vehicle: each unset field is taken from the plant.
struct ModelOverride {
  std::optional<double> mass;                 // kg
  std::optional<Vector3d> inertia_diag;       // kg·m²
  std::optional<double> thrust_scale;         // multiplies the plant's b (and k)
  /// `model: nominal`: mass and inertia were taken from the nominal vehicle (the vehicle file as
  /// written, before the scenario's own keys beside `file:`, --set and sweep values); resolved.yaml
  /// holds them as numbers.
  bool nominal = false;
};

enum class InitialMode {
  kOnReference,  // the full flat state of the reference at t = 0
  kLevelHover,   // level at the reference's initial position, rotors at hover speed
  kOnGround,     // at rest on the ground below the reference's start, rotors idling (needs `ground`)
};

struct InitialStateConfig {
  InitialMode mode = InitialMode::kOnReference;
  Vector3d position_offset = Vector3d::Zero();  // m
  Vector3d velocity_offset = Vector3d::Zero();  // m/s
  Vector3d attitude_offset = Vector3d::Zero();  // rad (roll, pitch, yaw), applied on the right
  Vector3d rate_offset = Vector3d::Zero();      // rad/s
};

/// The controller section: a registered type (control/registry.h: pid, tgelqr, or a library
/// user's), the controller's own vehicle model, and the type's parameters as its registered
/// struct (PidParams for pid, TgElqrParams for tgelqr, ControllerParameters for a
/// ControllerFactory's numbers), edited in code as `Params<PidParams>().xy_p = 0.3`.
struct ControllerConfig {
  std::string type = "pid";
  std::string name;          // file stem or type name, for output directories
  ModelOverride model;
  std::optional<double> timeout;  // s of wall time one step may take (control/step_timeout.h); none: no bound
  std::any params = PidParams{};
  template <class P>
  P& Params() { return std::any_cast<P&>(params); }
  template <class P>
  const P& Params() const { return std::any_cast<const P&>(params); }
};

/// The `takeoff` section: a vertical take-off segment before the reference (needs a ground start).
struct TakeoffConfig {
  double duration = 3.0;  // s, from rest on the ground to the reference's start
};

struct OutputConfig {
  int decimation = 1;        // write every n-th control step to the time series
  TimeseriesFormat format = TimeseriesFormat::kCsv;  // timeseries.csv, or timeseries.npy
};

/// A scenario's configuration: data only, what its files and overrides say (resolved.yaml holds
/// all of it). Nothing built from it is stored in it: Scenario builds the plant, the controller's
/// design, the reference, the initial state and the engine's options (BuildSimOptions).
struct ScenarioConfig {
  std::string name;
  std::string source_file;   // where it was loaded from
  VehicleConfig vehicle;
  ControllerConfig controller;
  ReferenceParams reference;  // the `reference` section: its type's parameters (trajectory/reference_types.h)
  InitialStateConfig initial_state;
  PlantMismatch plant_mismatch;  // the flown plant relative to `vehicle` (what the controller believes)
  std::optional<WindParams> wind;      // the `wind` section (model/wind.h)
  std::optional<GroundParams> ground;  // the `ground` section (model/ground.h)
  std::optional<TakeoffConfig> takeoff;
  /// The engine's options as configured. sim.environment stays empty: it is `wind` and the ground
  /// built from `ground` (BuildSimOptions), and a Scenario refuses a configuration that sets it.
  SimOptions sim;
  MetricsWindow metrics;
  OutputConfig output;
};

/// How the scenario is loaded: --controller NAME (or a path) and --set KEY=VALUE overrides.
struct LoadOptions {
  std::string controller;                     // empty: the scenario's own
  std::vector<std::string> overrides;         // "dotted.key=value"
  /// Where --controller NAME (a name, not a path) is looked for, after the scenario's own project:
  /// DIR/configs/controllers/NAME.yaml for the scenario file's folder, its parent (a project's
  /// scenarios/ beside its configs/), then each of these in order. Nothing else is searched (not
  /// the current directory unless it is given: the CLI gives it, then the installed data).
  std::vector<std::string> search_dirs;
};

/// The configuration reference in Markdown (docs/configuration.md, "Every key"): every key of a
/// scenario file, with each reference type's and each registered controller type's, as the
/// schema declares them: kind, default, allowed values, unit and meaning.
std::string ConfigurationReference();

/// The fully resolved configuration as YAML; loading it reproduces the run bit for bit.
std::string ResolvedYaml(const ScenarioConfig& config);

/// Derived plant parameters from the vehicle config.
VehicleParams BuildVehicle(const VehicleConfig& c);

/// The plant that is flown: the vehicle with the scenario's plant_mismatch applied.
VehicleParams BuildPlant(const ScenarioConfig& c);

/// The controller's model: the vehicle (BuildVehicle, not the mismatched plant) with the override
/// applied.
VehicleParams BuildControllerModel(const VehicleParams& vehicle, const ModelOverride& o);


/// The reference a scenario flies, with what identifies it: the duration, control period and
/// gravity (the grid it is checked and sampled on), the reference section, and with a take-off
/// segment its duration and the ground start it rises from. Equal keys, equal references.
struct FlownReference {
  std::shared_ptr<const Reference> reference;
  std::string key;
};

/// The reference flown (the configured one, after the take-off segment if there is one) with its
/// key. std::invalid_argument on bad reference data.
FlownReference BuildFlownReference(const ScenarioConfig& c);

/// BuildFlownReference's reference alone.
std::shared_ptr<const Reference> BuildScenarioReference(const ScenarioConfig& c);

/// The engine's ground contact for the `ground` section (which must be present): the plane
/// termination.ground_z, the feet under the rotors at foot_height.
GroundPlane BuildGround(const ScenarioConfig& c);

/// The engine's options: `sim` with the wind field and the ground contact built from `wind` and
/// `ground`.
SimOptions BuildSimOptions(const ScenarioConfig& c);

/// Where a scenario starting on the ground rests: below the reference's start, feet on the ground
/// holding the plant's weight.
Vector3d GroundStartPosition(const ScenarioConfig& c, const VehicleParams& plant, const Reference& flight);

/// The controller's design for the config (its registered type's, once per scenario): the maker of
/// each run's controller. std::invalid_argument if it cannot be designed.
ControllerMaker DesignController(const ControllerConfig& c, const ControllerContext& context);

/// One controller for the config: DesignController's maker, called once.
std::unique_ptr<Controller> BuildController(const ControllerConfig& c, const ControllerContext& context);

/// The initial state for the scenario.
State BuildInitialState(const ScenarioConfig& c, const VehicleParams& plant, const Reference& ref);

/// A scenario ready to fly: its configuration and the objects built from it, each built once
/// (docs/design.md §7: file → configuration → built objects → engine → outputs). Nothing in it
/// changes after construction, so one Scenario may be flown by many runs at once (a sweep's
/// threads); the one stateful object, the controller with its integrators and filters, is made
/// fresh for each run (MakeController). Copies share the reference.
class Scenario {
 public:
  /// Validates and builds `config` (e.g. LoadScenarioConfig's, edited in code) exactly as
  /// LoadScenario validates and builds the same configuration given by files and --set: a
  /// configuration that LoadScenario would refuse is a ConfigError naming the key path (its file
  /// "configuration 'NAME' (built in code)", no line), nothing is built from it.
  explicit Scenario(const ScenarioConfig& config);

  const ScenarioConfig& config() const { return config_; }
  /// The engine's options (BuildSimOptions).
  const SimOptions& sim() const { return sim_; }
  /// The vehicle flown: `vehicle` with plant_mismatch applied (BuildPlant).
  const VehicleParams& plant() const { return plant_; }
  /// The controller's model of the vehicle (BuildControllerModel).
  const VehicleParams& model() const { return model_; }
  /// The reference flown, the take-off segment included, and its key.
  const Reference& reference() const { return *reference_.reference; }
  const std::string& reference_key() const { return reference_.key; }
  /// The state every run starts from (BuildInitialState).
  const State& initial_state() const { return initial_state_; }
  /// A new controller for one run, from the design made when the scenario was built (TG-ELQR's
  /// hover CARE is solved once per scenario).
  std::unique_ptr<Controller> MakeController() const;

 private:
  friend struct ScenarioBuilder;  // LoadScenario's, which validated `config` and built the parts
  Scenario(ScenarioConfig config, FlownReference reference, ControllerMaker controller);

  ScenarioConfig config_;
  SimOptions sim_;
  VehicleParams plant_, model_;
  FlownReference reference_;
  ControllerMaker controller_;
  State initial_state_;
};

/// Load, compose (vehicle/controller files relative to the scenario), override, validate and
/// build: the built objects are the ones validation built (a waypoint plan is solved once).
Scenario LoadScenario(const std::string& path, const LoadOptions& options = {});

/// LoadScenario's configuration alone, for code that edits it before building or only reads it.
ScenarioConfig LoadScenarioConfig(const std::string& path, const LoadOptions& options = {});

/// The most memory a ScenarioLoader holds in reference samples by default, its thrust-feasibility
/// samples and ReferenceSamples together: 64 MiB, e.g. 43 paper_lemniscate ReferenceSamples (25 s
/// at 200 Hz, 1.5 MB each) or 800 distinct references' feasibility samples (80 kB each).
inline constexpr std::size_t kReferenceSamplesBudget = std::size_t{64} << 20;

/// Loads many variants of one scenario, as a sweep does (docs/design.md §7): each distinct
/// composition (scenario file, --controller, search directories) is read and parsed once and
/// copied for each load (a yaml::Node copy: what the overrides leave is shared), then
/// overridden, read and validated like LoadScenario. Each distinct reference
/// (FlownReference::key) is built once, with its thrust-feasibility samples, and shared by every
/// load that flies it: only the per-mass comparison is redone. The result is
/// LoadScenario's, bit for bit, and so is an error (the copied tree keeps every value's file and
/// line). Copies share one cache; thread-safe. Files are read once: a loader is for one sweep, not
/// for files that change meanwhile. A reference whose samples the budget cannot take any more is
/// built and sampled per load, as LoadScenario does, and not kept: a reference (and its request
/// count) is kept only with its thrust-feasibility samples, so beyond the budget a loader holds a
/// few hundred bytes for each set of samples it holds (the reference object and its keys; a
/// waypoint plan ~400 a segment).
class ScenarioLoader {
 public:
  /// `budget_bytes`: the most reference samples (thrust-feasibility and ReferenceSamples) held.
  explicit ScenarioLoader(std::size_t budget_bytes = kReferenceSamplesBudget);
  Scenario Load(const std::string& path, const LoadOptions& options) const;
  /// The scenario's reference sampled at its control instants with its flat states
  /// (ReferenceSamples), for Simulate: built once per distinct reference and logged attitude mode,
  /// when a second run asks for it, and shared; null for the first run of a reference and once
  /// the budget cannot take them (those runs evaluate the reference as they fly).
  std::shared_ptr<const ReferenceSamples> ReferenceSamplesFor(const Scenario& scenario) const;

 private:
  struct Cache;
  std::shared_ptr<Cache> cache_;
};

}  // namespace mambosim
