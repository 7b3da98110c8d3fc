#pragma once
/// Statistics of a sweep's runs per group of parameter values (docs/sweeps.md "Statistics"): counts,
/// completion, and per metric the distribution over the completed runs, with the metrics of the
/// runs that did not complete reported apart, and a ranking that counts failures first.

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace mambosim {

/// Percentile p ∈ [0, 1] of sorted values, linear between order statistics (Hyndman & Fan's
/// definition 7, numpy's default): h = (n − 1) p, x[⌊h⌋] + (h − ⌊h⌋)(x[⌊h⌋+1] − x[⌊h⌋]).
double Percentile(const std::vector<double>& sorted, double p);

/// Conditional value at risk at level `level` (0.95: CVaR95) of sorted values where larger is
/// worse: the mean of the worst ⌈(1 − level) n⌉ values (at least one).
double UpperTailMean(const std::vector<double>& sorted, double level);

/// Quantile of Student's t distribution with `dof` > 0 degrees of freedom, p ∈ (0, 1): the
/// inverse of its CDF, I_x(ν/2, 1/2) with x = ν/(ν + t²) (regularised incomplete beta by
/// Lentz's continued fraction), solved by bisection to round-off.
double StudentTQuantile(double p, double dof);

/// Distribution of one metric over a set of runs; every field NaN when n = 0 (std and the
/// confidence interval also when n = 1).
struct MetricStats {
  int n = 0;
  double mean, std, ci95_low, ci95_high, min, p5, p50, p95, max, cvar95;  // std: sample (n − 1)
};

/// Statistics of `values` (non-finite values are dropped). The 95 % interval of the mean is
/// mean ± t(0.975, n − 1) · std / √n.
MetricStats ComputeStats(std::vector<double> values);

/// One group of runs: the same value of every grouping column.
struct GroupStats {
  std::vector<std::string> values;        // of the grouping columns
  int runs = 0;
  int completed = 0;                      // ran to their end: completed, or landed (ground on)
  std::map<std::string, int> statuses;    // runs per status
  std::map<std::string, MetricStats> metrics;        // over the completed runs
  std::map<std::string, MetricStats> not_completed;  // over the part flown by the others
  int rank = 0;                           // 1 = best (see RankGroups)
};

/// A sweep directory's runs grouped for statistics.
struct SweepStats {
  std::string name;
  std::vector<std::string> group_by;      // grouping columns
  std::vector<std::string> metrics;       // metric columns, in summary.csv order
  std::string rank_metric;
  std::vector<GroupStats> groups;         // in order of first appearance (by run id)
  int runs = 0;
};

/// A sweep directory's summary.csv as read (sweep.json for the name and the grid parameters).
struct SummaryTable {
  std::string path;                          // of summary.csv
  std::string name;
  std::vector<std::string> header;
  std::vector<std::string> parameters;       // the columns between run_id and status
  std::vector<std::string> grid_parameters;  // sweep.json's, when it records them
  bool has_grid_parameters = false;
  std::vector<std::string> metrics;          // statistics columns present, in summary.csv order
  std::vector<std::vector<std::string>> rows;
  std::size_t Column(const std::string& column) const;  // header.size() when absent
};

/// Read DIR/summary.csv and DIR/sweep.json. Throws ConfigError naming the file (and line).
SummaryTable ReadSummaryTable(const std::string& dir);

/// Why metric `name` is not among a summary's `known` metrics: UnknownMetricMessage, or, for an
/// estimation metric, that summary.csv has it only when the sweep's runs fly an estimator.
std::string MissingSummaryMetricMessage(const std::string& name, const std::vector<std::string>& known);

/// The default grouping of a sweep: its grid parameters except seeds (a key ending in "seed").
std::vector<std::string> DefaultGroupBy(const std::vector<std::string>& grid_parameters);

/// Read DIR/summary.csv and DIR/sweep.json and compute the statistics. `group_by` empty: the
/// default grouping; `rank_metric` empty: rmse_position_3d_m. Throws ConfigError naming the file (or
/// the option) on an unknown column or an unreadable summary.
SweepStats ComputeSweepStats(const std::string& dir, std::vector<std::string> group_by = {},
                             const std::string& rank_metric = "");

/// Rank the groups (1 = best): more completed runs (as a fraction) first; among equal fractions,
/// the lower mean of the rank metric over the completed runs; a group with no completed run, or
/// without that metric, after all others; ties share a rank. A failed run therefore never makes
/// its group look better.
void RankGroups(std::vector<GroupStats>& groups, const std::string& rank_metric);

/// stats.csv: one row per group and metric (see docs/sweeps.md "Statistics").
std::string StatsCsv(const SweepStats& s);

/// The statistics as JSON, numbers in shortest round-trip form (null when not finite).
std::string StatsJson(const SweepStats& s, const std::vector<std::string>& metrics);

/// Write DIR/stats.csv (atomically) from DIR's summary.csv with the default grouping.
void WriteStatsCsv(const std::string& dir);

/// The Wilcoxon signed-rank test of paired differences d (two-sided), with scipy.stats.wilcoxon's
/// defaults (zero_method "wilcox", no continuity correction, method "auto"): for n ≤ 50 pairs with
/// no zero and no tied |d|, the exact distribution of W+ (p = 2 min(P(W+ ≤ w), P(W+ ≥ w)), 1 at
/// its centre); otherwise the normal approximation with the zeros dropped and the variance
/// corrected for ties, z = (T − n(n+1)/4)/σ, p = 2 Φ(−|z|). T = min(W+, W−).
struct WilcoxonResult {
  double statistic = 0.0;  // T
  double p_value = 0.0;    // NaN when no non-zero difference is left
  bool exact = false;
  int n = 0;               // differences ranked (zeros dropped by the normal approximation)
};
WilcoxonResult WilcoxonSignedRank(const std::vector<double>& d);

/// One metric of two values of a column (typically two controllers) compared on the runs that
/// share every other parameter value (common random numbers: the same seeds and samples).
struct PairedComparison {
  std::vector<std::string> values;  // of the grouping columns
  std::string metric;
  int pairs = 0;                    // runs of A matched by a run of B
  int both_completed = 0;           // pairs in the statistics below
  int a_failed = 0, b_failed = 0;   // pairs where A's (B's) run did not complete, the other's did
  int both_failed = 0;
  MetricStats a, b;                 // over the pairs both completed
  MetricStats difference;           // of A − B over the same pairs (its CI: Student t, paired)
  int a_lower = 0, b_lower = 0;     // pairs where A's (B's) value is the smaller
  WilcoxonResult wilcoxon;          // of the differences
};

struct PairedStats {
  std::string name, column, a, b;
  std::vector<std::string> group_by, pair_by;  // grouping columns; the columns matching runs
  std::vector<PairedComparison> comparisons;   // per group, then per metric
  int unmatched = 0;                            // runs of A or B without a partner
};

/// Compare value `a` with value `b` of `column` in DIR's runs: runs are matched by every other
/// parameter column (a match must be unique), grouped by `group_by` (default: the default
/// grouping without `column`). Throws ConfigError on an unknown column, value or metric, or a run
/// matched twice.
PairedStats ComputePairedStats(const std::string& dir, const std::string& column, const std::string& a,
                               const std::string& b, const std::vector<std::string>& metrics,
                               std::vector<std::string> group_by = {});

/// The comparison as JSON, numbers in shortest round-trip form (null when not finite).
std::string PairedStatsJson(const PairedStats& p);

}  // namespace mambosim
