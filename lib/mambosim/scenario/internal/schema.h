#pragma once
/// Internal to lib/mambosim/scenario: the scenario schema, one visit function per section that
/// reads, writes and documents it (schema.cpp), called through these entry points.

#include <utility>
#include <vector>

#include <mambosim/scenario/config.h>
#include <mambosim/scenario/internal/archives.h>

namespace mambosim::detail {

void VisitScenario(Reader& a, ScenarioConfig& c);
void VisitScenario(Writer& a, ScenarioConfig& c);
void VisitScenario(Documenter& a, ScenarioConfig& c);
/// The vehicle section alone (controller.model: nominal reads the nominal vehicle with it).
void VisitVehicle(Reader& a, VehicleConfig& c);
/// The controller section alone, documented type by type.
void VisitController(Documenter& a, ControllerConfig& c);
/// The text each key of a default ScenarioConfig is written with (the resolved.yaml writer leaves
/// a key declared omit_default out where it holds this).
const Writer::Defaults& ScenarioDefaults();

}  // namespace mambosim::detail
