// sweep, merge, regress: the batch commands over lib/mambosim/sweep.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "commands.h"
#include <mambosim/io/atomic_file.h>
#include <mambosim/io/text_file.h>
#include <mambosim/sweep/baseline.h>
#include <mambosim/sweep/merge.h>
#include <mambosim/sweep/runner.h>
#include <mambosim/sweep/stats.h>
#include <mambosim/sweep/summary.h>
#include <mambosim/sweep/sweep.h>
#include <mambosim/sweep/thread_pool.h>

namespace mambosim::app {
namespace {
namespace fs = std::filesystem;

std::string StatusCounts(const SweepOutcome& o) {
  std::string s;
  for (const auto& [status, n] : o.statuses) s += fmt::format("{}{} {}", s.empty() ? "" : ", ", n, status);
  return s.empty() ? "no rows" : s;
}

std::string IdList(const std::vector<int>& ids) {
  std::string s;
  for (std::size_t i = 0; i < ids.size() && i < 30; ++i) s += fmt::format("{}{}", i ? ", " : "", ids[i]);
  if (ids.size() > 30) s += fmt::format(", ... ({} in all)", ids.size());
  return s;
}

std::string Num(std::optional<double> v) {
  if (!v) return "—";
  return std::isfinite(*v) ? fmt::format("{:.7g}", *v) : std::string("—");
}

// fmt pads by code points only with a UTF-8 aware width: "—" is 3 bytes, 1 column.
std::string PadLeft(const std::string& s, std::size_t width) {
  std::size_t columns = 0;
  for (unsigned char c : s) columns += (c & 0xC0) != 0x80;
  return std::string(width > columns ? width - columns : 0, ' ') + s;
}

// The regression table: one line per metric, a status line for a run that did not complete.
// With --update the result column says what the update does instead of pass/FAIL.
void PrintRegressTable(const std::vector<BaselineCase>& cases, const std::vector<CaseCheck>& checks, bool update) {
  std::size_t wc = 4, wm = 6;
  for (const auto& c : cases) wc = std::max(wc, c.name.size());
  for (const auto& c : cases)
    for (const auto& m : c.metrics) wm = std::max(wm, m.name.size());
  PrintOutput("{:<{}}  {:<{}}  {:>14}  {:>14}  {:>11}  {:>10}  {}\n", "case", wc, "metric", wm, "baseline", "now",
             "delta", "tolerance", "result");
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const CaseCheck& k = checks[i];
    const bool completed = RanToEnd(k.outcome.status);
    if (!completed) {
      PrintOutput("{:<{}}  {:<{}}  {:>14}  {:>14}  {:>11}  {:>10}  FAIL{} {}\n", cases[i].name, wc, "status", wm,
                 "completed", k.outcome.status, "", "", update ? " (not updated)" : "", k.outcome.message);
    }
    for (std::size_t mi = 0; mi < k.metrics.size(); ++mi) {
      const auto& m = k.metrics[mi];
      const bool one_sided = cases[i].metrics[mi].lower_is_better;
      const std::string delta = m.baseline && std::isfinite(m.now) ? fmt::format("{:+.3g}", m.now - *m.baseline) : "—";
      // A case that did not complete is not written at all (see the status row).
      const char* result = update ? (!completed                                ? "not updated"
                                     : m.baseline && *m.baseline == m.now ? "unchanged"
                                                                          : "updated")
                           : m.improved ? "pass (improved)"
                           : m.pass ? "pass"
                           : m.baseline ? "FAIL"
                                        : "FAIL (no baseline value; run regress --update)";
      const std::string tolerance =
          !m.baseline ? "—" : fmt::format("{}{:.3g}", one_sided ? "≤ +" : "±", m.allowed);
      PrintOutput("{:<{}}  {:<{}}  {}  {}  {}  {}  {}\n", cases[i].name, wc, m.metric, wm, PadLeft(Num(m.baseline), 14),
                 PadLeft(Num(m.now), 14), PadLeft(delta, 11), PadLeft(tolerance, 10), result);
    }
  }
}

// One block per metric: a row per group, ranked, with the not-completed runs' metrics beside.
void PrintStatsTable(const SweepStats& s, const std::vector<std::string>& metrics) {
  auto g4 = [](double v) { return std::isfinite(v) ? fmt::format("{:.4g}", v) : std::string("-"); };
  std::vector<std::size_t> order(s.groups.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return s.groups[a].rank < s.groups[b].rank; });
  std::vector<std::size_t> width;
  for (std::size_t c = 0; c < s.group_by.size(); ++c) {
    std::size_t w = s.group_by[c].size();
    for (const auto& g : s.groups) w = std::max(w, g.values[c].size());
    width.push_back(w);
  }
  PrintOutput("{}: {} runs in {} groups; statistics over the completed runs; ranked by the fraction completed, "
             "then the mean {} (lower is better)\n",
             s.name, s.runs, s.groups.size(), s.rank_metric);
  for (const auto& m : metrics) {
    PrintOutput("\n{}\n{:>4}", m, "rank");
    for (std::size_t c = 0; c < s.group_by.size(); ++c) PrintOutput("  {:<{}}", s.group_by[c], width[c]);
    PrintOutput("  {:>9}", "completed");
    for (const char* h : {"mean", "±95% CI", "std", "min", "p5", "p50", "p95", "max", "CVaR95"}) PrintOutput("  {:>10}", h);
    PrintOutput("  {}\n", "not completed: n, mean");
    for (const std::size_t i : order) {
      const GroupStats& g = s.groups[i];
      const MetricStats& x = g.metrics.at(m);
      PrintOutput("{:>4}", g.rank);
      for (std::size_t c = 0; c < s.group_by.size(); ++c) PrintOutput("  {:<{}}", g.values[c], width[c]);
      PrintOutput("  {:>9}", fmt::format("{}/{}", g.completed, g.runs));
      const double half = x.ci95_high - x.mean;
      for (double v : {x.mean, half, x.std, x.min, x.p5, x.p50, x.p95, x.max, x.cvar95}) PrintOutput("  {:>10}", g4(v));
      const auto nc = g.not_completed.find(m);
      if (nc != g.not_completed.end()) PrintOutput("  {}, {}", g.runs - g.completed, g4(nc->second.mean));
      PrintOutput("\n");
    }
  }
}

