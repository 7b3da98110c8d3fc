#include <mambosim/tune/tune.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <functional>
#include <filesystem>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <nlopt.h>

#include <mambosim/io/console.h>
#include <mambosim/io/atomic_file.h>
#include <mambosim/scenario/config.h>
#include <mambosim/io/dir_lock.h>
#include <mambosim/io/io_error.h>
#include <mambosim/io/number_format.h>
#include <mambosim/io/json_file.h>
#include <mambosim/io/text_file.h>
#include <mambosim/io/yaml.h>
#include <mambosim/io/file_archive.h>
#include <mambosim/sweep/stats.h>
#include <mambosim/sweep/summary.h>

namespace mambosim {
namespace fs = std::filesystem;

namespace {

std::string Join(const std::vector<std::string>& v, const char* sep) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : sep) + x;
  return s;
}

constexpr const char* kFormat = "mambosim-tune 1";

template <class E>
const char* NameOf(E value, const std::vector<std::pair<const char*, E>>& names) {
  for (const auto& [name, v] : names)
    if (v == value) return name;
  return "?";
}

nlopt_algorithm NloptAlgorithm(TuneAlgorithm a) {
  switch (a) {
    case TuneAlgorithm::kBobyqa: return NLOPT_LN_BOBYQA;
    case TuneAlgorithm::kNelderMead: return NLOPT_LN_NELDERMEAD;
    case TuneAlgorithm::kSbplx: return NLOPT_LN_SBPLX;
    case TuneAlgorithm::kCobyla: return NLOPT_LN_COBYLA;
  }
  return NLOPT_LN_BOBYQA;
}

std::string StopReason(nlopt_result r) {
  switch (r) {
    case NLOPT_SUCCESS: return "success";
    case NLOPT_STOPVAL_REACHED: return "stopval reached";
    case NLOPT_FTOL_REACHED: return "ftol reached";
    case NLOPT_XTOL_REACHED: return "xtol_rel reached";
    case NLOPT_MAXEVAL_REACHED: return "max_evaluations reached";
    case NLOPT_MAXTIME_REACHED: return "maxtime reached";
    case NLOPT_ROUNDOFF_LIMITED: return "roundoff limited (the best point found is kept)";
    default: return fmt::format("NLopt error {}", static_cast<int>(r));
  }
}

/// The sweep of one candidate: the tune's sweep with the parameters' values as fixed overrides
/// (after the sweep's own, so they are what the runs fly).
SweepSpec CandidateSweep(const TuneSpec& spec, const std::vector<double>& values, const std::string& name) {
  SweepSpec s = spec.sweep;
  s.name = name;
  for (std::size_t i = 0; i < spec.parameters.size(); ++i) {
    s.overrides.emplace_back(spec.parameters[i].key, ParameterText(spec.parameters[i], values[i]));
    s.override_lines.push_back(spec.parameters[i].line);
  }
  return s;
}

std::string Num(double v) { return std::isfinite(v) ? FormatShortestString(v) : std::string(); }

bool ParseDouble(const std::string& s, double& v) {
  if (s.empty()) return false;
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size();
}

std::vector<std::string> HistoryHeader(const TuneSpec& spec) {
  std::vector<std::string> h{"evaluation"};
  for (const auto& p : spec.parameters) h.push_back(p.key);
  for (const char* c : {"objective", "statistic", "mean_saturation_fraction", "runs", "completed", "best_objective"})
    h.emplace_back(c);
  return h;
}

std::string HistoryRow(const TuneSpec& spec, const TuneEvaluation& e, double best) {
  std::vector<std::string> f{std::to_string(e.index)};
  for (std::size_t i = 0; i < spec.parameters.size(); ++i) f.push_back(Num(e.values[i]));
  for (double v : {e.value.objective, e.value.statistic, e.value.mean_saturation}) f.push_back(Num(v));
  f.push_back(std::to_string(e.value.runs));
  f.push_back(std::to_string(e.value.completed));
  f.push_back(Num(best));
  return CsvLine(f);
}

