#pragma once
/// Tuning (docs/sweeps.md "Tuning"): controller (or any numeric config) parameters chosen by a seeded,
/// derivative-free NLopt optimiser to minimise an objective over the statistics of a sweep's runs;
/// every evaluation is a sweep (lib/mambosim/sweep) flown in parallel, a journal (history.csv) lets an
/// interrupted tune resume, and the best and the initial parameters are compared on held-out
/// random samples.

#include <cstdint>
#include <string>
#include <vector>

#include <mambosim/sweep/runner.h>
#include <mambosim/sweep/sweep.h>

namespace mambosim {

/// One tuned key, searched in [min, max], linearly or on a log scale.
struct TuneParameter {
  std::string key;
  int line = 0;
  double min = 0.0, max = 0.0;
  bool log = false;           // search log(value) uniformly (bounds > 0): weights, gains
  double initial = 0.0;       // the base scenario's value unless `initial:` is given
  std::size_t components = 0; // 0: a number; n > 0: a list of n numbers, all set to the value
};

/// Which statistic of the per-run metric the objective takes (lib/mambosim/sweep/stats).
enum class TuneStatistic { kMean, kP50, kP95, kCvar95, kMax };

/// objective = S({m_i}) + saturation_weight · mean_i(saturation_fraction_i), where m_i is run i's
/// metric if it ran to its end (completed or landed), else failure_value: a run that did not
/// finish can never look better than one that did.
struct TuneObjective {
  std::string metric = "rmse_position_3d_m";
  TuneStatistic statistic = TuneStatistic::kMean;
  double failure_value = 0.0;     // metric units, > 0; required
  double saturation_weight = 0.0; // metric units per unit saturation fraction
};

enum class TuneAlgorithm { kBobyqa, kNelderMead, kSbplx, kCobyla };

struct TuneOptimizer {
  TuneAlgorithm algorithm = TuneAlgorithm::kBobyqa;
  int max_evaluations = 0;    // required
  double initial_step = 0.1;  // in the normalised [0, 1] coordinates of every parameter
  double xtol_rel = 1e-4;     // stop when a step changes every normalised coordinate by less (relative)
  std::uint64_t seed = 0;     // nlopt_srand: the run is reproducible for every algorithm
};

/// A parsed tune file.
struct TuneSpec {
  std::string file;
  std::string name;           // `name:`, default the file stem
  std::string text_hash;      // of the tune file's text (tune.json; resume checks it)
  SweepSpec sweep;            // the evaluation runs (the sweep file of `sweep:`)
  std::vector<TuneParameter> parameters;
  TuneObjective objective;
  TuneOptimizer optimizer;
  std::uint64_t held_out_seed = 0;
  int held_out_samples = 0;
};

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