void PrintPairedTable(const PairedStats& p) {
  auto g4 = [](double v) { return std::isfinite(v) ? fmt::format("{:.4g}", v) : std::string("-"); };
  fmt::print("{}: {} = {} (A) against {} (B), runs paired by {}; A − B over the pairs where both completed\n"
             "(mean ± 95% CI, Student t on the differences; Wilcoxon signed-rank, two-sided)\n",
             p.name, p.column, p.a, p.b, p.pair_by.empty() ? std::string("nothing") : fmt::format("{}", fmt::join(p.pair_by, ", ")));
  if (p.unmatched) fmt::print("{} runs of A or B have no partner and are left out\n", p.unmatched);
  for (const PairedComparison& c : p.comparisons) {
    fmt::print("\n{}", c.metric);
    for (std::size_t k = 0; k < c.values.size(); ++k) fmt::print("  {}={}", p.group_by[k], c.values[k]);
    const double half = c.difference.ci95_high - c.difference.mean;
    fmt::print("\n  pairs {} (both completed {}, only A failed {}, only B failed {}, both failed {})\n", c.pairs,
               c.both_completed, c.a_failed, c.b_failed, c.both_failed);
    fmt::print("  A mean {}   B mean {}   A − B {} ± {}  [{}, {}]\n", g4(c.a.mean), g4(c.b.mean), g4(c.difference.mean),
               g4(half), g4(c.difference.ci95_low), g4(c.difference.ci95_high));
    fmt::print("  A lower in {} of {} pairs; Wilcoxon T = {}, p = {} ({}, n = {})\n", c.a_lower, c.both_completed,
               g4(c.wilcoxon.statistic), g4(c.wilcoxon.p_value), c.wilcoxon.exact ? "exact" : "normal approximation",
               c.wilcoxon.n);
  }
}

}  // namespace

