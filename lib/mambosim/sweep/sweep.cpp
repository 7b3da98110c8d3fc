#include <mambosim/sweep/sweep.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <limits>
#include <set>

#include <fmt/format.h>

#include <mambosim/io/number_format.h>
#include <mambosim/io/yaml.h>
#include <mambosim/io/file_archive.h>

namespace mambosim {
namespace fs = std::filesystem;

namespace {


std::string Join(const std::vector<std::string>& v, const char* sep) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : sep) + x;
  return s;
}

// kMaxSweepRuns, the most runs a sweep may have: every shard expands, fingerprints and lists the
// whole run list (sweep.json holds it, ~190 bytes a run) before its first run. Measured (mambosim sweep, peak
// RSS): 10⁶ runs 1.07 GB and more than 30 s before anything was written; 10⁵ runs 129 MB and a
// 19 MB sweep.json. A larger study is several sweep files.
constexpr long long kMaxRuns = kMaxSweepRuns;
std::string TooManyRuns() {
  return fmt::format("more than {} runs, the most one sweep may have (split the study into several sweeps)", kMaxRuns);
}

/// The bytes of parameter text a sweep may write: the sum, over its runs, of the YAML text of the
/// run's parameter values (each run's values are written into summary.csv, journal.csv and
/// sweep.json's run list, so the three hold about three times this). The largest sweep (10⁵ runs)
/// with 30 numeric parameters of up to 22 bytes each fits; a 100 KB grid value × 1000 samples
/// (100 MB, about 290 MB written) does not.
constexpr double kMaxParameterBytes = 64.0 * 1024 * 1024;

/// The longest YAML text a random parameter's value can have (a number in shortest round-trip form
/// is at most 24 bytes; a scaled list is its components and their separators; a choice its
/// longest value).
double LongestRandomValue(const RandomParameter& p) {
  constexpr double kNumber = 24.0;
  if (p.scale) return p.base_is_list ? 2.0 + static_cast<double>(p.base.size()) * (kNumber + 2.0) : kNumber;
  if (p.distribution != Distribution::kChoice) return kNumber;
  std::size_t longest = 0;
  for (const auto& c : p.choices) longest = std::max(longest, c.size());
  return static_cast<double>(longest);
}

/// kMaxParameterBytes: refused at validation (before any directory is made) naming the
/// parameter that contributes most, with the total.
void CheckParameterBytes(const SweepSpec& spec, long long total_points) {
  const double samples = std::max(spec.samples, 1);
  double total = 0.0, worst = -1.0;
  const std::string* worst_key = nullptr;
  int worst_line = 0;
  auto add = [&](double bytes, const std::string& key, int line) {
    total += bytes;
    if (bytes > worst) {
      worst = bytes;
      worst_key = &key;
      worst_line = line;
    }
  };
  for (const auto& block : spec.grid) {
    double points = 1.0;
    for (const std::size_t n : block.dimension_sizes) points *= static_cast<double>(n);
    // Each of a parameter's values appears at points / (its axis' size) grid points.
    for (const auto& g : block.parameters) {
      double text = 0.0;
      for (const auto& v : g.values) text += static_cast<double>(v.size());
      add(text * points / static_cast<double>(block.dimension_sizes[static_cast<std::size_t>(g.dimension)]) * samples,
          g.key, g.line);
    }
  }
  for (const auto& p : spec.random)
    add(LongestRandomValue(p) * static_cast<double>(total_points) * samples, p.key, p.line);
  if (total > kMaxParameterBytes && worst_key)
    throw ConfigError(spec.file, worst_line, *worst_key,
                      fmt::format("the runs' parameter values add up to {:.1f} MiB of text ({:.1f} MiB from this "
                                  "parameter), written into summary.csv, journal.csv and sweep.json each; at most "
                                  "{:.0f} MiB (fewer runs, or shorter values)",
                                  total / 1048576.0, worst / 1048576.0, kMaxParameterBytes / 1048576.0));
}

// ---- Counter-based random numbers: portable (no std:: distributions, whose output is
// implementation-defined), and a pure function of (seed, sample, key). ----

