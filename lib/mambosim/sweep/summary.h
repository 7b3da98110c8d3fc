#pragma once
/// One run as a row of summary.csv (its metric columns: SummaryMetrics() of the metric table), CSV
/// quoting, and running a scenario without letting any failure escape.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include <mambosim/scenario/config.h>
#include <mambosim/scenario/output.h>

namespace mambosim {

/// Status names a sweep writes itself: the run's configuration was rejected, its outputs could
/// not be written (--save-runs on a full disk, say: --resume flies it again), or anything else went
/// wrong. One vocabulary with the engine's (sim/status.h: RunStatus, ToString, RanToEnd).
inline const std::string kStatusConfigError = ToString(RunStatus::kConfigError);
inline const std::string kStatusIoError = ToString(RunStatus::kIoError);
inline const std::string kStatusError = ToString(RunStatus::kError);
inline const std::string kStatusCompleted = ToString(RunStatus::kCompleted);
inline const std::string kStatusLanded = ToString(RunStatus::kLanded);

/// What one run of a sweep or a regression case reports. Never thrown, always a value.
struct RunOutcome {
  std::string status;        // a RunStatus name, config_error or error
  std::string message;
  bool has_report = false;   // false when the run never started
  RunReport report;
};

/// Load `scenario` with `options` and fly it; every exception but Interrupted (re-thrown: a run
/// stopped by `cancel` has no result) becomes a status. Outputs go to `save_dir` when it is not
/// empty. With a `loader` the configuration comes from its cache (the same result as
/// LoadScenario; a sweep shares one loader among its runs).
RunOutcome ExecuteRun(const std::string& scenario, const LoadOptions& options, const std::string& save_dir = "",
                      const ScenarioLoader* loader = nullptr, const CancellationToken* cancel = nullptr);

/// Shortest round-trip form (fmt "{}"); integers without a decimal point; "" when not finite.
std::string FormatNumber(double v, bool integer = false);

/// A CSV field, quoted (RFC 4180) when it holds a comma, a quote or a line break.
std::string CsvField(const std::string& s);

/// Split one CSV line into fields (quotes removed). False if the line is malformed.
bool SplitCsvLine(const std::string& line, std::vector<std::string>& fields);

/// summary.csv columns: run_id, every parameter, status, the metric columns, message. The metric
/// columns are SummaryMetrics(estimation): with `estimation` (the sweep flies an estimator,
/// SweepFliesEstimator) the estimation metrics are columns too.
std::vector<std::string> SummaryHeader(const std::vector<std::string>& parameters, bool estimation = false);

/// Index of the status column in a summary row.
inline std::size_t StatusColumn(const std::vector<std::string>& parameters) { return 1 + parameters.size(); }

/// One summary.csv row (no line break); a message loses its line breaks. With `estimation` the
/// estimation metrics' cells too (empty for a run without an estimator in the loop).
std::string SummaryRow(int id, const std::vector<std::optional<std::string>>& values, const RunOutcome& outcome,
                       bool estimation = false);

/// Join fields with commas, each quoted as needed.
std::string CsvLine(const std::vector<std::string>& fields);

/// The journal's last column, and timing.csv's: the run's wall time, s (a measurement, kept out of
/// summary.csv so that it is byte-identical whatever the machine, --jobs or sharding).
inline constexpr const char* kWallColumn = "wall_time_s";

/// Rows per status and where the summary went (a sweep, or a merge).
struct SweepOutcome {
  int total = 0;      // runs in the whole sweep
  int selected = 0;   // runs in this shard
  int skipped = 0;    // already in the journal (--resume)
  int ran = 0;        // run by this call
  int rows = 0;       // rows in summary.csv
  int completed = 0;  // rows with status completed
  std::vector<int> missing;             // run ids of the shard with no row (merge: of the sweep)
  std::map<std::string, int> statuses;  // rows per status
  std::string summary_path;
  /// Every run of the slice has a row, and every row completed.
  bool AllCompleted() const { return missing.empty() && completed == rows; }
};

/// OUT_DIR/summary.csv and OUT_DIR/timing.csv from journal rows (by run id, each ending in its
/// wall time); rows, completed, statuses and summary_path of the outcome filled in. `estimation`:
/// the rows carry the estimation metrics (SummaryHeader).
SweepOutcome WriteSummaryFiles(const std::string& out_dir, const std::vector<std::string>& parameters,
                               const std::map<int, std::string>& rows, bool estimation = false);

}  // namespace mambosim
