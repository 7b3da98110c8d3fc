#include <mambosim/sweep/sweep_json.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <mambosim/io/json_file.h>
#include <mambosim/io/text_file.h>
#include <mambosim/sweep/summary.h>

namespace mambosim {
namespace fs = std::filesystem;

namespace {

constexpr const char* kFormat = "mambosim-sweep 1";

nlohmann::ordered_json ParseSweepJson(const std::string& path) {
  if (!PathPresent(path)) throw ConfigError(path, 0, "", "not a sweep directory (no sweep.json)");
  return json::ReadFile<nlohmann::ordered_json>(path);
}

bool IsStringArray(const nlohmann::ordered_json& j) {
  return j.is_array() && std::all_of(j.begin(), j.end(), [](const auto& c) { return c.is_string(); });
}

}  // namespace

std::string RunKey(const std::string& controller, const std::vector<std::string>& overrides) {
  std::string k = controller;
  for (const auto& o : overrides) k += "\x1f" + o;
  return k;
}

std::string SweepJsonText(const SweepSpec& spec, const std::vector<std::string>& parameters,
                          const std::vector<SweepRun>& runs, const std::string& fingerprint,
                          const std::string& base_fingerprint, const Shard& shard, bool estimation) {
  nlohmann::ordered_json j;
  j["format"] = kFormat;
  j["name"] = spec.name;
  j["sweep_file"] = spec.file;
  j["scenario"] = spec.scenario;
  j["fingerprint"] = fingerprint;
  j["base_fingerprint"] = base_fingerprint;
  j["total_runs"] = runs.size();
  j["shard"] = {{"index", shard.index}, {"count", shard.count}};
  j["parameters"] = parameters;
  j["columns"] = SummaryHeader(parameters, estimation);
  std::vector<std::string> grid_params, random_params;
  for (const auto& b : spec.grid)
    for (const auto& g : b.parameters)
      if (std::find(grid_params.begin(), grid_params.end(), g.key) == grid_params.end()) grid_params.push_back(g.key);
  for (const auto& p : spec.random) random_params.push_back(p.key);
  j["grid_parameters"] = grid_params;
  j["random_parameters"] = random_params;
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const auto& r : runs) {
    const LoadOptions lo = RunLoadOptions(spec, parameters, r, {});
    list.push_back({{"id", r.id}, {"controller", lo.controller}, {"overrides", lo.overrides}});
  }
  j["runs"] = std::move(list);
  return j.dump(2) + "\n";
}

SweepManifest ReadSweepManifest(const std::string& dir) {
  SweepManifest m;
  m.path = (fs::path(dir) / "sweep.json").string();
  const nlohmann::ordered_json j = ParseSweepJson(m.path);
  // Every field resume and merge read, with its type: an edited or foreign file is refused here
  // rather than failing later with a raw JSON exception (or reading columns that are not there).
  auto bad = [&m](const char* key, const std::string& want) {
    throw ConfigError(m.path, 0, key, fmt::format("expected {}", want));
  };
  if (!j.is_object() || !j.contains("format") || j["format"] != kFormat) bad("format", "\"mambosim-sweep 1\"");
  if (!j.contains("fingerprint") || !j["fingerprint"].is_string()) bad("fingerprint", "a string");
  m.fingerprint = j["fingerprint"].get<std::string>();
  if (j.contains("base_fingerprint") && j["base_fingerprint"].is_string())
    m.base_fingerprint = j["base_fingerprint"].get<std::string>();
  if (j.contains("sweep_file") && !j["sweep_file"].is_string()) bad("sweep_file", "a string");
  m.sweep_file = j.contains("sweep_file") ? j["sweep_file"].get<std::string>() : "?";
  if (j.contains("name") && !j["name"].is_string()) bad("name", "a string");
  m.name = j.contains("name") ? j["name"].get<std::string>() : "";
  if (!j.contains("total_runs") || !j["total_runs"].is_number_unsigned() ||
      j["total_runs"].get<std::uint64_t>() > static_cast<std::uint64_t>(kMaxSweepRuns))
    bad("total_runs", "a run count");
  m.total_runs = j["total_runs"].get<int>();
  const nlohmann::ordered_json& shard = j.contains("shard") ? j["shard"] : nlohmann::ordered_json();
  if (!shard.is_object() || !shard.contains("index") || !shard.contains("count") || !shard["index"].is_number_integer() ||
      !shard["count"].is_number_integer() || shard["index"].get<long long>() < 1 ||
      shard["index"].get<long long>() > shard["count"].get<long long>() || shard["count"].get<long long>() > 1'000'000'000)
    bad("shard", "{\"index\": K, \"count\": N} with 1 <= K <= N");
  m.shard = {shard["index"].get<int>(), shard["count"].get<int>()};
  const std::size_t fixed = 3 + SummaryMetrics().size();  // run_id, status, the metrics, message
  if (!j.contains("columns") || !IsStringArray(j["columns"]) || j["columns"].size() < fixed || j["columns"][0] != "run_id")
    bad("columns", "the summary.csv columns (run_id, parameters, status, metrics, message)");
  const auto columns = j["columns"].get<std::vector<std::string>>();
  // The estimation metrics are columns of a sweep that flies an estimator (all of them, or none).
  m.estimation = std::any_of(columns.begin(), columns.end(), [](const std::string& c) {
    const MetricDef* d = FindMetric(c);
    return d && d->group == MetricGroup::kEstimation;
  });
  for (const auto& c : columns)
    if (const char* now = RenamedMetric(c))
      bad("columns", fmt::format("this version's metric names (written before the renames: {} is now {}; "
                                 "fly the sweep again into a new directory)", c, now));
  if (j.contains("parameters")) {
    if (!IsStringArray(j["parameters"])) bad("parameters", "a list of parameter names");
    m.parameters = j["parameters"].get<std::vector<std::string>>();
    if (SummaryHeader(m.parameters, m.estimation) != columns)
      bad("columns", "the summary.csv columns of its \"parameters\" (run_id, parameters, status, metrics, message)");
  } else {
    // Written before sweep.json stored its parameters: they sit between run_id and status.
    m.parameters.assign(columns.begin() + 1, columns.end() - static_cast<long>(SummaryMetrics().size()) - 2);
    if (SummaryHeader(m.parameters) != columns)
      bad("columns", "this version's summary.csv columns (run_id, parameters, status, metrics, message)");
  }
  if (j.contains("runs") && !j["runs"].is_array()) bad("runs", "a list of runs");
  m.has_runs = j.contains("runs");
  if (m.has_runs) {
    for (const auto& r : j["runs"]) {
      ManifestRun run;
      if (r.is_object() && r.contains("id") && r["id"].is_number_integer() && r.contains("controller") &&
          r["controller"].is_string() && r.contains("overrides") && IsStringArray(r["overrides"])) {
        run.id = r["id"].get<int>();
        run.controller = r["controller"].get<std::string>();
        run.overrides = r["overrides"].get<std::vector<std::string>>();
      }
      m.runs.push_back(std::move(run));
    }
  }
  return m;
}

std::string MergedSweepJsonText(const SweepManifest& manifest) {
  nlohmann::ordered_json was = ParseSweepJson(manifest.path);
  nlohmann::ordered_json j;
  for (auto it = was.begin(); it != was.end(); ++it) {
    if (it.key() == "columns" && !was.contains("parameters")) j["parameters"] = manifest.parameters;
    j[it.key()] = it.value();
  }
  j["shard"] = {{"index", 1}, {"count", 1}};
  return j.dump(2) + "\n";
}

}  // namespace mambosim
