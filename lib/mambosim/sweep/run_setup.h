#pragma once
/// What sweep and baseline files share: the base scenario, a fixed controller and fixed
/// overrides, declared once (VisitRunSetup), each with its line for errors; how the base scenario
/// is loaded from them, and which entry of the file an error of that load concerns.

#include <string>
#include <utility>
#include <vector>

#include <mambosim/scenario/config.h>
#include <mambosim/schema/archive.h>

namespace mambosim {

/// The base of every run of a study file.
struct RunSetup {
  std::string scenario;  // the base scenario, relative to the study file (resolved)
  int scenario_line = 0;
  std::string controller;  // a fixed controller for every run ("" = the scenario's own)
  int controller_line = 0;
  std::vector<std::pair<std::string, std::string>> overrides;  // fixed key, value (YAML text) of every run
  std::vector<int> override_lines;
};

/// Declares `scenario` (`scenario_doc`: its doc line), `controller` and `overrides`.
template <class A>
void VisitRunSetup(A& a, RunSetup& s, const char* scenario_doc) {
  a.Path("scenario", s.scenario, true, {"", scenario_doc});
  s.scenario_line = a.Line("scenario");
  a.String("controller", s.controller, false,
           {"", "the controller of every run, a name (configs/controllers/NAME.yaml) or a file; default the scenario's"});
  s.controller_line = a.Line("controller");
  a.Section(
      "overrides", s,
      [](auto& o, RunSetup& r) {
        o.Keys({"KEY"}, [&](const std::string& key) {
          o.ConfigKey(key);
          o.Check(key != "controller", key.c_str(), "select the controller with the top-level controller: key");
          std::string value;
          o.Value(key.c_str(), value, true, {"", "a dotted config key and its value, as --set KEY=VALUE"});
          r.overrides.emplace_back(key, value);
          r.override_lines.push_back(o.Line(key));
        });
      },
      false, {"", "keys every run sets, after the scenario's files"});
}

/// The base scenario's LoadOptions: the fixed controller and overrides, then `extra` (KEY=VALUE).
LoadOptions BaseLoadOptions(const RunSetup& s, const std::vector<std::string>& search_dirs,
                            const std::vector<std::string>& extra = {});

/// An entry of a study file that sets a config key: the key, its line, and how errors name it.
struct SetEntry {
  std::string key;
  int line = 0;
  std::string at;
};

/// `e`, an error of loading the base scenario with `lo`, as an error of `file`: at the entry of
/// `entries` that set the key it concerns (an override names itself, "--set key=value"; of two
/// entries the longer key, as a mapping value sets keys below its own), at the controller entry for an error of the controller, else at
/// the scenario entry; the message is `what` followed by e's.
ConfigError BlameEntry(const std::string& file, const RunSetup& s, const LoadOptions& lo,
                       const std::vector<SetEntry>& entries, const ConfigError& e, const std::string& what);

}  // namespace mambosim