void AddSweepCommands(CLI::App& app) {
  // ---- sweep ----
  struct SweepArgs {
    std::string file, out, shard;
    int jobs = 0;
    bool resume = false, save_runs = false, quiet = false, dry_run = false;
    double controller_timeout = 0.0;  // s; 0: none
  };
  auto sa = std::make_shared<SweepArgs>();
  CLI::App* sweep = app.add_subcommand("sweep", "Run a parameter sweep (grid and/or seeded random samples) in parallel");
  sweep->add_option("sweep", sa->file, "Sweep YAML file (docs/sweeps.md)")->required();
  sweep->add_option("--jobs,-j", sa->jobs, "Parallel runs (default: all cores); results do not depend on it")
      ->check(CLI::Range(0, kMaxJobs));
  sweep->add_option("--out", sa->out, "Output directory (default sweeps/<name>, or sweeps/<name>-shard-K-of-N)")
      ->check(kNonEmpty);
  sweep->add_option("--shard", sa->shard, "Run only shard K of N (1-based): the run ids with id % N == K-1")
      ->check(kNonEmpty);
  sweep->add_flag("--resume", sa->resume, "Continue the sweep in --out: skip runs already in its journal");
  sweep->add_flag("--save-runs", sa->save_runs, "Also write every run's outputs to DIR/runs/<id>/");
  sweep->add_flag("--quiet", sa->quiet, "No progress on stderr, no summary on stdout");
  sweep->add_flag("--dry-run", sa->dry_run,
                  "Check the sweep file and the parameter keys, list the runs (of the shard); run nothing");
  AddControllerTimeoutOption(sweep, sa->controller_timeout);
  sweep->footer(
      "Writes DIR/summary.csv (one row per run, sorted by run id), DIR/timing.csv (wall times),\n"
      "DIR/journal.csv (crash-safe, one fsync'ed line per finished run) and DIR/sweep.json.\n"
      "Exit codes: 0 all runs completed; 1 some run did not complete (its row says why);\n"
      "2 bad sweep file, bad option or DIR holds another sweep; 4 I/O error (a run's outputs could\n"
      "not be written: status io_error, flown again by --resume; or DIR is in use); 130/143 interrupted.");
  sweep->callback([sa] {
    SweepSpec spec = LoadSweep(sa->file, SearchDirs());
    // As a fixed override of every run (the sweep's fingerprint includes it).
    if (sa->controller_timeout > 0.0) {
      spec.overrides.emplace_back("controller.timeout", fmt::format("{}", sa->controller_timeout));
      spec.override_lines.push_back(0);
    }
    SweepOptions o;
    o.jobs = sa->jobs;
    o.resume = sa->resume;
    o.save_runs = sa->save_runs;
    o.progress = !sa->quiet;
    o.search_dirs = SearchDirs();
    o.cancel = &Interrupts();
    if (!sa->shard.empty()) o.shard = ParseShard(sa->shard);
    if (sa->dry_run) {
      CheckSweepParameters(spec, o.search_dirs);
      const auto columns = ParameterColumns(spec);
      const auto runs = ExpandSweep(spec);
      PrintOutput("{}: {} runs of {}; parameters: {}\n", spec.name, runs.size(), spec.scenario,
                 fmt::join(columns, ", "));
      for (const auto& run : runs) {
        if (!o.shard.Contains(run.id)) continue;
        const LoadOptions lo = RunLoadOptions(spec, columns, run, {});
        PrintOutput("  {:>5}{}", run.id, lo.controller.empty() ? "" : " --controller " + lo.controller);
        for (const auto& ov : lo.overrides) PrintOutput(" --set '{}'", ov);
        PrintOutput("\n");
      }
      return;
    }
    o.out_dir = !sa->out.empty() ? sa->out
                : o.shard.count > 1
                    ? (fs::path("sweeps") / fmt::format("{}-shard-{}-of-{}", spec.name, o.shard.index, o.shard.count)).string()
                    : (fs::path("sweeps") / spec.name).string();
    const SweepOutcome r = RunSweep(spec, o);
    if (!sa->quiet) {
      const std::string shard =
          o.shard.count > 1 ? fmt::format(" (shard {}/{}: {} runs)", o.shard.index, o.shard.count, r.selected) : "";
      PrintOutput("{}: {} runs{}, {} run now, {} already done; {}\n  summary: {}\n", spec.name, r.total, shard, r.ran,
                 r.skipped, StatusCounts(r), r.summary_path);
    }
    ExitCode() = r.statuses.count(kStatusIoError) ? kExitIoError : r.AllCompleted() ? kExitOk : kExitRunFailed;
  });

  // ---- merge ----
  struct MergeArgs {
    std::vector<std::string> dirs;
    std::string out;
  };
  auto ma = std::make_shared<MergeArgs>();
  CLI::App* merge = app.add_subcommand("merge", "Union the shard directories of one sweep into one summary");
  merge->add_option("dirs", ma->dirs, "Shard output directories (each written by sweep --shard K/N)")->required();
  merge->add_option("--out", ma->out, "Merged output directory (an unsharded sweep directory)")
      ->required()
      ->check(kNonEmpty);
  merge->footer(
      "The merged summary.csv is byte-identical to an unsharded run's. Refuses directories of different\n"
      "sweeps (sweep.json fingerprints) and run ids present in two directories; lists missing run ids\n"
      "(sweep --resume --out DIR then runs just those).\n"
      "Exit codes: 0 every run present and completed; 1 runs missing or not completed; 2 mismatched shards,\n"
      "or --out holds another sweep; 4 I/O error or --out in use (docs/cli.md: Exit codes).");
  merge->callback([ma] {
    const SweepOutcome r = MergeSweeps(ma->dirs, ma->out);
    PrintOutput("merged {} directories: {} of {} runs; {}\n  summary: {}\n", ma->dirs.size(), r.rows, r.total,
               StatusCounts(r), r.summary_path);
    if (!r.missing.empty()) PrintDiagnostic("mambosim merge: {} runs missing: {}\n", r.missing.size(), IdList(r.missing));
    ExitCode() = r.AllCompleted() ? kExitOk : kExitRunFailed;
  });

  // ---- stats ----
  struct StatsArgs {
    std::string dir, rank;
    std::vector<std::string> by, metrics, paired;
    std::string paired_by = "controller";
    bool json = false;
  };
  auto st = std::make_shared<StatsArgs>();
  CLI::App* stats = app.add_subcommand("stats", "Statistics of a sweep's runs per group of parameter values");
  stats->add_option("dir", st->dir, "Sweep output directory (its summary.csv and sweep.json)")->required();
  stats->add_option("--by", st->by, "Group by these parameter columns (default: the grid parameters except seeds)")
      ->delimiter(',');
  stats->add_option("--metric", st->metrics, "Metric to show (repeatable; default rmse_position_3d_m, max_position_error_m, saturation_fraction)");
  stats->add_option("--rank", st->rank, "Metric whose mean ranks groups of equal completion (default rmse_position_3d_m)");
  stats->add_flag("--json", st->json, "Print JSON (numbers in shortest round-trip form) instead of the table");
  stats->add_option("--paired", st->paired, "Compare two values A B of --paired-by on runs sharing every other parameter")
      ->expected(2);
  stats->add_option("--paired-by", st->paired_by, "The column --paired compares (default controller)");
  stats->footer(
      "Per group: runs, completed, and per metric over the completed runs n, mean, std, 95% CI of the mean\n"
      "(Student t), min, p5, p50, p95 (linear between order statistics), max, CVaR95 (mean of the worst 5%).\n"
      "Runs that did not complete are reported apart. Groups are ranked by the fraction completed first.\n"
      "sweep and merge write the same statistics for every metric to DIR/stats.csv.\n"
      "--paired A B: per metric (default rmse_position_3d_m) the differences A − B of runs matched by every\n"
      "other parameter (the same seeds and samples: common random numbers), their mean with a 95% CI\n"
      "(Student t) and the Wilcoxon signed-rank p-value (scipy.stats.wilcoxon's defaults: exact for n <= 50\n"
      "without zeros or ties, else the normal approximation with zeros dropped and the tie correction).\n"
      "Exit codes: 0 success; 2 not a sweep directory, unknown --by column or metric.");
  stats->callback([st] {
    if (!st->paired.empty()) {
      std::vector<std::string> metrics = st->metrics;
      if (metrics.empty()) metrics = {"rmse_position_3d_m"};
      const PairedStats p = ComputePairedStats(st->dir, st->paired_by, st->paired[0], st->paired[1], metrics, st->by);
      if (st->json) fmt::print("{}", PairedStatsJson(p));
      else PrintPairedTable(p);
      return;
    }
    const SweepStats s = ComputeSweepStats(st->dir, st->by, st->rank);
    std::vector<std::string> metrics = st->metrics;
    if (metrics.empty()) metrics = {"rmse_position_3d_m", "max_position_error_m", "saturation_fraction"};
    for (const auto& m : metrics)
      if (std::find(s.metrics.begin(), s.metrics.end(), m) == s.metrics.end())
        throw ConfigError("--metric", 0, m, MissingSummaryMetricMessage(m, s.metrics));
    if (st->json) PrintOutput("{}", StatsJson(s, metrics));
    else PrintStatsTable(s, metrics);
  });

  // ---- regress ----
  struct RegressArgs {
    std::vector<std::string> paths;
    bool update = false;
    int jobs = 0;
  };
  auto ra = std::make_shared<RegressArgs>();
  CLI::App* regress = app.add_subcommand("regress", "Re-run stored baseline cases and compare metrics within tolerances");
  regress->add_option("baselines", ra->paths, "Baseline directory (its *.yaml files) or baseline files")->required();
  regress->add_flag("--update", ra->update, "Rewrite the stored values with this build's (tolerances and comments kept)");
  regress->add_option("--jobs,-j", ra->jobs, "Parallel cases (default: all cores)")->check(CLI::Range(0, kMaxJobs));
  regress->footer(
      "A metric passes when |now - value| <= max(abs_tol, rel_tol*|value|) (tests/baselines/README.md).\n"
      "Exit codes: 0 no regression; 1 a metric out of tolerance, a missing value, or a run that did not\n"
      "complete (with --update: a case that did not complete, nothing written for it); 2 bad baseline file.");
  regress->callback([ra] {
    std::vector<BaselineCase> cases;
    for (const auto& f : FindBaselineFiles(ra->paths)) cases.push_back(LoadBaseline(f));
    const std::vector<std::string> search_dirs = SearchDirs();
    // A bad baseline is bad input (exit 2) found before anything runs, not a regression.
    for (const auto& c : cases) CheckBaselineCase(c, search_dirs);
    std::vector<RunOutcome> outcomes(cases.size());
    ParallelFor(cases.size(), ra->jobs, [&](std::size_t i) { outcomes[i] = RunBaselineCase(cases[i], search_dirs, &Interrupts()); });
    std::vector<CaseCheck> checks;
    for (std::size_t i = 0; i < cases.size(); ++i) checks.push_back(CheckBaseline(cases[i], outcomes[i]));
    PrintRegressTable(cases, checks, ra->update);
    int failed = 0;
    if (ra->update) {
      // Every new text first, then the writes: a case that cannot be updated stops the command
      // before any file changed.
      std::vector<std::pair<std::size_t, std::string>> updates;
      for (std::size_t i = 0; i < cases.size(); ++i) {
        if (!RanToEnd(outcomes[i].status)) {
          PrintDiagnostic("mambosim regress: {}: run {} ({}); not updated\n", cases[i].file, outcomes[i].status,
                     outcomes[i].message);
          ++failed;
          continue;
        }
        updates.emplace_back(i, UpdatedBaselineText(ReadInputFile(cases[i].file), cases[i], outcomes[i].report));
      }
      for (const auto& [i, text] : updates) {
        if (text != ReadInputFile(cases[i].file)) ReplaceFileAtomic(cases[i].file, text, Durability::kSyncFileAndDirectory);
        PrintOutput("updated {} ({} metrics)\n", cases[i].file, cases[i].metrics.size());
      }
    } else {
      for (const auto& k : checks) failed += k.pass ? 0 : 1;
      PrintOutput("{} cases: {}\n", cases.size(), failed ? fmt::format("{} regressed", failed) : std::string("no regression"));
    }
    ExitCode() = failed ? kExitRunFailed : kExitOk;
  });
}

}  // namespace mambosim::app
