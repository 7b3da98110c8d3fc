#include <mambosim/sweep/run_setup.h>

#include <fmt/format.h>

namespace mambosim {

LoadOptions BaseLoadOptions(const RunSetup& s, const std::vector<std::string>& search_dirs,
                            const std::vector<std::string>& extra) {
  LoadOptions lo;
  lo.search_dirs = search_dirs;
  lo.controller = s.controller;
  for (const auto& [k, v] : s.overrides) lo.overrides.push_back(k + "=" + v);
  lo.overrides.insert(lo.overrides.end(), extra.begin(), extra.end());
  return lo;
}

ConfigError BlameEntry(const std::string& file, const RunSetup& s, const LoadOptions& lo,
                       const std::vector<SetEntry>& entries, const ConfigError& e, const std::string& what) {
  std::string key;
  if (e.file().rfind("--set ", 0) == 0) key = e.file().substr(6, e.file().find('=') - 6);
  if (e.file().rfind("--controller", 0) == 0 || (!lo.controller.empty() && e.file() == lo.controller)) key = "controller";
  int line = s.scenario_line;
  std::string at = "scenario";
  std::size_t longest = 0;  // the entry of the longest key that covers it (a mapping value sets keys below its own)
  for (const SetEntry& entry : entries)
    if ((entry.key == key || key.rfind(entry.key + ".", 0) == 0) && entry.key.size() >= longest) {
      longest = entry.key.size();
      line = entry.line;
      at = entry.at;
    }
  if (at == "scenario" && key == "controller" && s.controller_line > 0) {
    line = s.controller_line;
    at = "controller";
  }
  return ConfigError(file, line, at, fmt::format("{} {}: {}", what, s.scenario, e.what()));
}

}  // namespace mambosim