/// The evaluations already in history.csv (for --resume), by index.
std::map<int, TuneEvaluation> ReadHistory(const std::string& path, const TuneSpec& spec) {
  std::map<int, TuneEvaluation> out;
  if (!PathPresent(path)) return out;
  const std::string text = ReadInputFile(path);
  const std::vector<std::string> header = HistoryHeader(spec);
  std::vector<std::string> f;
  std::size_t pos = 0;
  int line_no = 0;
  while (pos < text.size()) {
    const std::size_t nl = text.find('\n', pos);
    if (nl == std::string::npos) break;  // a cut last line: that evaluation is flown again
    const std::string line = text.substr(pos, nl - pos);
    pos = nl + 1;
    if (++line_no == 1) {
      if (!SplitCsvLine(line, f) || f != header)
        throw std::runtime_error(fmt::format("{}: its header is not this tune's ({})", path, CsvLine(header)));
      continue;
    }
    if (!SplitCsvLine(line, f) || f.size() != header.size())
      throw std::runtime_error(fmt::format("{}:{}: malformed row", path, line_no));
    TuneEvaluation e;
    e.index = std::atoi(f[0].c_str());
    const std::size_t n = spec.parameters.size();
    e.values.resize(n);
    bool ok = true;
    for (std::size_t i = 0; i < n; ++i) ok = ok && ParseDouble(f[1 + i], e.values[i]);
    ok = ok && ParseDouble(f[1 + n], e.value.objective) && ParseDouble(f[2 + n], e.value.statistic) &&
         ParseDouble(f[3 + n], e.value.mean_saturation);
    e.value.runs = std::atoi(f[4 + n].c_str());
    e.value.completed = std::atoi(f[5 + n].c_str());
    if (!ok) throw std::runtime_error(fmt::format("{}:{}: malformed row", path, line_no));
    e.replayed = true;
    out[e.index] = e;
  }
  return out;
}

std::string BestYaml(const TuneSpec& spec, const TuneOutcome& o) {
  const TuneEvaluation& b = o.history[o.best];
  std::string set_args;
  for (std::size_t i = 0; i < spec.parameters.size(); ++i)
    set_args += fmt::format(" --set '{}={}'", spec.parameters[i].key, ParameterText(spec.parameters[i], b.values[i]));
  std::string s = fmt::format(
      "# The best parameters of tune {} ({}): evaluation {} of {}, objective {} (initial {}).\n"
      "# Held-out samples (seed {}): objective {} (initial {}).\n"
      "# Use as a sweep file's overrides: block, or on the command line:\n"
      "#  {}\n",
      spec.name, spec.file, b.index, o.history.size(), Num(b.value.objective), Num(o.history.front().value.objective),
      spec.held_out_seed, Num(o.held_out_best.objective), Num(o.held_out_initial.objective), set_args);
  for (std::size_t i = 0; i < spec.parameters.size(); ++i)
    s += fmt::format("{}: {}\n", spec.parameters[i].key, ParameterText(spec.parameters[i], b.values[i]));
  return s;
}

nlohmann::ordered_json ObjectiveJson(const ObjectiveValue& v) {
  return {{"objective", v.objective}, {"statistic", v.statistic}, {"mean_saturation_fraction", v.mean_saturation},
          {"runs", v.runs}, {"completed", v.completed}};
}

}  // namespace

double ParameterValue(const TuneParameter& p, double u) {
  u = std::clamp(u, 0.0, 1.0);
  if (u == 0.0) return p.min;
  if (u == 1.0) return p.max;
  if (p.log) return std::exp(std::log(p.min) + u * (std::log(p.max) - std::log(p.min)));
  return p.min + u * (p.max - p.min);
}

double NormalisedCoordinate(const TuneParameter& p, double value) {
  if (p.log) return (std::log(value) - std::log(p.min)) / (std::log(p.max) - std::log(p.min));
  return (value - p.min) / (p.max - p.min);
}

std::string ParameterText(const TuneParameter& p, double value) {
  const std::string v = FormatShortestString(value);
  if (p.components == 0) return v;
  std::vector<std::string> items(p.components, v);
  return "[" + Join(items, ", ") + "]";
}

ObjectiveValue EvaluateObjective(const TuneObjective& o, const std::vector<RunScore>& runs) {
  ObjectiveValue v;
  std::vector<double> m;
  double saturation = 0.0;
  for (const RunScore& r : runs) {
    ++v.runs;
    const bool counts = r.ran_to_end && std::isfinite(r.metric);
    v.completed += r.ran_to_end ? 1 : 0;
    m.push_back(counts ? r.metric : o.failure_value);
    saturation += std::isfinite(r.saturation) ? r.saturation : 1.0;
  }
  if (runs.empty()) {
    v.objective = v.statistic = o.failure_value;
    return v;
  }
  const MetricStats s = ComputeStats(m);
  switch (o.statistic) {
    case TuneStatistic::kMean: v.statistic = s.mean; break;
    case TuneStatistic::kP50: v.statistic = s.p50; break;
    case TuneStatistic::kP95: v.statistic = s.p95; break;
    case TuneStatistic::kCvar95: v.statistic = s.cvar95; break;
    case TuneStatistic::kMax: v.statistic = s.max; break;
  }
  v.mean_saturation = saturation / static_cast<double>(runs.size());
  v.objective = v.statistic + o.saturation_weight * v.mean_saturation;
  return v;
}

