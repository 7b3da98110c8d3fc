// Fuzz target: the scenario loader with --controller and --set (LoadScenario).
//
// Contract (docs/design.md §7): any input either loads or throws ConfigError; nothing else
// escapes. Property: an accepted configuration's resolved.yaml loads again, and resolves to the
// same text (resolved.yaml reproduces a run bit for bit).
//
// Input: a scenario file; leading "#set KEY=VALUE" / "#controller NAME" comment lines are passed
// as --set / --controller (see fuzz_support.h).

#include <string>

#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace mambosim;
  static const fuzz::Sandbox box;
  const std::string text = fuzz::Text(data, size);
  LoadOptions options = fuzz::OptionsFromComments(text);
  options.search_dirs = {box.root().string()};
  const std::string path = box.Write("scenarios/fuzz.yaml", text);
  const auto c = fuzz::Accepted("LoadScenario", [&] { return LoadScenario(path, options); });
  if (!c) return 0;
  const std::string resolved = ResolvedYaml(c->config());
  const std::string again_path = box.Write("scenarios/fuzz_resolved.yaml", resolved);
  ScenarioConfig again;
  try {
    again = LoadScenarioConfig(again_path, {});
  } catch (const std::exception& e) {
    fuzz::Finding("the resolved.yaml of an accepted scenario is rejected", std::string(e.what()) + "\n" + resolved);
  }
  if (ResolvedYaml(again) != resolved)
    fuzz::Finding("resolved.yaml does not reproduce itself", resolved + "\n---- reloaded ----\n" + ResolvedYaml(again));
  return 0;
}
