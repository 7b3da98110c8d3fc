#pragma once
/// Regression baselines (tests/baselines/*.yaml, one case per file): a scenario, a controller,
/// optional overrides, and per metric a stored value with a tolerance. `mambosim regress` re-runs
/// each case and compares; --update rewrites the stored values in place (docs/design.md §9).
///
/// A metric passes when its run completed and |now − value| ≤ max(abs_tol, rel_tol·|value|)
/// (either tolerance may be omitted, not both); with `lower_is_better: true` when
/// now − value ≤ max(abs_tol, rel_tol·|value|), an improvement beyond the tolerance being reported. A value that is missing or null fails until
/// --update fills it in.

#include <optional>
#include <string>
#include <vector>

#include <mambosim/metrics/metric_table.h>
#include <mambosim/sweep/run_setup.h>
#include <mambosim/sweep/summary.h>

namespace mambosim {

struct BaselineMetric {
  std::string name;               // a metric of the table (MetricTable())
  int line = 0;
  std::optional<double> value;    // nullopt: not recorded yet
  std::optional<double> abs_tol;  // in the metric's unit
  std::optional<double> rel_tol;  // fraction of |value|
  bool lower_is_better = false;   // one-sided: any decrease passes (reported as an improvement)
  /// The largest |now − value| that passes.
  double Allowed() const;
};

/// One metric's keys (under metrics.NAME) and its invariant.
template <class A>
void VisitBaselineMetric(A& a, BaselineMetric& m) {
  a.OptionalNumber("value", m.value, kAnyNumber,
                   {"metric's unit", "the stored value; null (or no key) until regress --update records it"});
  a.OptionalNumber("abs_tol", m.abs_tol, kNonNegative, {"metric's unit", "the largest |now − value| that passes"});
  a.OptionalNumber("rel_tol", m.rel_tol, kNonNegative, {"", "the largest |now − value| / |value| that passes"});
  a.Bool("lower_is_better", m.lower_is_better, false,
         {"", "one-sided: any decrease passes, one beyond the tolerance reported as an improvement"});
  a.Check(m.abs_tol || m.rel_tol, "", "expected abs_tol and/or rel_tol");
}

/// A regression case: its scenario, controller and overrides (RunSetup) and the metrics it checks.
struct BaselineCase : RunSetup {
  std::string file;         // the baseline file
  std::string name;         // file stem
  std::string description;
  std::vector<BaselineMetric> metrics;
};

/// Every key of a baseline file, declared once (docs/sweeps.md "Regression baselines").
template <class A>
void VisitBaseline(A& a, BaselineCase& c) {
  a.String("description", c.description, false, {"", "what the case guards"});
  VisitRunSetup(a, c, "the scenario, relative to this file");
  a.Section(
      "metrics", c,
      [](auto& m, BaselineCase& bc) {
        m.Keys({"METRIC"}, [&](const std::string& name) {
          if (m.reading() && !FindMetric(name)) {  // not read further: its keys would be judged first
            m.Visits(name.c_str(), false);
            return m.Check(false, name.c_str(), UnknownMetricMessage(name, MetricNames()));
          }
          BaselineMetric bm;
          bm.name = name;
          bm.line = m.Line(name);
          m.Section(name.c_str(), bm, [](auto& s, BaselineMetric& x) { VisitBaselineMetric(s, x); }, true,
                    {"", "a metric of docs/outputs.md, by name"});
          bc.metrics.push_back(bm);
        });
        m.Check(!bc.metrics.empty(), "", "expected at least one metric");
      },
      true, {"", "the metrics the case checks"});
}

/// Parse one baseline file strictly (ConfigError with file, key, line). Anchors and aliases are
/// refused: --update rewrites each value in place.
BaselineCase LoadBaseline(const std::string& path);

/// Load the case's scenario with its controller and overrides, as the run will, so a bad
/// baseline (an unknown key, an unknown controller, a rejected value) is a ConfigError naming the
/// baseline file and the line of the entry, before anything runs: not a regression.
void CheckBaselineCase(const BaselineCase& c, const std::vector<std::string>& search_dirs);

/// The baseline files named by `paths`: a file as is, a directory's *.yaml files sorted by name.
std::vector<std::string> FindBaselineFiles(const std::vector<std::string>& paths);

struct MetricCheck {
  std::string metric;
  std::optional<double> baseline;
  double now = 0.0;          // NaN when the run produced no report
  double allowed = 0.0;
  bool pass = false;
  bool improved = false;     // lower_is_better and now < value − allowed
};

struct CaseCheck {
  RunOutcome outcome;
  std::vector<MetricCheck> metrics;
  bool pass = false;          // completed and every metric passes
};

/// Compare a case's run against its stored values.
CaseCheck CheckBaseline(const BaselineCase& c, const RunOutcome& outcome);

/// Run a case (LoadOptions from the case; `search_dirs` for --controller NAME); a cancelled
/// `cancel` stops it with Interrupted.
RunOutcome RunBaselineCase(const BaselineCase& c, const std::vector<std::string>& search_dirs,
                           const CancellationToken* cancel = nullptr);

/// `text` (the baseline file) with each metric's value replaced by the run's, everything else
/// (comments, tolerances, layout) kept. A missing value key is inserted.
std::string UpdatedBaselineText(const std::string& text, const BaselineCase& c, const RunReport& report);

/// Rewrite the case's file with the run's values (atomically). The run must have completed.
void UpdateBaseline(const BaselineCase& c, const RunReport& report);

}  // namespace mambosim
