#pragma once
/// Sweep files: a base scenario and parameters (any dotted config key, or `controller`) as grids
/// and/or seeded random samples; parsing with strict validation and expansion into runs
/// (docs/design.md §9, docs/sweeps.md).
///
/// Expansion order (the run ids): grid blocks in file order; inside a block, the cartesian product
/// with the first-listed parameter varying slowest and the last fastest (nested loops in file
/// order); for each grid point, random samples 0..samples-1. Sample s draws the same parameter
/// values at every grid point (common random numbers), so grid points are compared on equal noise.
/// With no grid the runs are the samples; with no random part they are the grid points.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <mambosim/scenario/config.h>

namespace mambosim {

/// The most runs a sweep may have (docs/sweeps.md; sweep.cpp says why).
inline constexpr int kMaxSweepRuns = 100'000;

/// One swept key with its grid values, each as YAML text (numbers in shortest round-trip form).
struct GridParameter {
  std::string key;                  // dotted config key, or "controller"
  int line = 0;                     // in the sweep file
  std::vector<std::string> values;  // YAML text, as passed to --set (or --controller); a mapping
                                    // "{a: 1, b: 2}" sets key.a and key.b
  int dimension = 0;                // index of its axis in the block's product (a zip shares one)
};

/// One cartesian product; a sweep's grid is the union of its blocks, in file order. Each axis is
/// one parameter, or a `zip:` of parameters stepped in lockstep (lists of equal length).
struct GridBlock {
  int line = 0;
  std::vector<GridParameter> parameters;
  std::vector<std::size_t> dimension_sizes;  // values per axis, in file order
};

enum class Distribution {
  kUniform,  // uniform on [a, b]
  kNormal,   // normal, mean a, standard deviation b
  kInteger,  // uniform integer in [a, b] (both ends included), e.g. sensor.seed
  kChoice    // one of `choices`, each equally likely
};

struct RandomParameter {
  std::string key;
  int line = 0;
  Distribution distribution = Distribution::kUniform;
  double a = 0.0, b = 0.0;
  std::vector<std::string> choices;  // kChoice: YAML text of each value
  /// `{scale: DIST}`: the value is the base scenario's value times a draw of DIST, each
  /// component of a list with its own draw (stream "key[i]").
  bool scale = false;
  std::vector<double> base;          // the base value (one number, or a list's components)
  bool base_is_list = false;
};

/// A parsed sweep file.
struct SweepSpec {
  std::string file;                    // the sweep file, as given
  std::string name;                    // `name:`, default the file stem
  std::string scenario;                // base scenario path (relative to the sweep file, resolved)
  int scenario_line = 0;
  std::string controller;              // fixed controller for every run ("" = the scenario's own)
  int controller_line = 0;
  std::vector<std::pair<std::string, std::string>> overrides;  // fixed key=value for every run
  std::vector<int> override_lines;
  std::vector<GridBlock> grid;
  int samples = 0;                     // random samples per grid point (0 = no random part)
  std::uint64_t seed = 0;
  int random_line = 0;
  std::vector<RandomParameter> random;
};

/// One expanded run: the value of each parameter column (nullopt: not set in this run's block).
struct SweepRun {
  int id = 0;
  std::vector<std::optional<std::string>> values;
};

/// Parse and validate a sweep file. Throws ConfigError naming the file, key and line. The base
/// values of `{scale: ...}` parameters are read from the base scenario (with the fixed controller
/// and overrides), loaded with `search_dirs` for controller names.
SweepSpec LoadSweep(const std::string& path, const std::vector<std::string>& search_dirs = {});

/// Parameter column names: grid keys in order of first appearance, then random keys.
std::vector<std::string> ParameterColumns(const SweepSpec& spec);

/// Every run of the sweep, ids 0..N-1 in the documented order; values follow ParameterColumns.
std::vector<SweepRun> ExpandSweep(const SweepSpec& spec);

/// Value of a random parameter in sample `sample`: a pure function of (seed, sample, key), so it
/// does not depend on the other parameters, the grid or the thread count.
std::string SampleValue(const RandomParameter& p, std::uint64_t seed, int sample);

/// How run `run` loads the base scenario: the controller (fixed, or the `controller` column) and
/// the fixed overrides followed by the run's parameter values.
LoadOptions RunLoadOptions(const SweepSpec& spec, const std::vector<std::string>& columns, const SweepRun& run,
                           const std::vector<std::string>& search_dirs);

/// Fail fast on a typo'd key: load the base scenario once per grid block with the first value of
/// each parameter (uniform: lo, normal: mean, integer: lo, choice: the first). A ConfigError is
/// re-thrown naming the sweep file and the line of the parameter it concerns. Returns the resolved
/// configurations of these probes (ResolvedYaml, concatenated), for SweepFingerprint.
/// `flies_estimator`, when given, is set when a run of the sweep flies an estimator (a probe does,
/// or another value of a grid or choice parameter under `estimator` switches one on): then its
/// summary.csv carries the estimation metrics (SummaryHeader), empty in the rows of runs without one.
std::string CheckSweepParameters(const SweepSpec& spec, const std::vector<std::string>& search_dirs,
                                 bool* flies_estimator = nullptr);

/// Stable hash of what the sweep computes: every run's controller and overrides, and the resolved
/// probe configurations from CheckSweepParameters (so editing the scenario, the vehicle or a
/// controller file changes it). 16 hex digits.
std::string SweepFingerprint(const SweepSpec& spec, const std::vector<SweepRun>& runs,
                             const std::string& resolved_probes);

/// Hash of what every run shares (parameter columns and the resolved probes), without the run
/// list: equal for a sweep whose only change is more random samples, which --resume then extends.
std::string SweepBaseFingerprint(const SweepSpec& spec, const std::string& resolved_probes);

/// Stable 64-bit hash (FNV-1a) of `text` as 16 hex digits: the fingerprints' hash.
std::string HashText(const std::string& text);

/// The numbers at dotted `key` of a resolved configuration (ResolvedYaml text): one number, or
/// the components of a list of numbers (then `*is_list` is set). Empty when the key is absent or
/// holds anything else.
std::vector<double> ResolvedNumbers(const std::string& resolved_yaml, const std::string& key, bool* is_list = nullptr);

}  // namespace mambosim
