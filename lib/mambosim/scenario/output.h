#pragma once
/// Run outputs: timeseries.csv, metrics.json, resolved.yaml (docs/design.md §8). Every file is written
/// to a temporary name and renamed, so an interrupted run never leaves a truncated file.

#include <string>
#include <vector>

#include <mambosim/io/atomic_file.h>
#include <mambosim/io/io_error.h>
#include <mambosim/scenario/config.h>
#include <mambosim/sim/timeseries.h>
#include <mambosim/metrics/metric_table.h>
#include <mambosim/metrics/metrics.h>
#include <mambosim/sim/engine.h>

namespace mambosim {

/// Everything a finished run reports.
struct RunReport {
  std::string scenario;
  std::string controller;
  RunStatus status = RunStatus::kCompleted;
  std::string message;
  double wall_time = 0.0;       // s, simulation only (no file output)
  double simulated_time = 0.0;  // s
  Metrics metrics;
  MetricsWindow window;
  CvodeStats cvode;
  bool estimation = false;      // an estimator was in the loop: report its error too
};

/// The optional timeseries.csv columns the scenario's switched-on effects add.
ColumnGroups OutputColumns(const ScenarioConfig& config);

/// What the metric table reads of a report.
inline RunNumbers Numbers(const RunReport& r) { return {r.metrics, r.cvode, r.simulated_time}; }

/// metrics.json text: the run's identity and every metric of MetricTable() under its name.
std::string MetricsJson(const RunReport& r);

/// Fly a loaded scenario. Returns the report and, if output.keep_log, the log; the metrics are
/// accumulated as the samples come, and every sample also goes to output.sink. Only the
/// controller is made for the run (Scenario::MakeController); the scenario is read, not changed,
/// so runs of one Scenario may fly on several threads at once.
struct RunResult {
  RunReport report;
  SimResult sim;
};
/// `samples`: the reference's samples, shared by a sweep's runs (ScenarioLoader::ReferenceSamplesFor).
/// `cancel`, if given, is checked at every sample: once cancelled, the run stops with Interrupted.
RunResult RunScenario(const Scenario& scenario, const SampleOutput& output = {},
                      const ReferenceSamples* samples = nullptr, const CancellationToken* cancel = nullptr);
/// Validates and builds the configuration (Scenario: as LoadScenario would; ConfigError if it is
/// invalid), then flies it: for a configuration edited in code.
RunResult RunScenario(const ScenarioConfig& config, const SampleOutput& output = {},
                      const ReferenceSamples* samples = nullptr, const CancellationToken* cancel = nullptr);

/// What `mambosim run` does: make the controller (a configuration it rejects writes nothing), fly
/// streaming timeseries.csv into `dir` as the samples come (no log is kept), then write
/// resolved.yaml and metrics.json. The files are the same, byte for byte, as RunScenario followed
/// by WriteRunOutputs, without holding the 2 MB log of a 25 s run in memory. The directory is
/// locked meanwhile (DirectoryLock: a second writer is refused with an IoError), and a cancelled
/// `cancel` (the CLI's on SIGINT/SIGTERM) stops the flight at the next sample with Interrupted,
/// leaving no temporary.
RunResult RunToDirectory(const std::string& dir, const Scenario& scenario, bool write_timeseries = true,
                         const CancellationToken* cancel = nullptr);
/// Builds the configuration (Scenario), then RunToDirectory.
RunResult RunToDirectory(const std::string& dir, const ScenarioConfig& config, bool write_timeseries = true,
                         const CancellationToken* cancel = nullptr);

/// Write timeseries.csv, metrics.json and resolved.yaml into `dir` (created if needed), each
/// atomically; metrics.json last, so its presence means the set is complete.
void WriteRunOutputs(const std::string& dir, const ScenarioConfig& config, const RunResult& result,
                     bool write_timeseries = true);

}  // namespace mambosim
