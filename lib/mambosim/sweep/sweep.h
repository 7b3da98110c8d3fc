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

#include <mambosim/io/number_format.h>
#include <mambosim/scenario/config.h>
#include <mambosim/schema/archive.h>
#include <mambosim/sweep/run_setup.h>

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

/// One grid block's keys: config keys (or controller) with their lists of values, each an axis of
/// the block's product, and `zip:`, a mapping of them stepped in lockstep (one axis).
template <class A>
void VisitGridBlock(A& a, GridBlock& b) {
  b.line = a.Line("");
  const auto parameter = [&b](auto& s, const std::string& key) {
    s.ConfigKey(key);
    GridParameter g;
    g.key = key;
    g.line = s.Line(key);
    g.dimension = static_cast<int>(b.dimension_sizes.size());
    s.Values(key.c_str(), g.values, true,
             {"", "a config key (or controller) and its values, YAML as --set takes them (a mapping sets keys below it)"});
    return g;
  };
  a.Keys({"KEY", "zip"}, [&](const std::string& key) {
    if (key != "zip") {
      GridParameter g = parameter(a, key);
      b.dimension_sizes.push_back(g.values.size());
      b.parameters.push_back(std::move(g));
      return;
    }
    a.Section(
        "zip", b,
        [&](auto& z, GridBlock&) {
          std::size_t size = 0;
          z.Keys({"KEY"}, [&](const std::string& zk) {
            GridParameter g = parameter(z, zk);
            if (size && g.values.size() != size)
              z.Check(false, zk.c_str(),
                      "zip lists must have equal lengths: " + std::to_string(g.values.size()) +
                          " values, the first list has " + std::to_string(size));
            size = g.values.size();
            b.parameters.push_back(std::move(g));
          });
          z.Check(size > 0, "", "expected a mapping of parameters with lists of equal length");
          b.dimension_sizes.push_back(size);
        },
        false, {"", "parameters stepped in lockstep, lists of equal length: one axis"});
  });
  a.Check(!b.parameters.empty(), "", "expected at least one parameter");
}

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

/// A random parameter's distribution: exactly one of its keys (`factor`: the factor of a scale,
/// uniform or normal).
template <class A>
void VisitDistribution(A& a, RandomParameter& p, bool factor = false) {
  std::vector<double> uniform, normal;
  std::vector<long long> integer;
  a.Numbers("uniform", uniform, {kAnyNumber, kAnyNumber}, false, {"", "uniform on [lo, hi]"});
  a.Numbers("normal", normal, {kAnyNumber, kNonNegative}, false, {"", "normal, [mean, standard deviation]"});
  int given = !uniform.empty() + !normal.empty();
  if (!factor) {
    constexpr long long kExact = 1LL << 53;  // integers a double holds exactly
    a.Integers("integer", integer, 2, -kExact, kExact, false,
               {"", "a uniform integer in [lo, hi], both ends included (e.g. sensor.seed)"});
    a.Values("choice", p.choices, false, {"", "one of the values, each equally likely"});
    given += !integer.empty() + !p.choices.empty();
    if (a.Visits("scale", p.scale)) {
      ++given;
      p.scale = true;
      a.Section("scale", p, [](auto& f, RandomParameter& q) { VisitDistribution(f, q, true); }, false,
                {"", "the base scenario's value times a factor drawn from {uniform: [lo, hi]} or {normal: [mean, std]}; "
                     "each component of a list its own draw"});
    }
  }
  a.Check(given == 1, "",
          factor ? "expected {uniform: [lo, hi]} or {normal: [mean, std]} of the factor"
                 : "expected exactly one of {uniform: [lo, hi]}, {normal: [mean, std]}, {integer: [lo, hi]}, "
                   "{choice: [values...]}, {scale: {uniform|normal: [...]}}");
  const auto interval = [&a, &p](const char* key, Distribution d, double lo, double hi) {
    p.distribution = d;
    p.a = lo;
    p.b = hi;
    if (d != Distribution::kNormal && lo > hi)
      a.Check(false, key, "expected lo ≤ hi, got [" + FormatShortestString(lo) + ", " + FormatShortestString(hi) + "]");
  };
  if (!uniform.empty()) interval("uniform", Distribution::kUniform, uniform[0], uniform[1]);
  else if (!normal.empty()) interval("normal", Distribution::kNormal, normal[0], normal[1]);
  else if (!integer.empty())
    interval("integer", Distribution::kInteger, static_cast<double>(integer[0]), static_cast<double>(integer[1]));
  else if (!p.choices.empty()) p.distribution = Distribution::kChoice;
}

/// A parsed sweep file: the base of every run (RunSetup: scenario, controller, overrides), the
/// grid and the random part.
struct SweepSpec : RunSetup {
  std::string file;                    // the sweep file, as given
  std::string name;                    // `name:`, default the file stem
  std::string description;
  std::vector<GridBlock> grid;
  int samples = 0;                     // random samples per grid point (0 = no random part)
  std::uint64_t seed = 0;
  int random_line = 0;
  std::vector<RandomParameter> random;
};

/// The `random:` section's keys.
template <class A>
void VisitRandom(A& a, SweepSpec& s) {
  a.Integer("samples", s.samples, 1, kMaxSweepRuns, true, {"", "random samples per grid point"});
  a.UInt64("seed", s.seed, true, {"", "random samples are reproducible from it"});
  a.Section(
      "parameters", s,
      [](auto& ps, SweepSpec& spec) {
        ps.Keys({"KEY"}, [&](const std::string& key) {
          ps.ConfigKey(key);
          RandomParameter p;
          p.key = key;
          p.line = ps.Line(key);
          ps.Section(key.c_str(), p, [](auto& d, RandomParameter& q) { VisitDistribution(d, q); }, true,
                     {"", "a config key and its distribution"});
          spec.random.push_back(std::move(p));
        });
        ps.Check(!spec.random.empty(), "", "expected at least one parameter");
      },
      true, {"", "the sampled keys: sample s draws the same values at every grid point"});
}

/// Every key of a sweep file, declared once (docs/sweeps.md); what spans sections (a key set in
/// one place, the number of runs, the scaled parameters' base values) LoadSweep checks after.
template <class A>
void VisitSweep(A& a, SweepSpec& s) {
  a.String("name", s.name, false, {"", "the sweep's name, its --out folder under sweeps/; default the file's stem"});
  if (!s.name.empty()) {
    const std::string why = PathNameProblem(s.name);
    a.Check(why.empty(), "name", why);
  }
  a.String("description", s.description, false, {"", "free text"});
  VisitRunSetup(a, s, "the base scenario, relative to this file");
  a.Sections("grid", s.grid, [](auto& g, GridBlock& b) { VisitGridBlock(g, b); }, false,
             {"", "a cartesian product of parameters, or a list of them (their union, in order)"});
  if (a.Visits("random", s.samples > 0)) {
    s.random_line = a.Line("random");
    a.Section("random", s, [](auto& r, SweepSpec& x) { VisitRandom(r, x); }, false,
              {"", "seeded random samples, at every grid point"});
  }
  a.Check(!s.grid.empty() || s.samples > 0, "grid", "a sweep needs a grid and/or random samples");
}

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