std::uint64_t SplitMix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

std::uint64_t Fnv1a64(const std::string& s, std::uint64_t h = 0xCBF29CE484222325ULL) {
  for (unsigned char c : s) {
    h ^= c;
    h *= 0x100000001B3ULL;
  }
  return h;
}

class SampleStream {
 public:
  SampleStream(std::uint64_t seed, int sample, const std::string& key) {
    std::uint64_t s = seed;
    s = SplitMix64(s) ^ Fnv1a64(key);
    s = SplitMix64(s) ^ static_cast<std::uint64_t>(sample);
    state_ = SplitMix64(s);
  }
  /// Uniform on [0, 1), 53 random bits.
  double Uniform01() { return static_cast<double>(SplitMix64(state_) >> 11) * 0x1.0p-53; }

 private:
  std::uint64_t state_ = 0;
};

std::string NumberList(const std::vector<double>& v, bool list) {
  if (!list) return FormatShortestString(v.front());
  std::string t = "[";
  for (std::size_t i = 0; i < v.size(); ++i) t += (i ? ", " : "") + FormatShortestString(v[i]);
  return t + "]";
}

std::string FirstValue(const RandomParameter& p) {
  if (p.scale) {
    std::vector<double> v;
    for (double b : p.base) v.push_back(b * p.a);
    return NumberList(v, p.base_is_list);
  }
  switch (p.distribution) {
    case Distribution::kUniform:
    case Distribution::kNormal: return FormatShortestString(p.a);
    case Distribution::kInteger: return fmt::format("{}", static_cast<long long>(p.a));
    case Distribution::kChoice: return p.choices.front();
  }
  return "";
}

}  // namespace

std::string HashText(const std::string& text) { return fmt::format("{:016x}", Fnv1a64(text)); }

std::vector<double> ResolvedNumbers(const std::string& resolved_yaml, const std::string& key, bool* is_list) {
  const yaml::Node root = yaml::ParseDocument(resolved_yaml, "the resolved configuration");
  const yaml::Node* n = &root;
  std::size_t start = 0;
  for (;;) {
    const auto dot = key.find('.', start);
    n = &(*n)[key.substr(start, dot == std::string::npos ? std::string::npos : dot - start)];
    if (!n->IsDefined() || dot == std::string::npos) break;
    start = dot + 1;
  }
  auto number = [](const yaml::Node& x, double& v) { return yaml::ParseFiniteNumber(x, v); };
  std::vector<double> out;
  double v = 0.0;
  if (is_list) *is_list = false;
  if (n->IsSequence() && n->size() > 0) {
    if (is_list) *is_list = true;
    for (const yaml::Node& item : n->items()) {
      if (!number(item, v)) return {};
      out.push_back(v);
    }
  } else if (number(*n, v)) {
    out.push_back(v);
  }
  return out;
}

/// The base value of every `{scale: ...}` parameter, from the base scenario resolved with the
/// fixed controller and overrides (docs/sweeps.md).
void ResolveScaleBases(SweepSpec& spec, const std::vector<std::string>& search_dirs) {
  bool any = false;
  for (const auto& p : spec.random) any = any || p.scale;
  if (!any) return;
  std::string resolved;
  try {
    resolved = ResolvedYaml(LoadScenario(spec.scenario, BaseLoadOptions(spec, search_dirs)).config());
  } catch (const ConfigError& e) {
    throw ConfigError(spec.file, spec.scenario_line, "scenario",
                      fmt::format("loading the base values of the scaled parameters: {}", e.what()));
  }
  for (auto& p : spec.random) {
    if (!p.scale) continue;
    p.base = ResolvedNumbers(resolved, p.key, &p.base_is_list);
    if (p.base.empty())
      throw ConfigError(spec.file, p.line, p.key,
                        fmt::format("scale needs a number or a list of numbers in the base scenario {} (with the "
                                    "sweep's controller and overrides); it has no such key, or another kind of value",
                                    spec.scenario));
  }
}

