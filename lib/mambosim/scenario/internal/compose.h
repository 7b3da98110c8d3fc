#pragma once
/// Internal to lib/mambosim/scenario: composition (docs/design.md §7). The scenario file with its
/// vehicle, estimator and controller files inlined (a name, or `file:` with keys beside it), the
/// --controller file found, and the --set overrides applied, each part's origin in Provenance.

#include <filesystem>
#include <string>
#include <vector>

#include <mambosim/scenario/config.h>
#include <mambosim/scenario/internal/archives.h>

namespace mambosim::detail {

/// The scenario tree with its vehicle and controller files inlined (before --set overrides).
struct ComposedScenario {
  yaml::Node root;
  Provenance prov;
  yaml::Node nominal_vehicle;  // the vehicle as its file (or the inline mapping) wrote it
};

/// Reads `path` and inlines its vehicle, estimator and controller files (or options.controller).
ComposedScenario ComposeScenario(const std::string& path, const LoadOptions& options);

/// Applies `overrides` (--set KEY=VALUE, in order) to `tree`; a --set naming a vehicle,
/// controller or estimator file inlines it at once, and a vehicle file so named becomes
/// `nominal_vehicle`. `path` is the scenario file.
void ApplyOverrides(yaml::Node& tree, Provenance& prov, yaml::Node& nominal_vehicle, const std::string& path,
                    const std::vector<std::string>& overrides);

}  // namespace mambosim::detail
