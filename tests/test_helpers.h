#pragma once
// Shared test fixtures: load the shipped configs (the real ones, not copies).
#include <string>

#include "io/config.h"

namespace mambosim::testing {

inline std::string SourcePath(const std::string& rel) { return std::string(MAMBOSIM_SOURCE_DIR) + "/" + rel; }

inline ScenarioConfig LoadShipped(const std::string& scenario, const std::string& controller = "",
                                  const std::vector<std::string>& overrides = {}) {
  LoadOptions o;
  o.controller = controller;
  o.overrides = overrides;
  o.search_dirs = {MAMBOSIM_SOURCE_DIR};
  return LoadScenario(SourcePath("scenarios/" + scenario + ".yaml"), o);
}

inline VehicleParams MamboParams() { return BuildVehicle(LoadShipped("hover").vehicle); }

}  // namespace mambosim::testing
