#pragma once
/// Tuning (docs/sweeps.md "Tuning"): controller (or any numeric config) parameters chosen by a seeded,
/// derivative-free NLopt optimiser to minimise an objective over the statistics of a sweep's runs;
/// every evaluation is a sweep (lib/mambosim/sweep) flown in parallel, a journal (history.csv) lets an
/// interrupted tune resume, and the best and the initial parameters are compared on held-out
/// random samples.

#include <algorithm>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <mambosim/io/number_format.h>
#include <mambosim/metrics/metric_table.h>

#include <mambosim/sweep/runner.h>
#include <mambosim/sweep/sweep.h>

namespace mambosim {

/// The most evaluations a tune may ask for: each is a sweep.
inline constexpr int kMaxTuneEvaluations = 10'000;

/// One tuned key, searched in [min, max], linearly or on a log scale.
struct TuneParameter {
  std::string key;
  int line = 0;
  double min = 0.0, max = 0.0;
  bool log = false;           // search log(value) uniformly (bounds > 0): weights, gains
  double initial = 0.0;       // the base scenario's value unless `initial:` is given
  std::size_t components = 0; // 0: a number; n > 0: a list of n numbers, all set to the value
  std::optional<double> given_initial;  // `initial:` as given
  int initial_line = 0;
};

/// A tuned key's keys (under parameters.KEY) and their invariants.
template <class A>
void VisitTuneParameter(A& a, TuneParameter& p) {
  a.Number("min", p.min, kAnyNumber, true, {"key's unit", "the search interval's lower end"});
  a.Number("max", p.max, kAnyNumber, true, {"key's unit", "the search interval's upper end"});
  a.Bool("log", p.log, false, {"", "search log(value) uniformly (needs min > 0): weights, gains"});
  a.OptionalNumber("initial", p.given_initial, kAnyNumber,
                   {"key's unit", "the first point; default the base scenario's value (a list's components all equal)"});
  p.initial_line = a.Line("initial");
  if (!(p.min < p.max))
    a.Check(false, "", "expected min < max, got [" + FormatShortestString(p.min) + ", " + FormatShortestString(p.max) + "]");
  else if (p.log && !(p.min > 0.0))
    a.Check(false, "", "log: true needs min > 0, got " + FormatShortestString(p.min));
}

/// Which statistic of the per-run metric the objective takes (lib/mambosim/sweep/stats).
enum class TuneStatistic { kMean, kP50, kP95, kCvar95, kMax };
inline const std::vector<std::pair<const char*, TuneStatistic>> kTuneStatistics = {
    {"mean", TuneStatistic::kMean}, {"p50", TuneStatistic::kP50}, {"p95", TuneStatistic::kP95},
    {"cvar95", TuneStatistic::kCvar95}, {"max", TuneStatistic::kMax}};

/// objective = S({m_i}) + saturation_weight · mean_i(saturation_fraction_i), where m_i is run i's
/// metric if it ran to its end (completed or landed), else failure_value: a run that did not
/// finish can never look better than one that did.
struct TuneObjective {
  std::string metric = "rmse_position_3d_m";
  TuneStatistic statistic = TuneStatistic::kMean;
  double failure_value = 0.0;     // metric units, > 0; required
  double saturation_weight = 0.0; // metric units per unit saturation fraction
};

/// The metrics an objective can take: the summary.csv columns the statistics aggregate.
std::vector<std::string> ObjectiveMetricNames();

template <class A>
void VisitTuneObjective(A& a, TuneObjective& o) {
  a.String("metric", o.metric, false, {"", "the metric, a summary.csv column the statistics aggregate (docs/outputs.md)"});
  if (a.reading()) {
    const std::vector<std::string> names = ObjectiveMetricNames();
    if (std::find(names.begin(), names.end(), o.metric) == names.end())
      a.Check(false, "metric", UnknownMetricMessage(o.metric, names));
  }
  a.Enum("statistic", o.statistic, kTuneStatistics, false, {"", "the statistic S of the metric over the runs"});
  a.Number("failure_value", o.failure_value, kPositive, true,
           {"metric's unit", "the metric value a run that did not finish counts as, e.g. 10 for rmse_position_3d_m in m"});
  a.Number("saturation_weight", o.saturation_weight, kNonNegative, false,
           {"metric's unit", "weight of the runs' mean fraction of steps with a motor saturated"});
}

enum class TuneAlgorithm { kBobyqa, kNelderMead, kSbplx, kCobyla };
inline const std::vector<std::pair<const char*, TuneAlgorithm>> kTuneAlgorithms = {
    {"bobyqa", TuneAlgorithm::kBobyqa}, {"neldermead", TuneAlgorithm::kNelderMead},
    {"sbplx", TuneAlgorithm::kSbplx}, {"cobyla", TuneAlgorithm::kCobyla}};

struct TuneOptimizer {
  TuneAlgorithm algorithm = TuneAlgorithm::kBobyqa;
  int max_evaluations = 0;    // required
  double initial_step = 0.1;  // in the normalised [0, 1] coordinates of every parameter
  double xtol_rel = 1e-4;     // stop when a step changes every normalised coordinate by less (relative)
  std::uint64_t seed = 0;     // nlopt_srand: the run is reproducible for every algorithm
};

/// The optimiser's keys; bobyqa's quadratic model needs `parameters` ≥ 2.
template <class A>
void VisitTuneOptimizer(A& a, TuneOptimizer& o, std::size_t parameters) {
  a.Enum("algorithm", o.algorithm, kTuneAlgorithms, false, {"", "NLopt's derivative-free local optimiser"});
  a.Check(o.algorithm != TuneAlgorithm::kBobyqa || parameters >= 2, "algorithm",
          "bobyqa needs at least 2 parameters (its quadratic model); use neldermead, sbplx or cobyla for one");
  a.Integer("max_evaluations", o.max_evaluations, 1, kMaxTuneEvaluations, true, {"", "the most evaluations, each a sweep"});
  a.Number("initial_step", o.initial_step, Bounds{0.0, 0.5, true, false}, false,
           {"", "the first step, a fraction of each parameter's normalised range"});
  a.Number("xtol_rel", o.xtol_rel, kNonNegative, false,
           {"", "stop when a step changes every normalised coordinate by less (relative)"});
  a.UInt64("seed", o.seed, false, {"", "NLopt's random seed: the tune is reproducible"});
}

/// A parsed tune file.
struct TuneSpec {
  std::string file;
  std::string name;           // `name:`, default the file stem
  std::string description;
  std::string text_hash;      // of the tune file's text (tune.json; resume checks it)
  std::string sweep_file;     // `sweep:`, relative to the tune file (resolved)
  int sweep_line = 0;
  SweepSpec sweep;            // the evaluation runs (the sweep file of `sweep:`)
  std::vector<TuneParameter> parameters;
  TuneObjective objective;
  TuneOptimizer optimizer;
  std::uint64_t held_out_seed = 0;
  int held_out_seed_line = 0;
  int held_out_samples = 0;   // 0: the sweep's random samples
};

/// Every key of a tune file, declared once (docs/sweeps.md "Tuning"); what spans files (the
/// sweep's keys, the base scenario's values) LoadTune checks after.
template <class A>
void VisitTune(A& a, TuneSpec& t) {
  a.String("name", t.name, false, {"", "the tune's name, its --out folder under tunes/; default the file's stem"});
  if (!t.name.empty()) {
    const std::string why = PathNameProblem(t.name);
    a.Check(why.empty(), "name", why);
  }
  a.String("description", t.description, false, {"", "free text"});
  a.Path("sweep", t.sweep_file, true,
         {"", "the sweep file of every evaluation, with a random: block, relative to this file"});
  t.sweep_line = a.Line("sweep");
  a.Section(
      "parameters", t,
      [](auto& s, TuneSpec& spec) {
        s.Keys({"KEY"}, [&](const std::string& key) {
          s.ConfigKey(key);
          TuneParameter p;
          p.key = key;
          p.line = s.Line(key);
          s.Section(key.c_str(), p, [](auto& x, TuneParameter& q) { VisitTuneParameter(x, q); }, true,
                    {"", "a numeric config key (or list of numbers, all set to one value) the sweep leaves alone"});
          spec.parameters.push_back(p);
        });
        s.Check(!spec.parameters.empty(), "", "expected at least one parameter");
      },
      true, {"", "the tuned keys"});
  a.Section("objective", t.objective, [](auto& s, TuneObjective& o) { VisitTuneObjective(s, o); }, true,
            {"", "what is minimised over each evaluation's runs"});
  a.Section(
      "optimizer", t, [](auto& s, TuneSpec& spec) { VisitTuneOptimizer(s, spec.optimizer, spec.parameters.size()); },
      true, {"", "NLopt"});
  a.Section(
      "held_out", t,
      [](auto& s, TuneSpec& spec) {
        s.UInt64("seed", spec.held_out_seed, true, {"", "a random seed other than the sweep's"});
        spec.held_out_seed_line = s.Line("seed");
        s.Integer("samples", spec.held_out_samples, 1, kMaxSweepRuns, false,
                  {"", "random samples the best and the initial parameters are compared on; default the sweep's"});
      },
      true, {"", "the comparison of the best and the initial parameters on other random samples"});
}

/// docs/sweeps.md's "Every key of sweep, tune and baseline files" (Markdown), generated from
/// VisitSweep, VisitTune and VisitBaseline.
std::string StudyFileReference();

/// Parse and validate a tune file and its sweep; probe the base scenario with the initial values.
/// Throws ConfigError naming the file, key and line.
TuneSpec LoadTune(const std::string& path, const std::vector<std::string>& search_dirs = {});

/// A parameter's value at normalised coordinate u ∈ [0, 1], and back.
double ParameterValue(const TuneParameter& p, double u);
double NormalisedCoordinate(const TuneParameter& p, double value);

/// The override text of a value: shortest round-trip number, or a list of n copies.
std::string ParameterText(const TuneParameter& p, double value);

/// One run's contribution to the objective.
struct RunScore {
  bool ran_to_end = false;
  double metric = 0.0;      // NaN if the run has none
  double saturation = 0.0;  // fraction of steps with a motor saturated
};

/// The objective of a set of runs (TuneObjective), and the statistic alone.
struct ObjectiveValue {
  double objective = 0.0;
  double statistic = 0.0;        // S over the runs, failures at failure_value
  double mean_saturation = 0.0;
  int runs = 0, completed = 0;
};
ObjectiveValue EvaluateObjective(const TuneObjective& o, const std::vector<RunScore>& runs);

/// The scores of a sweep directory's runs (its summary.csv).
std::vector<RunScore> ReadRunScores(const std::string& sweep_dir, const std::string& metric);

struct TuneOptions {
  int jobs = 0;                         // worker threads of each evaluation's sweep; 0: all cores
  std::string out_dir;
  bool resume = false;                  // replay the evaluations in out_dir's history.csv
  bool progress = true;                 // one line per evaluation on stderr
  std::vector<std::string> search_dirs;
  const CancellationToken* cancel = nullptr;  // passed to every evaluation's sweep
};

struct TuneEvaluation {
  int index = 0;
  std::vector<double> values;  // one per parameter
  ObjectiveValue value;
  bool replayed = false;       // read from history.csv (--resume), not flown again
};

struct TuneOutcome {
  std::vector<TuneEvaluation> history;
  std::size_t best = 0;               // index into history: the lowest objective (first of ties)
  std::string stop_reason;            // NLopt's
  ObjectiveValue held_out_initial, held_out_best;
  SweepOutcome held_out_initial_sweep, held_out_best_sweep;
};

/// Run the tune into options.out_dir: evals/NNNN/ (one sweep directory per evaluation at values
/// not evaluated before; a revisited point takes the earlier result),
/// history.csv, tune.json, best.yaml, held_out_initial/ and held_out_best/ (sweep directories on
/// the held-out samples). Throws std::runtime_error if out_dir holds another tune, or holds results
/// without --resume; Interrupted once options.cancel is cancelled (finished evaluations are kept).
TuneOutcome RunTune(const TuneSpec& spec, const TuneOptions& options);

}  // namespace mambosim
