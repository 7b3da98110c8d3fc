// Loading: compose, override, read, validate and build (LoadScenario, ScenarioLoader, a
// Scenario from a configuration made in code).
#include <mambosim/scenario/config.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string_view>
#include <utility>

#include <fmt/format.h>

#include <mambosim/io/text_file.h>
#include <mambosim/scenario/internal/compose.h>
#include <mambosim/scenario/internal/schema.h>
#include <mambosim/scenario/internal/validate.h>
#include <mambosim/trajectory/takeoff.h>

namespace mambosim {

/// Makes a Scenario of the parts ResolveScenario validated and built.
struct ScenarioBuilder {
  static Scenario Make(ScenarioConfig config, FlownReference reference, ControllerMaker controller) {
    return Scenario(std::move(config), std::move(reference), std::move(controller));
  }
};

namespace {
using namespace detail;

/// What identifies the configured reference (without a take-off segment) and the grid it is
/// checked and sampled on: the duration, control period and gravity, and the reference section.
std::string FlightKey(const ScenarioConfig& c) {
  std::string key = fmt::format("{} {} {}\n", c.sim.duration, c.sim.ts, BuildPlant(c).gravity);
  ReferenceParams rc = c.reference;
  Writer w(key);
  VisitReferenceParams(w, rc);
  return key;
}

/// What a take-off segment adds to FlightKey: its duration and the ground start it rises from
/// (which depends on the plant's weight and the ground).
std::string TakeoffKey(const ScenarioConfig& c, const Vector3d& start_I) {
  return fmt::format("takeoff {} from {} {} {}\n", c.takeoff->duration, start_I.x(), start_I.y(), start_I.z());
}

/// BuildFlownReference with each part (the configured reference under its FlightKey, then the
/// take-off rising to it under the flown key) obtained through share(key, make): make() builds it,
/// and a cache may return what it built before under the same key.
template <typename Share>
FlownReference AssembleFlownReference(const ScenarioConfig& c, const Share& share) {
  std::string key = FlightKey(c);
  std::shared_ptr<const Reference> flight =
      share(key, [&c] { return std::shared_ptr<const Reference>(MakeReference(c.reference)); });
  if (!c.takeoff) return {std::move(flight), std::move(key)};
  const Vector3d start = GroundStartPosition(c, BuildPlant(c), *flight);
  key += TakeoffKey(c, start);
  std::shared_ptr<const Reference> takeoff = share(key, [&] {
    return std::shared_ptr<const Reference>(std::make_shared<const TakeoffReference>(flight, start, c.takeoff->duration));
  });
  return {std::move(takeoff), std::move(key)};
}

std::shared_ptr<const ThrustSamples> SampleNow(const ScenarioConfig& c, const Reference& ref, const VehicleParams& plant) {
  return std::make_shared<const ThrustSamples>(SampleSpecificThrust(ref, c.sim.duration, plant.gravity, c.sim.ts));
}

/// The bytes of a reference's thrust-feasibility samples: SampleNow's, t and ‖g e3 − a‖ at
/// floor(duration / ts) + 2 instants (SampleSpecificThrust), known before sampling.
std::size_t ThrustSampleBytes(const ScenarioConfig& c) {
  const auto instants = static_cast<std::size_t>(std::floor(c.sim.duration / c.sim.ts)) + 2;
  return 2 * instants * sizeof(double);
}

/// Where a load's reference and its thrust-feasibility samples come from: built now
/// (LoadScenario), or shared through a sweep's cache (ScenarioLoader).
struct ReferenceSource {
  std::function<FlownReference(const ScenarioConfig&)> build;
  std::function<std::shared_ptr<const ThrustSamples>(const ScenarioConfig&, const FlownReference&, const VehicleParams& plant)>
      thrust;
};

ReferenceSource BuildAfresh() {
  return {BuildFlownReference, [](const ScenarioConfig& c, const FlownReference& f, const VehicleParams& plant) {
            return SampleNow(c, *f.reference, plant);
          }};
}


/// Overrides, reading, validation: everything after composition.
Scenario ResolveScenario(const std::string& path, yaml::Node tree, Provenance prov, const yaml::Node& nominal_vehicle,
                         const LoadOptions& options, const ReferenceSource& source,
                         std::optional<std::string> source_file = std::nullopt) {
  yaml::Node nominal = nominal_vehicle;
  ApplyOverrides(tree, prov, nominal, path, options.overrides);
  const yaml::Node& root = tree;

  ScenarioConfig c;
  c.source_file = source_file ? *source_file : path;
  Reader reader(root, "", prov);
  VisitScenario(reader, c);
  reader.Finish();
  if (c.name.empty()) c.name = fs::path(path).stem().string();
  if (c.controller.model.nominal) ApplyNominalModel(c, nominal, prov);
  if (c.controller.name.empty()) {
    const auto it = prov.files.find("controller");
    c.controller.name = it != prov.files.end() ? fs::path(it->second).stem().string() : c.controller.type;
  }
  ValidateConfiguration(c, reader, root);
  FlownReference flown;
  try {
    flown = source.build(c);
  } catch (const std::invalid_argument& e) {
    reader.FailRelation({"reference"}, root["reference"], e.what());
  }
  const VehicleParams vehicle = BuildVehicle(c.vehicle);
  const VehicleParams plant = BuildPlant(c);
  const VehicleParams model = BuildControllerModel(vehicle, c.controller.model);
  ValidatePlant(c, reader, root, vehicle, model);
  // Design the controller now, as the run will: a design that fails (an LQR whose CARE has no
  // stabilising solution for these weights and this model) is a configuration error, reported by
  // `validate` and as config_error in sweeps. One hover CARE solve, microseconds.
  ControllerMaker controller;
  try {
    controller = DesignController(c.controller, ControllerContext{model, c.sim.ts, OnboardSensors(c.sim)});
  } catch (const SensorsUnavailable& e) {
    reader.FailRelation({"controller", "estimator.type"}, root["controller"], e.what());
  } catch (const std::invalid_argument& e) {
    // Blame the one override that can have caused it, if there is one; else the section.
    std::vector<std::string> suspects;
    for (const auto& [key, spec] : prov.overrides)
      if (key == "controller" || key == "vehicle" || key.rfind("controller.", 0) == 0 || key.rfind("vehicle.", 0) == 0)
        suspects.push_back(key);
    // A plugin's or a library user's own words: bytes that are not UTF-8 and control characters
    // shown as \xNN, as run messages are, before they reach a terminal or a Python str.
    std::string what = Printable(e.what());
    if (what.rfind("tgelqr: ", 0) == 0) what = what.substr(8);
    if (suspects.size() == 1)
      throw ConfigError(prov.overrides.at(suspects.front()), 0, suspects.front(),
                        fmt::format("the controller cannot be designed with this override: {}", what));
    // A plugin's create() said why in its own words; a built-in design depends on these keys.
    const std::string depends = c.controller.type == "plugin" ? std::string()
                                                              : " (it depends on controller.lqr, controller.integral, "
                                                                "controller.model and the vehicle's mass, inertia and "
                                                                "gravity)";
    reader.Fail("controller", root["controller"],
                fmt::format("the controller cannot be designed from this configuration: {}{}{}", what, depends,
                            prov.OverridesBelow("controller") + prov.OverridesBelow("vehicle")));
  }
  const double thrust_per_cmd = 4.0 * plant.thrust_coefficient * plant.command_to_speed_sq;
  const ThrustCheck check = CheckThrustLimits(*source.thrust(c, flown, plant), *flown.reference, plant.mass,
                                              thrust_per_cmd * plant.command_min, thrust_per_cmd * plant.command_max);
  if (!check.ok)
    reader.FailRelation({"reference", "vehicle", "plant_mismatch"}, root["reference"],
                        "the vehicle cannot fly this reference: " + check.message);
  return ScenarioBuilder::Make(std::move(c), std::move(flown), std::move(controller));
}

}  // namespace

Scenario LoadScenario(const std::string& path, const LoadOptions& options) {
  ComposedScenario composed = ComposeScenario(path, options);
  return ResolveScenario(path, composed.root, std::move(composed.prov), composed.nominal_vehicle, options, BuildAfresh());
}

ScenarioConfig LoadScenarioConfig(const std::string& path, const LoadOptions& options) {
  return LoadScenario(path, options).config();
}

struct ScenarioLoader::Cache {
  explicit Cache(std::size_t budget_bytes) : budget(budget_bytes) {}
  const std::size_t budget;  // the most `bytes` may reach
  std::mutex mutex;
  std::map<std::string, ComposedScenario> composed;  // by path, --controller, search dirs
  // By FlightKey (the configured references) and FlownReference::key (the take-offs rising to
  // them, which share the flight): each built once, and kept only while the budget can take its
  // thrust samples too. The references are not counted in `bytes` (a few hundred bytes each; a
  // waypoint plan ~400 a segment), so tying them to their samples is what bounds their number.
  std::map<std::string, std::shared_ptr<const Reference>> references;
  std::map<std::string, std::shared_ptr<const ThrustSamples>> thrust;  // by FlownReference::key
  // ReferenceSamplesFor: by FlownReference::key and the logged attitude mode, and how often each
  // was asked for.
  std::map<std::string, std::shared_ptr<const ReferenceSamples>> flight_samples;
  std::map<std::string, int> flight_requests;
  std::size_t bytes = 0;  // thrust and flight samples held

