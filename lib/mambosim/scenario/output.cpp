#include <mambosim/scenario/output.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <mambosim/io/dir_lock.h>
#include <mambosim/io/io_error.h>
#include <mambosim/io/timeseries.h>

namespace mambosim {
namespace fs = std::filesystem;

std::string MetricsJson(const RunReport& r) {
  // nlohmann writes doubles in shortest round-trip form; non-finite values become null.
  auto num = [](double v) { return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(); };
  auto metric = [&](const MetricDef& m, double v) {
    return m.integer && std::isfinite(v) ? nlohmann::ordered_json(static_cast<long long>(v)) : num(v);
  };
  const RunNumbers numbers = Numbers(r);
  nlohmann::ordered_json j;
  j["scenario"] = r.scenario;
  j["controller"] = r.controller;
  j["status"] = ToString(r.status);
  j["message"] = r.message;
  j["wall_time_s"] = num(r.wall_time);
  // Every metric of the table under its name (docs/design.md §8): the run's own first, then the
  // window and what was measured over it. The estimation error (estimate − truth; the tracking
  // errors are always against the true state) only with an estimator in the loop.
  for (const MetricDef& m : MetricTable())
    if (m.group == MetricGroup::kRun) j[m.name] = metric(m, m.get(numbers));
  j["window"] = {{"start_s", num(r.window.start)}, {"end_s", num(r.window.end)}};
  for (const MetricDef& m : MetricTable())
    if (m.group != MetricGroup::kRun && (m.group != MetricGroup::kEstimation || r.estimation))
      j[m.name] = metric(m, m.get(numbers));
  return j.dump(2) + "\n";
}

namespace {

// Flies `scenario` with `controller`, made for this run (Scenario::MakeController).
RunResult Fly(const Scenario& scenario, Controller& controller, const SampleOutput& output,
              const ReferenceSamples* samples, const CancellationToken* cancel) {
  const ScenarioConfig& config = scenario.config();
  RunResult r;
  MetricsAccumulator metrics(config.metrics);
  SampleOutput measured;
  measured.keep_log = output.keep_log;
  measured.sink = [&](const Sample& s) {
    ThrowIfCancelled(cancel);  // unwind: the temporaries' owners remove them
    metrics.Add(s);
    if (output.sink) output.sink(s);
  };
  const auto start = std::chrono::steady_clock::now();
  r.sim = Simulate(scenario.plant(), controller, scenario.reference(), scenario.initial_state(), scenario.sim(),
                   measured, samples);
  r.report.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.report.scenario = config.name;
  r.report.controller = config.controller.name;
  r.report.status = r.sim.status;
  r.report.message = r.sim.message;
  r.report.simulated_time = r.sim.end_time;
  r.report.window = config.metrics;
  r.report.metrics = metrics.Result();
  r.report.cvode = r.sim.cvode;
  r.report.estimation = config.sim.sensing.estimator.type != EstimatorType::kTruth;
  return r;
}

// The files of a run's output set; metrics.json first: it is written last and marks a complete set.
// The time series is any of the format table's files (io/timeseries.h).
std::vector<std::string> OutputSet() {
  std::vector<std::string> names{"metrics.json"};
  for (const TimeseriesFormatDef& f : TimeseriesFormats()) names.emplace_back(f.file_name);
  names.emplace_back("resolved.yaml");
  return names;
}

// Removes the files of an earlier run in `dir`. metrics.json goes first, so a failure part-way
// never leaves new files beside a stale one. The others go too, so that every new file is renamed
// onto a free name: on ext4, renaming over an existing file forces the new file's blocks to be
// allocated at once (auto_da_alloc; docs/design.md §14).
void StartOutputs(const std::string& dir) {
  for (const std::string& name : OutputSet()) {
    std::error_code ec;
    fs::remove(fs::path(dir) / name, ec);
    if (ec) throw IoError(fmt::format("cannot replace {}: {}", (fs::path(dir) / name).string(), ec.message()), ec.value());
  }
}

// Writes the set's files once the run has flown (`commit_timeseries` moves its time series into
// place first). A failure part-way (a full disk at resolved.yaml or metrics.json) removes the
// files already in place: no set is left rather than an incomplete one, as after an interruption.
void CompleteOutputs(const std::string& dir, const std::function<void()>& commit_timeseries,
                     const ScenarioConfig& config, const RunReport& report) {
  try {
    commit_timeseries();
    WriteFileAtomic((fs::path(dir) / "resolved.yaml").string(), ResolvedYaml(config));
    WriteFileAtomic((fs::path(dir) / "metrics.json").string(), MetricsJson(report));
  } catch (...) {
    for (const std::string& name : OutputSet()) {
      std::error_code ignored;  // best effort: the first failure is the one reported
      fs::remove(fs::path(dir) / name, ignored);
    }
    throw;
  }
}

}  // namespace

ColumnGroups OutputColumns(const ScenarioConfig& config) {
  ColumnGroups g;
  g.wind = config.wind.has_value();
  g.estimation = config.sim.sensing.estimator.type != EstimatorType::kTruth;
  return g;
}

RunResult RunScenario(const Scenario& scenario, const SampleOutput& output, const ReferenceSamples* samples,
                      const CancellationToken* cancel) {
  const std::unique_ptr<Controller> controller = scenario.MakeController();
  return Fly(scenario, *controller, output, samples, cancel);
}

RunResult RunScenario(const ScenarioConfig& config, const SampleOutput& output, const ReferenceSamples* samples,
                      const CancellationToken* cancel) {
  return RunScenario(Scenario(config), output, samples, cancel);
}

RunResult RunToDirectory(const std::string& dir, const Scenario& scenario, bool write_timeseries,
                         const CancellationToken* cancel) {
  const ScenarioConfig& config = scenario.config();
  const std::unique_ptr<Controller> controller = scenario.MakeController();
  const DirectoryLock lock(dir);
  CheckOutputKind(dir, OutputKind::kRun);
  StartOutputs(dir);
  SampleOutput output;
  output.keep_log = false;
  std::optional<TimeseriesCsvWriter> csv;
  if (write_timeseries) {
    csv.emplace((fs::path(dir) / TimeseriesFileName(config.output.format)).string(), config.output.decimation,
                config.output.format, OutputColumns(config));
    output.sink = [&csv](const Sample& s) { csv->Add(s); };
  }
  RunResult r = Fly(scenario, *controller, output, nullptr, cancel);
  CompleteOutputs(dir, [&csv] { if (csv) csv->Commit(); }, config, r.report);
  return r;
}

RunResult RunToDirectory(const std::string& dir, const ScenarioConfig& config, bool write_timeseries,
                         const CancellationToken* cancel) {
  return RunToDirectory(dir, Scenario(config), write_timeseries, cancel);
}

void WriteRunOutputs(const std::string& dir, const ScenarioConfig& config, const RunResult& result,
                     bool write_timeseries) {
  const DirectoryLock lock(dir);
  CheckOutputKind(dir, OutputKind::kRun);
  StartOutputs(dir);
  CompleteOutputs(
      dir,
      [&] {
        if (write_timeseries)
          WriteTimeseriesCsv((fs::path(dir) / TimeseriesFileName(config.output.format)).string(), result.sim.log,
                             config.output.decimation, config.output.format, OutputColumns(config));
      },
      config, result.report);
}

}  // namespace mambosim