SweepSpec LoadSweep(const std::string& path, const std::vector<std::string>& search_dirs) {
  yaml::Reader r(path);
  const yaml::Node root = r.LoadFile();
  SweepSpec spec;
  spec.file = path;
  if (!root.IsMap()) r.Fail(root, "", "expected a mapping of keys (scenario, grid, random, ...)");
  FileReader a(r, root, "");
  VisitSweep(a, spec);
  a.Finish();
  if (spec.name.empty()) {
    spec.name = fs::path(path).stem().string();
    if (const std::string why = PathNameProblem(spec.name); !why.empty()) r.Fail(root, "name", "the file name's stem " + why);
  }
  for (const GridBlock& b : spec.grid)
    for (std::size_t i = 0; i < b.parameters.size(); ++i)
      for (std::size_t j = 0; j < i; ++j)
        if (b.parameters[i].key == b.parameters[j].key)
          throw ConfigError(path, b.parameters[i].line, b.parameters[i].key, "set twice in this grid block");

  // A key is set in one place: fixed, grid, or random (a grid key may recur across blocks).
  std::set<std::string> fixed_keys, grid_keys;
  for (const auto& [k, v] : spec.overrides) fixed_keys.insert(k);
  long long total_points = spec.grid.empty() ? 1 : 0;
  for (std::size_t b = 0; b < spec.grid.size(); ++b) {
    long long points = 1;
    for (const auto& g : spec.grid[b].parameters) {
      if (fixed_keys.count(g.key))
        throw ConfigError(path, g.line, g.key, "also set under overrides; set each key in one place");
      grid_keys.insert(g.key);
    }
    for (std::size_t d = 0; d < spec.grid[b].dimension_sizes.size(); ++d) {
      points *= static_cast<long long>(spec.grid[b].dimension_sizes[d]);
      if (points > kMaxRuns) {  // named by the (first) parameter of the axis that crosses the limit
        const auto& params = spec.grid[b].parameters;
        const auto g = std::find_if(params.begin(), params.end(),
                                    [d](const GridParameter& q) { return q.dimension == static_cast<int>(d); });
        throw ConfigError(path, g->line, g->key, TooManyRuns());
      }
    }
    total_points += points;
  }
  std::set<std::string> random_keys;
  for (const auto& p : spec.random) {
    if (fixed_keys.count(p.key) || grid_keys.count(p.key))
      throw ConfigError(path, p.line, p.key, "also set under overrides or grid; set each key in one place");
    random_keys.insert(p.key);
  }
  if (total_points * std::max(spec.samples, 1) > kMaxRuns)
    throw ConfigError(path, spec.random_line, "random.samples", TooManyRuns());
  ResolveScaleBases(spec, search_dirs);
  CheckParameterBytes(spec, total_points);
  return spec;
}

std::vector<std::string> ParameterColumns(const SweepSpec& spec) {
  std::vector<std::string> cols;
  for (const auto& b : spec.grid)
    for (const auto& g : b.parameters)
      if (std::find(cols.begin(), cols.end(), g.key) == cols.end()) cols.push_back(g.key);
  for (const auto& p : spec.random) cols.push_back(p.key);
  return cols;
}

std::string SampleValue(const RandomParameter& p, std::uint64_t seed, int sample) {
  if (p.scale) {  // each component its own stream, the scalar case the key's own
    RandomParameter factor = p;
    factor.scale = false;
    std::vector<double> v;
    for (std::size_t i = 0; i < p.base.size(); ++i) {
      factor.key = p.base_is_list ? fmt::format("{}[{}]", p.key, i) : p.key;
      v.push_back(p.base[i] * std::strtod(SampleValue(factor, seed, sample).c_str(), nullptr));
    }
    return NumberList(v, p.base_is_list);
  }
  SampleStream rng(seed, sample, p.key);
  switch (p.distribution) {
    case Distribution::kUniform: {
      const double v = p.a + (p.b - p.a) * rng.Uniform01();
      return FormatShortestString(std::clamp(v, p.a, p.b));
    }
    case Distribution::kNormal: {
      // Box–Muller; u1 in (0, 1] keeps the logarithm finite.
      const double u1 = 1.0 - rng.Uniform01();
      const double u2 = rng.Uniform01();
      return FormatShortestString(p.a + p.b * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2));
    }
    case Distribution::kInteger: {
      const auto lo = static_cast<long long>(p.a), hi = static_cast<long long>(p.b);
      const double span = static_cast<double>(hi - lo) + 1.0;
      const auto k = static_cast<long long>(std::floor(rng.Uniform01() * span));
      return fmt::format("{}", std::min(hi, lo + k));
    }
    case Distribution::kChoice: {
      const auto n = p.choices.size();
      const auto k = static_cast<std::size_t>(std::floor(rng.Uniform01() * static_cast<double>(n)));
      return p.choices[std::min(k, n - 1)];
    }
  }
  return "";
}

