#pragma once
/// Internal to lib/mambosim/scenario: validation of a configuration read by the Reader, beyond
/// each key's own bounds (those the Reader checks): relations between keys and sections, each
/// error blamed on the override or file line that set them (Reader::FailRelation).

#include <mambosim/scenario/config.h>
#include <mambosim/scenario/internal/archives.h>

namespace mambosim::detail {

/// `controller.model: nominal`: the controller's mass and inertia from the nominal vehicle. Other
/// vehicle values must not differ from it (the model cannot represent them).
void ApplyNominalModel(ScenarioConfig& c, const yaml::Node& nominal_tree, const Provenance& prov);

/// The relations checked before the reference is built: names, the command range, sensors and
/// the estimator, the metrics window, duration and control period, ground, start and take-off.
void ValidateConfiguration(const ScenarioConfig& c, const Reader& reader, const yaml::Node& root);

/// The relations of the plant checked after the reference is built: the motor-lag factor, the
/// wind and what couples it, the vehicle's and the controller model's allocation matrices.
void ValidatePlant(const ScenarioConfig& c, const Reader& reader, const yaml::Node& root, const VehicleParams& vehicle,
                   const VehicleParams& model);

}  // namespace mambosim::detail