std::vector<RunScore> ReadRunScores(const std::string& sweep_dir, const std::string& metric) {
  const std::string path = (fs::path(sweep_dir) / "summary.csv").string();
  const std::string text = ReadInputFile(path);
  std::vector<RunScore> out;
  std::vector<std::string> header, f;
  std::size_t pos = 0, status = 0, mcol = 0, scol = 0;
  for (int line_no = 1; pos < text.size(); ++line_no) {
    std::size_t nl = text.find('\n', pos);
    if (nl == std::string::npos) nl = text.size();
    const std::string line = text.substr(pos, nl - pos);
    pos = nl + 1;
    if (line_no == 1) {
      if (!SplitCsvLine(line, header)) throw std::runtime_error(path + ": malformed header");
      auto col = [&](const std::string& name) {
        const auto it = std::find(header.begin(), header.end(), name);
        if (it == header.end()) throw std::runtime_error(fmt::format("{}: no column {}", path, name));
        return static_cast<std::size_t>(it - header.begin());
      };
      status = col("status");
      mcol = col(metric);
      scol = col("saturation_fraction");
      continue;
    }
    if (line.empty()) continue;
    if (!SplitCsvLine(line, f) || f.size() != header.size())
      throw std::runtime_error(fmt::format("{}:{}: malformed row", path, line_no));
    RunScore r;
    r.ran_to_end = RanToEnd(f[status]);
    if (!ParseDouble(f[mcol], r.metric)) r.metric = std::numeric_limits<double>::quiet_NaN();
    if (!ParseDouble(f[scol], r.saturation)) r.saturation = std::numeric_limits<double>::quiet_NaN();
    out.push_back(r);
  }
  return out;
}

std::vector<std::string> ObjectiveMetricNames() {
  return MetricNames([](const MetricDef& m) { return m.summary && m.statistics; });
}

