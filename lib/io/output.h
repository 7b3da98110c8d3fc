#pragma once
/// Run outputs: timeseries.csv, metrics.json, resolved.yaml (DESIGN.md §8). Every file is written
/// to a temporary name and renamed, so an interrupted run never leaves a truncated file.

#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "io/config.h"
#include "metrics/metrics.h"
#include "sim/engine.h"

namespace mambosim {

/// The CSV header, in column order (documented in the README).
const std::vector<std::string>& TimeseriesColumns();

/// The whole CSV text (header + one row per logged sample, every `decimation`-th).
std::string TimeseriesCsv(const std::vector<Sample>& log, int decimation);

/// The same CSV streamed to `path` (atomically).
void WriteTimeseriesCsv(const std::string& path, const std::vector<Sample>& log, int decimation);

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
};

/// metrics.json text.
std::string MetricsJson(const RunReport& r);

/// Write `content` to `path` atomically (temp file in the same directory, then rename).
void WriteFileAtomic(const std::string& path, const std::string& content);

/// Atomic write through a callback that writes to the temporary file and returns success.
void WriteFileAtomic(const std::string& path, const std::function<bool(std::FILE*)>& write);

/// Build and fly a loaded scenario. Returns the report and the log.
struct RunResult {
  RunReport report;
  SimResult sim;
};
RunResult RunScenario(const ScenarioConfig& config);

/// Write timeseries.csv, metrics.json and resolved.yaml into `dir` (created if needed), each
/// atomically; metrics.json last, so its presence means the set is complete.
void WriteRunOutputs(const std::string& dir, const ScenarioConfig& config, const RunResult& result,
                     bool write_timeseries = true);

}  // namespace mambosim
