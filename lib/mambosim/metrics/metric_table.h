#pragma once
/// The metric vocabulary (docs/design.md §8): every metric a run reports, defined once — its name
/// (the unit as suffix), unit, description and how the tools treat it. metrics.json, summary.csv,
/// `mambosim compare`, `stats`, `regress` (baseline files), `tune` objectives and `run`'s printed
/// summary all take their names from here.

#include <string>
#include <string_view>
#include <vector>

#include <mambosim/integrate/cvode_integrator.h>
#include <mambosim/metrics/metrics.h>

namespace mambosim {

/// What a run's metrics are read from.
struct RunNumbers {
  const Metrics& metrics;
  const CvodeStats& cvode;
  double simulated_time;  // s
};

/// Where a metric belongs.
enum class MetricGroup {
  kRun,         // the run itself (its length): metrics.json writes it before the window
  kTracking,    // the flight against its reference, over the window (against the true state)
  kEstimation,  // estimate − truth over the window; only with an estimator in the loop
  kSolver,      // CVODE's counters over the whole run
};

/// One metric. Every name ends in its unit (m, mps, deg, n, nm, s), or says it is a count or a fraction.
struct MetricDef {
  const char* name;
  const char* unit;         // for people: "m", "m/s", "deg", "N", "N m", "s", "fraction", "" (a count)
  const char* label;        // for tables: "position RMSE 3-D"
  const char* description;  // one line, for the README and error messages
  MetricGroup group;
  bool integer;             // a count: written without a decimal point
  bool summary;             // a summary.csv column of every sweep, so also usable by stats, tune and sweeps
                            // (the kEstimation metrics are columns of the sweeps that fly an estimator)
  bool statistics;          // stats aggregates it over runs (not `samples`, a property of the window)
  bool compare;             // a row of `mambosim compare`
  bool headline;            // printed by `mambosim run`
  int digits;               // significant digits in printed tables
  double (*get)(const RunNumbers&);
};

/// Every metric, in summary.csv order (metrics.json writes them in this order too, kRun first).
const std::vector<MetricDef>& MetricTable();

/// The metric called `name`, or nullptr.
const MetricDef* FindMetric(std::string_view name);

/// The summary.csv metric columns, in table order: the MetricTable() entries with `summary`, and
/// with `estimation` (a sweep whose runs fly an estimator: SweepFliesEstimator) the kEstimation
/// metrics too. Without it the columns are exactly those of a sweep before estimation columns existed.
const std::vector<const MetricDef*>& SummaryMetrics(bool estimation = false);

/// The names metrics had before this version unified metrics.json's and summary.csv's (README
/// "Renamed in this version"), → today's name; nullptr when `old_name` was never a metric name.
/// Old names are refused, never aliased: the error names the new one.
const char* RenamedMetric(std::string_view old_name);

/// The names of the metrics `keep` accepts (all when null), in table order.
std::vector<std::string> MetricNames(bool (*keep)(const MetricDef&) = nullptr);

/// Why `name` is not among `known`: "metric X was renamed Y in this version" when it is an old
/// name of one of them, else "unknown metric X (known: a, b, ...)". Every reader of a metric
/// name (baseline files, tune objectives, stats options) says this.
std::string UnknownMetricMessage(std::string_view name, const std::vector<std::string>& known);

/// `value` formatted as a table cell with the metric's digits ("{:.4g}").
std::string FormatMetricCell(const MetricDef& m, double value);

}  // namespace mambosim