TuneSpec LoadTune(const std::string& path, const std::vector<std::string>& search_dirs) {
  yaml::Reader r(path);
  const yaml::Node root = r.LoadFile();
  TuneSpec spec;
  spec.file = path;
  spec.text_hash = HashText(ReadInputFile(path));
  if (!root.IsMap()) r.Fail(root, "", "expected a mapping of keys (sweep, parameters, objective, optimizer, held_out)");
  FileReader a(r, root, "");
  VisitTune(a, spec);
  a.Finish();
  if (spec.name.empty()) spec.name = fs::path(path).stem().string();
  auto fail = [&](int line, const std::string& key, const std::string& why) { throw ConfigError(path, line, key, why); };

  // The evaluation runs: a sweep file, relative to this one; its errors name itself.
  const std::string& sweep_path = spec.sweep_file;
  spec.sweep = LoadSweep(sweep_path, search_dirs);
  if (spec.sweep.samples == 0 || spec.sweep.random.empty())
    fail(spec.sweep_line, "sweep",
         fmt::format("{} has no random: block; a tune needs one (its held-out runs are other random samples)", sweep_path));

  // Keys the sweep sets itself cannot be tuned: the sweep's value would be ambiguous.
  std::set<std::string> swept;
  for (const auto& [k, v] : spec.sweep.overrides) swept.insert(k);
  for (const auto& b : spec.sweep.grid)
    for (const auto& g : b.parameters) swept.insert(g.key);
  for (const auto& p : spec.sweep.random) swept.insert(p.key);

  std::string base_resolved;
  try {
    base_resolved = ResolvedYaml(LoadScenario(spec.sweep.scenario, BaseLoadOptions(spec.sweep, search_dirs)).config());
  } catch (const ConfigError& e) {
    fail(spec.sweep_line, "sweep", fmt::format("loading the base scenario of {}: {}", sweep_path, e.what()));
  }

  for (TuneParameter& tp : spec.parameters) {
    const std::string p = "parameters." + tp.key;
    for (const auto& s : swept)
      if (tp.key == s || tp.key.rfind(s + ".", 0) == 0 || s.rfind(tp.key + ".", 0) == 0)
        fail(tp.line, p, fmt::format("also set by the sweep {} ({}); tune a key the sweep leaves alone", sweep_path, s));
    bool is_list = false;
    const std::vector<double> base = ResolvedNumbers(base_resolved, tp.key, &is_list);
    if (base.empty())
      fail(tp.line, p, fmt::format("not a number or a list of numbers in the base scenario {} (with the sweep's "
                                   "controller and overrides)", spec.sweep.scenario));
    tp.components = is_list ? base.size() : 0;
    if (tp.given_initial) {
      tp.initial = *tp.given_initial;
    } else {
      if (std::any_of(base.begin(), base.end(), [&](double b) { return b != base.front(); }))
        fail(tp.line, p, "its components differ in the base scenario, and a tuned list has one value for all: give initial:");
      tp.initial = base.front();
    }
    if (!(tp.initial >= tp.min && tp.initial <= tp.max))
      fail(tp.given_initial ? tp.initial_line : tp.line, p,
           fmt::format("the initial value {} is outside [min, max] = [{}, {}]", FormatShortestString(tp.initial),
                       FormatShortestString(tp.min), FormatShortestString(tp.max)));
  }

  if (spec.held_out_seed == spec.sweep.seed)
    fail(spec.held_out_seed_line, "held_out.seed",
         fmt::format("equals the sweep's random seed {}: held-out samples must be other samples", spec.sweep.seed));
  if (spec.held_out_samples == 0) spec.held_out_samples = spec.sweep.samples;

  // Probe: the base scenario must take every parameter at its bounds and initial value.
  for (double which : {0.0, 1.0, -1.0}) {
    std::vector<std::string> extra;
    for (const auto& p : spec.parameters)
      extra.push_back(p.key + "=" + ParameterText(p, which < 0.0 ? p.initial : ParameterValue(p, which)));
    try {
      LoadScenario(spec.sweep.scenario, BaseLoadOptions(spec.sweep, search_dirs, extra));
    } catch (const ConfigError& e) {
      for (const auto& p : spec.parameters)
        if (e.file().rfind("--set " + p.key + "=", 0) == 0 || e.key() == p.key || e.key().rfind(p.key + ".", 0) == 0)
          throw ConfigError(path, p.line, "parameters." + p.key,
                            fmt::format("rejected by the base scenario {} at its {}: {}", spec.sweep.scenario,
                                        which < 0.0 ? "initial value" : which == 0.0 ? "min" : "max", e.what()));
      fail(spec.sweep_line, "sweep", fmt::format("the base scenario {} rejects the parameters: {}", spec.sweep.scenario, e.what()));
    }
  }
  return spec;
}