std::vector<SweepRun> ExpandSweep(const SweepSpec& spec) {
  const std::vector<std::string> cols = ParameterColumns(spec);
  auto column = [&](const std::string& key) {
    return static_cast<std::size_t>(std::find(cols.begin(), cols.end(), key) - cols.begin());
  };
  // Random values per sample, computed once (they are shared by every grid point).
  const int samples = std::max(spec.samples, 1);
  std::vector<std::vector<std::string>> drawn(static_cast<std::size_t>(spec.samples));
  for (int s = 0; s < spec.samples; ++s)
    for (const auto& p : spec.random) drawn[static_cast<std::size_t>(s)].push_back(SampleValue(p, spec.seed, s));

  std::vector<SweepRun> runs;
  std::vector<GridBlock> blocks = spec.grid;
  if (blocks.empty()) blocks.emplace_back();
  for (const auto& block : blocks) {
    std::size_t points = 1;
    for (const std::size_t d : block.dimension_sizes) points *= d;
    for (std::size_t point = 0; point < points; ++point) {
      // Mixed-radix digits of `point` over the axes, last axis fastest.
      std::vector<std::size_t> digit(block.dimension_sizes.size());
      std::size_t rest = point;
      for (std::size_t i = digit.size(); i-- > 0;) {
        digit[i] = rest % block.dimension_sizes[i];
        rest /= block.dimension_sizes[i];
      }
      std::vector<std::optional<std::string>> values(cols.size());
      for (const auto& g : block.parameters)
        values[column(g.key)] = g.values[digit[static_cast<std::size_t>(g.dimension)]];
      for (int s = 0; s < samples; ++s) {
        SweepRun run;
        run.id = static_cast<int>(runs.size());
        run.values = values;
        if (spec.samples > 0)
          for (std::size_t i = 0; i < spec.random.size(); ++i)
            run.values[column(spec.random[i].key)] = drawn[static_cast<std::size_t>(s)][i];
        runs.push_back(std::move(run));
      }
    }
  }
  return runs;
}

namespace {
/// key=value, or for a mapping value ("{a: 1, b: {c: 2}}", as ValueText writes it) one override
/// per leaf: key.a=1, key.b.c=2.
void AppendOverrides(const std::string& key, const std::string& value, std::vector<std::string>& out) {
  if (value.empty() || value.front() != '{') {
    out.push_back(key + "=" + value);
    return;
  }
  const std::function<void(const std::string&, const yaml::Node&)> walk = [&](const std::string& k, const yaml::Node& n) {
    if (!n.IsMap()) {
      out.push_back(k + "=" + yaml::FlowText(n));
      return;
    }
    for (const auto& e : n.entries()) walk(k + "." + e.key.Scalar(), e.value);
  };
  walk(key, yaml::ParseDocument(value, "--set " + key, key));
}
}  // namespace

LoadOptions RunLoadOptions(const SweepSpec& spec, const std::vector<std::string>& columns, const SweepRun& run,
                           const std::vector<std::string>& search_dirs) {
  LoadOptions lo = BaseLoadOptions(spec, search_dirs);
  for (std::size_t i = 0; i < columns.size() && i < run.values.size(); ++i) {
    if (!run.values[i]) continue;
    if (columns[i] == "controller") lo.controller = *run.values[i];
    else AppendOverrides(columns[i], *run.values[i], lo.overrides);
  }
  return lo;
}