  // The cached reference under `key`, or make() built, and cached if the budget can still take
  // `sample_bytes`, the thrust samples of the load that asks for it.
  template <typename Make>
  std::shared_ptr<const Reference> SharedReference(const std::string& key, std::size_t sample_bytes, const Make& make) {
    {
      const std::lock_guard<std::mutex> lock(mutex);
      if (const auto it = references.find(key); it != references.end()) return it->second;
    }
    std::shared_ptr<const Reference> built = make();  // outside the lock: a waypoint plan is a QP
    const std::lock_guard<std::mutex> lock(mutex);
    if (bytes + sample_bytes > budget) return built;
    return references.emplace(key, std::move(built)).first->second;
  }
};

ScenarioLoader::ScenarioLoader(std::size_t budget_bytes) : cache_(std::make_shared<Cache>(budget_bytes)) {}

Scenario ScenarioLoader::Load(const std::string& path, const LoadOptions& options) const {
  std::string key = path + '\n' + options.controller;
  for (const auto& d : options.search_dirs) key += '\n' + d;
  yaml::Node root, nominal_vehicle;
  Provenance prov;
  {
    const std::lock_guard<std::mutex> lock(cache_->mutex);
    auto it = cache_->composed.find(key);
    if (it == cache_->composed.end()) it = cache_->composed.emplace(key, ComposeScenario(path, options)).first;
    // A copy, marks included (so a rejected configuration is reported as LoadScenario
    // reports it): the overrides change it (and copy only the path to what they change).
    root = it->second.root;
    prov = it->second.prov;
    nominal_vehicle = it->second.nominal_vehicle;
  }
  Cache& cache = *cache_;
  ReferenceSource shared;
  shared.build = [&cache](const ScenarioConfig& c) {
    const std::size_t sample_bytes = ThrustSampleBytes(c);
    return AssembleFlownReference(c, [&cache, sample_bytes](const std::string& reference_key, const auto& make) {
      return cache.SharedReference(reference_key, sample_bytes, make);
    });
  };
  shared.thrust = [&cache](const ScenarioConfig& c, const FlownReference& flown, const VehicleParams& plant) {
    {
      const std::lock_guard<std::mutex> lock(cache.mutex);
      if (const auto it = cache.thrust.find(flown.key); it != cache.thrust.end()) return it->second;
    }
    std::shared_ptr<const ThrustSamples> sampled = SampleNow(c, *flown.reference, plant);
    const std::size_t size = ThrustSampleBytes(c);
    const std::lock_guard<std::mutex> lock(cache.mutex);
    if (cache.bytes + size > cache.budget) return sampled;
    const auto [it, inserted] = cache.thrust.emplace(flown.key, std::move(sampled));
    if (inserted) cache.bytes += size;
    return it->second;
  };
  return ResolveScenario(path, std::move(root), std::move(prov), nominal_vehicle, options, shared);
}

std::shared_ptr<const ReferenceSamples> ScenarioLoader::ReferenceSamplesFor(const Scenario& scenario) const {
  const ScenarioConfig& c = scenario.config();
  const std::string key =
      scenario.reference_key() + (c.sim.reference_attitude == AttitudeMode::kHeading ? "heading" : "minimum_tilt");
  const long n = std::llround(c.sim.duration / c.sim.ts);
  const std::size_t bytes = static_cast<std::size_t>(n + 1) * sizeof(FlatReference);
  {
    const std::lock_guard<std::mutex> lock(cache_->mutex);
    if (const auto it = cache_->flight_samples.find(key); it != cache_->flight_samples.end()) return it->second;
    // Once the budget cannot take them, nothing more is counted either (the counts are keys too).
    if (cache_->bytes + bytes > cache_->budget) return nullptr;
    // The first run of a reference flies without: a reference no other run shares is not worth
    // sampling ahead (that costs what evaluating it in flight costs, plus the memory).
    if (++cache_->flight_requests[key] < 2) return nullptr;
  }
  auto sampled = std::make_shared<const ReferenceSamples>(scenario.reference(), c.sim.ts, n, scenario.plant().gravity,
                                                          c.sim.reference_attitude);
  const std::lock_guard<std::mutex> lock(cache_->mutex);
  // Checked again: other threads may have filled the budget meanwhile. This run flies with its samples.
  if (cache_->bytes + sampled->bytes() > cache_->budget) return sampled;
  const auto [it, inserted] = cache_->flight_samples.emplace(key, std::move(sampled));
  if (inserted) cache_->bytes += it->second->bytes();
  return it->second;
}

FlownReference BuildFlownReference(const ScenarioConfig& c) {
  return AssembleFlownReference(c, [](const std::string&, const auto& make) { return make(); });
}

std::shared_ptr<const Reference> BuildScenarioReference(const ScenarioConfig& c) { return BuildFlownReference(c).reference; }

namespace {

/// `text` without the "FILE:LINE: KEY: " that ConfigError put before the message.
std::string ErrorMessage(const ConfigError& e) {
  std::string prefix = e.file() + (e.line() > 0 ? ":" + std::to_string(e.line()) : "") + ": ";
  if (!e.key().empty()) prefix += e.key() + ": ";
  const std::string what = e.what();
  return what.rfind(prefix, 0) == 0 ? what.substr(prefix.size()) : what;
}

/// LoadScenario's validation and build for a configuration made in code: the configuration as
/// resolved.yaml writes it (all of it: loading resolved.yaml reproduces a run bit for bit), read
/// back through the one reader, validated and built like a file. Errors name the key path.
Scenario ResolveInCode(const ScenarioConfig& config) {
  const std::string origin = "configuration '" + Printable(config.name) + "' (built in code)";
  if (config.sim.environment.wind || config.sim.environment.ground)
    throw ConfigError(origin, 0, config.sim.environment.wind ? "sim.environment.wind" : "sim.environment.ground",
                      config.sim.environment.wind ? "is built from the wind section: set config.wind instead"
                                      : "is built from the ground section: set config.ground instead");
  try {
    Provenance prov;
    prov.files[""] = origin;
    Scenario scenario = ResolveScenario(origin, yaml::ParseDocument(ResolvedYaml(config), origin), std::move(prov),
                                        yaml::Node(), LoadOptions{}, BuildAfresh(), config.source_file);
    return scenario;
  } catch (const ConfigError& e) {
    if (e.file() != origin) throw;
    throw ConfigError(origin, 0, e.key(), ErrorMessage(e));
  }
}

}  // namespace

Scenario::Scenario(const ScenarioConfig& config) : Scenario(ResolveInCode(config)) {}

}  // namespace mambosim
