// run, validate, compare.

#include <algorithm>
#include <cmath>
#include <functional>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "run_labels.h"
#include <mambosim/scenario/output.h>
#include <mambosim/io/json_file.h>
#include <mambosim/io/text_file.h>
#include <mambosim/io/yaml.h>

namespace mambosim::app {
namespace {
namespace fs = std::filesystem;

void PrintSummary(const RunReport& r, const std::string& out_dir) {
  PrintOutput("{} / {}: {}{}\n", r.scenario, r.controller, ToString(r.status),
             r.message.empty() ? "" : " (" + r.message + ")");
  PrintOutput("  simulated {:.3f} s in {:.1f} ms ({:.0f}x real time), CVODE {} steps, {} RHS evaluations\n",
             r.simulated_time, 1e3 * r.wall_time, r.simulated_time / std::max(r.wall_time, 1e-12), r.cvode.steps,
             r.cvode.rhs_evals);
  // The table's headline metrics: "position RMSE 3-D 0.4545 m, max position error 0.6786 m, ...".
  std::string line;
  for (const MetricDef& m : MetricTable())
    if (m.headline)
      line += fmt::format("{}{} {}{}{}", line.empty() ? "" : ", ", m.label, FormatMetricCell(m, m.get(Numbers(r))),
                          *m.unit ? " " : "", m.unit);
  PrintOutput("  {}\n", line);
  PrintOutput("  outputs: {}/{{timeseries.csv,metrics.json,resolved.yaml}}\n", out_dir);
}

/// One row of the compare table: a metric of metrics.json (the table's `compare` metrics), or the
/// wall time (a measurement, not a metric).
struct CompareRow {
  std::string label;  // "position RMSE 3-D [m]"
  std::string key;    // of metrics.json
  double scale;
  int digits;
};

const std::vector<CompareRow>& CompareRows() {
  static const std::vector<CompareRow> kRows = [] {
    std::vector<CompareRow> rows;
    for (const MetricDef& m : MetricTable())
      if (m.compare || m.group == MetricGroup::kEstimation)
        rows.push_back({*m.unit ? fmt::format("{} [{}]", m.label, m.unit) : m.label, m.name, 1.0, m.digits});
    rows.push_back({"wall time [ms]", "wall_time_s", 1e3, 4});
    return rows;
  }();
  return kRows;
}

/// What compare shows of one run directory, read from its metrics.json.
struct ComparedRun {
  std::string scenario, controller, status;
  std::vector<double> values;  // CompareRows() order; NaN where the run has none (null)
};

const char* JsonType(const nlohmann::json& j) { return j.type_name(); }

/// Read DIR/metrics.json. Every problem is a ConfigError naming the file (and the key): not JSON,
/// not an object, a field of the wrong type.
ComparedRun ReadMetrics(const std::string& dir) {
  const std::string p = (fs::path(dir) / "metrics.json").string();
  if (!fs::exists(fs::symlink_status(p)))
    throw ConfigError(p, 0, "", fmt::format("no such file (is {} a run directory?)", dir));
  const nlohmann::json j = json::ReadFile(p, /*object=*/true);
  // A run of an older version nests or abbreviates some names: say so rather than show blanks.
  for (const auto& [k, v] : j.items()) {
    std::string old = k;
    const char* now = RenamedMetric(old);
    for (auto sub = v.is_object() ? v.begin() : v.end(); !now && sub != v.end(); ++sub)
      now = RenamedMetric(old = k + "." + sub.key());
    if (now)
      throw ConfigError(p, 0, k, fmt::format("written before this version's metric renames ({} is now {}): fly the run again", old, now));
  }
  ComparedRun r;
  for (const char* key : {"scenario", "controller", "status"}) {
    std::string& out = std::string(key) == "scenario" ? r.scenario : std::string(key) == "controller" ? r.controller : r.status;
    out = j.contains(key) && j[key].is_null() ? "?" : json::Value(p, j, key, std::string("?"));
  }
  for (const auto& row : CompareRows()) {
    double v = std::nan("");
    const auto it = j.find(row.key);
    if (it != j.end() && !it->is_null()) {
      if (!it->is_number()) throw ConfigError(p, 0, row.key, fmt::format("expected a number or null, got {}", JsonType(*it)));
      v = row.scale * it->get<double>();
    }
    r.values.push_back(v);
  }
  return r;
}

// Side-by-side table of metrics.json files; the last column is the ratio first/last when two.
void Compare(const std::vector<std::string>& dirs, std::vector<std::string> labels) {
  std::vector<ComparedRun> m;
  for (const auto& d : dirs) m.push_back(ReadMetrics(d));
  if (!labels.empty() && labels.size() != dirs.size())
    throw ConfigError("--label", 0, "", fmt::format("given {} times for {} run directories", labels.size(), dirs.size()));
  if (labels.empty()) {
    std::vector<LabelledRun> runs;
    for (std::size_t i = 0; i < dirs.size(); ++i) runs.push_back({dirs[i], m[i].scenario, m[i].controller});
    labels = ShortLabels(runs);
  }
  std::size_t longest = 0;
  for (const auto& l : labels) longest = std::max(longest, l.size());
  const int w = static_cast<int>(std::max<std::size_t>(16, longest + 2));
  PrintOutput("{:<30}", "metric");
  for (const auto& l : labels) PrintOutput("{:>{}}", l, w);
  if (m.size() == 2) PrintOutput("{:>{}}", "ratio", w);
  PrintOutput("\n{:<30}", "status");
  for (const auto& r : m) PrintOutput("{:>{}}", r.status, w);
  PrintOutput("\n");
  const auto& rows = CompareRows();
  for (std::size_t i = 0; i < rows.size(); ++i) {
    // The estimation metrics only when an estimator was in the loop of some run (null otherwise).
    const MetricDef* def = FindMetric(rows[i].key);
    if (def && def->group == MetricGroup::kEstimation &&
        std::none_of(m.begin(), m.end(), [&](const ComparedRun& r) { return std::isfinite(r.values[i]); }))
      continue;
    PrintOutput("{:<30}", rows[i].label);
    for (const auto& r : m)  // a run without an estimator has no estimation metric: "-"
      PrintOutput("{:>{}}", def && def->group == MetricGroup::kEstimation && !std::isfinite(r.values[i])
                               ? std::string("-") : fmt::format("{:.{}g}", r.values[i], rows[i].digits), w);
    if (m.size() == 2) {
      const double a = m[0].values[i], b = m[1].values[i];
      PrintOutput("{:>{}}", std::isfinite(a / b) ? fmt::format("{:.3g}x", a / b) : std::string("-"), w);
    }
    PrintOutput("\n");
  }
}

}  // namespace

void AddRunCommands(CLI::App& app) {
  struct RunArgs {
    CommonOptions common;
    std::string scenario, out;
    bool quiet = false;
  };
  auto run_args = std::make_shared<RunArgs>();
  CLI::App* run = app.add_subcommand("run", "Fly one scenario; write timeseries.csv, metrics.json, resolved.yaml");
  run->add_option("scenario", run_args->scenario, "Scenario YAML file")->required();
  AddCommonOptions(run, run_args->common);
  run->add_option("--out", run_args->out, "Output directory (default runs/<scenario>-<controller>/)")->check(kNonEmpty);
  run->add_flag("--quiet", run_args->quiet, "No summary on stdout");
  run->callback([run_args] {
    const Scenario scenario = LoadScenario(run_args->scenario, MakeLoadOptions(run_args->common));
    const ScenarioConfig& config = scenario.config();
    const std::string out = run_args->out.empty()
                                ? (fs::path("runs") / fmt::format("{}-{}", config.name, config.controller.name)).string()
                                : run_args->out;
    const RunResult result = RunToDirectory(out, scenario, true, &Interrupts());
    if (!run_args->quiet) PrintSummary(result.report, out);
    ExitCode() = RanToEnd(result.report.status) ? kExitOk : kExitRunFailed;
  });

  struct ValidateArgs {
    CommonOptions common;
    std::vector<std::string> scenarios;
  };
  auto val_args = std::make_shared<ValidateArgs>();
  CLI::App* validate = app.add_subcommand("validate", "Check scenario configurations without running them");
  validate->add_option("scenarios", val_args->scenarios, "Scenario YAML files")->required();
  AddCommonOptions(validate, val_args->common);
  validate->callback([val_args] {
    for (const auto& s : val_args->scenarios) {
      const Scenario scenario = LoadScenario(s, MakeLoadOptions(val_args->common));
      const ScenarioConfig& c = scenario.config();
      PrintOutput("{}: ok ({} / {}, {} s)\n", s, c.name, c.controller.name, c.sim.duration);
    }
  });

  struct CompareArgs {
    std::vector<std::string> dirs, labels;
  };
  auto ca = std::make_shared<CompareArgs>();
  CLI::App* compare = app.add_subcommand("compare", "Side-by-side metrics of run directories (metrics.json)");
  compare->add_option("dirs", ca->dirs, "Run directories")->required();
  compare->add_option("--label", ca->labels,
                      "Column label of each run, in order (default: the scenario when they differ, the controller and "
                      "the resolved.yaml values that differ between the runs, or else the directory names)")
      ->allow_extra_args(false);
  compare->callback([ca] { Compare(ca->dirs, ca->labels); });
}

}  // namespace mambosim::app