TuneOutcome RunTune(const TuneSpec& spec, const TuneOptions& options) {
  const fs::path out(options.out_dir);
  const DirectoryLock lock(out.string());  // one tune per directory; creates it
  CheckOutputKind(out.string(), OutputKind::kTune);
  const std::string json_path = (out / "tune.json").string();
  const std::string history_path = (out / "history.csv").string();

  // What this tune computes: its file and everything its sweep resolves to.
  const std::string sweep_fingerprint =
      SweepFingerprint(spec.sweep, ExpandSweep(spec.sweep), CheckSweepParameters(spec.sweep, options.search_dirs));
  const std::string fingerprint = HashText(spec.text_hash + "\n" + sweep_fingerprint);
  std::map<int, TuneEvaluation> journal;
  if (PathPresent(json_path) || PathPresent(history_path)) {
    if (!options.resume)
      throw std::runtime_error(fmt::format("{} already holds tune results; pass --resume to continue that tune, "
                                           "or choose another --out", out.string()));
    const nlohmann::json was = json::ReadFile(json_path, /*object=*/true);
    const std::string was_fingerprint = json::Value(json_path, was, "fingerprint", std::string("?"));
    if (was_fingerprint != fingerprint)
      throw std::runtime_error(fmt::format("{} holds a different tune ({}, fingerprint {}; this one is {}): the tune "
                                           "file, its sweep or their configurations changed; choose another --out",
                                           out.string(), json::Value(json_path, was, "tune_file", std::string("?")),
                                           was_fingerprint, fingerprint));
    journal = ReadHistory(history_path, spec);
  }

  nlohmann::ordered_json meta;
  meta["format"] = kFormat;
  meta["name"] = spec.name;
  meta["tune_file"] = spec.file;
  meta["sweep_file"] = spec.sweep.file;
  meta["fingerprint"] = fingerprint;
  meta["algorithm"] = NameOf(spec.optimizer.algorithm, kTuneAlgorithms);
  meta["objective"] = {{"metric", spec.objective.metric},
                       {"statistic", NameOf(spec.objective.statistic, kTuneStatistics)},
                       {"failure_value", spec.objective.failure_value},
                       {"saturation_weight", spec.objective.saturation_weight}};
  nlohmann::ordered_json plist = nlohmann::ordered_json::array();
  for (const auto& p : spec.parameters)
    plist.push_back({{"key", p.key}, {"min", p.min}, {"max", p.max}, {"log", p.log}, {"initial", p.initial}});
  meta["parameters"] = plist;
  WriteFileAtomic(json_path, meta.dump(2) + "\n", Durability::kSyncFileAndDirectory);

  const std::vector<std::string> header = HistoryHeader(spec);
  std::string history_text = CsvLine(header) + "\n";
  TuneOutcome o;
  double best = std::numeric_limits<double>::infinity();
  const int width = std::max<int>(4, static_cast<int>(std::to_string(spec.optimizer.max_evaluations).size()));
  auto evaluate = [&](const std::vector<double>& values) {
    TuneEvaluation e;
    e.index = static_cast<int>(o.history.size());
    e.values = values;
    const auto it = journal.find(e.index);
    bool same = it != journal.end();
    for (std::size_t i = 0; same && i < values.size(); ++i)
      same = ParameterText(spec.parameters[i], it->second.values[i]) == ParameterText(spec.parameters[i], values[i]);
    if (it != journal.end() && !same)
      throw std::runtime_error(fmt::format("{}: evaluation {} holds other parameter values than the optimiser asks for "
                                           "now; choose another --out",
                                           history_path, e.index));
    // Values the optimiser evaluated before (Subplex and Nelder–Mead revisit points) have that
    // result: the runs are deterministic, so flying them again would give the same numbers.
    int earlier = -1;
    for (const TuneEvaluation& h : o.history) {
      bool equal = true;
      for (std::size_t i = 0; equal && i < values.size(); ++i)
        equal = ParameterText(spec.parameters[i], h.values[i]) == ParameterText(spec.parameters[i], values[i]);
      if (equal) {
        earlier = h.index;
        break;
      }
    }
    if (same) {
      e.value = it->second.value;
      e.replayed = true;
    } else if (earlier >= 0) {
      e.value = o.history[static_cast<std::size_t>(earlier)].value;
    } else {
      SweepOptions so;
      so.jobs = options.jobs;
      so.out_dir = (out / "evals" / fmt::format("{:0{}}", e.index, width)).string();
      so.resume = true;  // an evaluation cut short by an interruption continues where it stopped
      so.progress = false;
      so.search_dirs = options.search_dirs;
      so.cancel = options.cancel;
      RunSweep(CandidateSweep(spec, values, fmt::format("{}_eval_{:0{}}", spec.name, e.index, width)), so);
      e.value = EvaluateObjective(spec.objective, ReadRunScores(so.out_dir, spec.objective.metric));
    }
    best = std::min(best, e.value.objective);
    if (o.history.empty() || e.value.objective < o.history[o.best].value.objective) o.best = o.history.size();
    history_text += HistoryRow(spec, e, best) + "\n";
    WriteFileAtomic(history_path, history_text, Durability::kSyncFileAndDirectory);
    if (options.progress)
      PrintDiagnostic("tune {}: evaluation {}/{}: objective {:.6g} ({}/{} completed){}; best {:.6g} (evaluation {})\n",
                 spec.name, e.index + 1, spec.optimizer.max_evaluations, e.value.objective, e.value.completed,
                 e.value.runs,
                 e.replayed     ? std::string(", from history.csv")
                 : earlier >= 0 ? fmt::format(", the values of evaluation {}", earlier)
                                : std::string(),
                 best,
                 o.best < o.history.size() ? o.history[o.best].index : e.index);
    o.history.push_back(e);
    return e.value.objective;
  };

  // NLopt works on the normalised coordinates u ∈ [0, 1]ⁿ; the callback is C, so exceptions
  // (an interruption, a disk error) stop the optimiser and are re-thrown after it returns.
  const unsigned n = static_cast<unsigned>(spec.parameters.size());
  struct Context {
    const TuneSpec* spec;
    std::function<double(const std::vector<double>&)> objective;
    std::exception_ptr error;
    nlopt_opt opt;
  };
  nlopt_opt opt = nlopt_create(NloptAlgorithm(spec.optimizer.algorithm), n);
  if (!opt) throw std::runtime_error("nlopt_create failed");
  Context ctx{&spec, evaluate, nullptr, opt};
  struct Free {
    nlopt_opt o;
    ~Free() { nlopt_destroy(o); }
  } free_opt{opt};
  nlopt_srand(spec.optimizer.seed);
  const std::vector<double> lower(n, 0.0), upper(n, 1.0);
  std::vector<double> u(n);
  for (unsigned i = 0; i < n; ++i) u[i] = std::clamp(NormalisedCoordinate(spec.parameters[i], spec.parameters[i].initial), 0.0, 1.0);
  nlopt_set_lower_bounds(opt, lower.data());
  nlopt_set_upper_bounds(opt, upper.data());
  nlopt_set_maxeval(opt, spec.optimizer.max_evaluations);
  nlopt_set_xtol_rel(opt, spec.optimizer.xtol_rel);
  nlopt_set_initial_step1(opt, spec.optimizer.initial_step);
  nlopt_set_min_objective(
      opt,
      [](unsigned dim, const double* x, double*, void* data) -> double {
        auto* c = static_cast<Context*>(data);
        if (c->error) return HUGE_VAL;
        try {
          std::vector<double> values(dim);
          // The initial point maps back to the initial value exactly (not through exp ∘ log).
          for (unsigned i = 0; i < dim; ++i) {
            const TuneParameter& p = c->spec->parameters[i];
            values[i] = x[i] == std::clamp(NormalisedCoordinate(p, p.initial), 0.0, 1.0) ? p.initial : ParameterValue(p, x[i]);
          }
          return c->objective(values);
        } catch (...) {
          c->error = std::current_exception();
          nlopt_force_stop(c->opt);
          return HUGE_VAL;
        }
      },
      &ctx);
  double f_min = 0.0;
  const nlopt_result result = nlopt_optimize(opt, u.data(), &f_min);
  if (ctx.error) std::rethrow_exception(ctx.error);
  if (o.history.empty()) throw std::runtime_error(fmt::format("the optimiser stopped before any evaluation: {}", StopReason(result)));
  o.stop_reason = StopReason(result);

  // Held-out samples: the sweep's runs with another random seed, for the initial and the best values.
  auto held_out = [&](const std::vector<double>& values, const char* which, SweepOutcome& sweep) {
    SweepSpec s = CandidateSweep(spec, values, fmt::format("{}_held_out_{}", spec.name, which));
    s.seed = spec.held_out_seed;
    s.samples = spec.held_out_samples;
    SweepOptions so;
    so.jobs = options.jobs;
    so.out_dir = (out / fmt::format("held_out_{}", which)).string();
    so.resume = true;
    so.progress = false;
    so.search_dirs = options.search_dirs;
    so.cancel = options.cancel;
    sweep = RunSweep(s, so);
    return EvaluateObjective(spec.objective, ReadRunScores(so.out_dir, spec.objective.metric));
  };
  o.held_out_initial = held_out(o.history.front().values, "initial", o.held_out_initial_sweep);
  o.held_out_best = held_out(o.history[o.best].values, "best", o.held_out_best_sweep);

  WriteFileAtomic((out / "best.yaml").string(), BestYaml(spec, o), Durability::kSyncFileAndDirectory);
  const TuneEvaluation& b = o.history[o.best];
  nlohmann::ordered_json best_values = nlohmann::ordered_json::object();
  for (std::size_t i = 0; i < spec.parameters.size(); ++i) best_values[spec.parameters[i].key] = b.values[i];
  meta["evaluations"] = o.history.size();
  meta["stop_reason"] = o.stop_reason;
  meta["best"] = {{"evaluation", b.index}, {"values", best_values}, {"tuning", ObjectiveJson(b.value)},
                  {"held_out", ObjectiveJson(o.held_out_best)}};
  meta["initial"] = {{"tuning", ObjectiveJson(o.history.front().value)}, {"held_out", ObjectiveJson(o.held_out_initial)}};
  meta["held_out"] = {{"seed", spec.held_out_seed}, {"samples", spec.held_out_samples}};
  WriteFileAtomic(json_path, meta.dump(2) + "\n", Durability::kSyncFileAndDirectory);
  return o;
}

}  // namespace mambosim