std::string CheckSweepParameters(const SweepSpec& spec, const std::vector<std::string>& search_dirs,
                                 bool* flies_estimator) {
  const std::vector<std::string> cols = ParameterColumns(spec);
  auto column = [&cols](const std::string& key) {
    return static_cast<std::size_t>(std::find(cols.begin(), cols.end(), key) - cols.begin());
  };
  auto estimated = [](const ScenarioConfig& c) { return c.sim.sensing.estimator.type != EstimatorType::kTruth; };
  if (flies_estimator) *flies_estimator = false;
  std::string resolved;
  std::vector<GridBlock> blocks = spec.grid;
  if (blocks.empty()) blocks.emplace_back();
  for (const auto& block : blocks) {
    SweepRun probe;
    probe.values.resize(cols.size());
    std::vector<SetEntry> entries;  // what set each key of this probe
    for (const auto& g : block.parameters) {
      probe.values[column(g.key)] = g.values.front();
      entries.push_back({g.key, g.line, g.key});
    }
    for (const auto& p : spec.random) {
      probe.values[column(p.key)] = FirstValue(p);
      entries.push_back({p.key, p.line, p.key});
    }
    for (std::size_t i = 0; i < spec.overrides.size(); ++i)
      entries.push_back({spec.overrides[i].first, spec.override_lines[i], spec.overrides[i].first});
    const LoadOptions lo = RunLoadOptions(spec, cols, probe, search_dirs);
    try {
      const Scenario loaded = LoadScenario(spec.scenario, lo);
      resolved += ResolvedYaml(loaded.config());
      if (flies_estimator && estimated(loaded.config())) *flies_estimator = true;
    } catch (const ConfigError& e) {
      throw BlameEntry(spec.file, spec, lo, entries, e, "rejected by the base scenario");
    }
    // The probe flies each parameter's first value. A key under `estimator` may switch the
    // estimator on at another of its values (a grid value, a choice): those are probed too (not
    // part of the fingerprint; a value the scenario rejects is that run's config_error).
    if (!flies_estimator || *flies_estimator) continue;
    auto under_estimator = [](const std::string& key) { return key == "estimator" || key.rfind("estimator.", 0) == 0; };
    auto try_value = [&](const std::string& key, const std::string& value) {
      SweepRun other = probe;
      other.values[column(key)] = value;
      try {
        if (estimated(LoadScenario(spec.scenario, RunLoadOptions(spec, cols, other, search_dirs)).config()))
          *flies_estimator = true;
      } catch (const ConfigError&) {
      }
    };
    for (const auto& g : block.parameters)
      if (under_estimator(g.key))
        for (std::size_t v = 1; v < g.values.size() && !*flies_estimator; ++v) try_value(g.key, g.values[v]);
    for (const auto& p : spec.random)
      if (under_estimator(p.key) && p.distribution == Distribution::kChoice)
        for (std::size_t v = 1; v < p.choices.size() && !*flies_estimator; ++v) try_value(p.key, p.choices[v]);
  }
  return resolved;
}

std::string SweepBaseFingerprint(const SweepSpec& spec, const std::string& resolved_probes) {
  const std::string text = "mambosim sweep base v1\n" + Join(ParameterColumns(spec), "\x1f") + "\n" + resolved_probes;
  return HashText(text);
}

std::string SweepFingerprint(const SweepSpec& spec, const std::vector<SweepRun>& runs,
                             const std::string& resolved_probes) {
  const std::vector<std::string> cols = ParameterColumns(spec);
  std::string text = "mambosim sweep v1\n" + Join(cols, "\x1f") + "\n";
  for (const auto& run : runs) {
    const LoadOptions lo = RunLoadOptions(spec, cols, run, {});
    text += fmt::format("{}\t{}\t{}\n", run.id, lo.controller, Join(lo.overrides, "\x1f"));
  }
  text += resolved_probes;
  return HashText(text);
}

}  // namespace mambosim
