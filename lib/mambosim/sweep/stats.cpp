#include <mambosim/sweep/stats.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numeric>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include <mambosim/io/atomic_file.h>
#include <mambosim/scenario/config.h>
#include <mambosim/io/number_format.h>
#include <mambosim/io/json_file.h>
#include <mambosim/io/text_file.h>
#include <mambosim/sweep/summary.h>

namespace mambosim {
namespace fs = std::filesystem;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr const char* kDefaultRankMetric = "rmse_position_3d_m";

/// Continued fraction of the regularised incomplete beta function (modified Lentz; Numerical
/// Recipes §6.4), converging for x < (a + 1)/(a + b + 2).
double BetaContinuedFraction(double a, double b, double x) {
  constexpr double kTiny = 1e-300;
  constexpr double kEps = 1e-16;
  double c = 1.0;
  double d = 1.0 - (a + b) * x / (a + 1.0);
  if (std::abs(d) < kTiny) d = kTiny;
  d = 1.0 / d;
  double h = d;
  for (int m = 1; m <= 10000; ++m) {
    const double m2 = 2.0 * m;
    double aa = m * (b - m) * x / ((a - 1.0 + m2) * (a + m2));
    d = 1.0 + aa * d;
    if (std::abs(d) < kTiny) d = kTiny;
    c = 1.0 + aa / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    h *= d * c;
    aa = -(a + m) * (a + b + m) * x / ((a + m2) * (a + 1.0 + m2));
    d = 1.0 + aa * d;
    if (std::abs(d) < kTiny) d = kTiny;
    c = 1.0 + aa / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double del = d * c;
    h *= del;
    if (std::abs(del - 1.0) < kEps) break;
  }
  return h;
}

/// I_x(a, b), the regularised incomplete beta function.
double RegularisedBeta(double a, double b, double x) {
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return 1.0;
  const double log_front = std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x);
  if (x < (a + 1.0) / (a + b + 2.0)) return std::exp(log_front) * BetaContinuedFraction(a, b, x) / a;
  return 1.0 - std::exp(log_front) * BetaContinuedFraction(b, a, 1.0 - x) / b;
}

/// CDF of Student's t: for t > 0, 1 − ½ I_{ν/(ν+t²)}(ν/2, ½).
double StudentTCdf(double t, double dof) {
  const double tail = 0.5 * RegularisedBeta(0.5 * dof, 0.5, dof / (dof + t * t));
  return t >= 0.0 ? 1.0 - tail : tail;
}

/// The whole of a sweep directory's file `path`.
std::string ReadText(const std::string& path) {
  if (!PathPresent(path)) throw ConfigError(path, 0, "", "no such file (is its directory a sweep directory?)");
  return ReadInputFile(path);
}

bool ParseDouble(const std::string& s, double& v) {
  if (s.empty()) return false;
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size() && std::isfinite(v);
}

std::string Num(double v) { return std::isfinite(v) ? FormatShortestString(v) : std::string(); }
std::string JsonNum(double v) { return std::isfinite(v) ? FormatShortestString(v) : std::string("null"); }

}  // namespace

double Percentile(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) return kNaN;
  const double h = (static_cast<double>(sorted.size()) - 1.0) * p;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  if (lo + 1 >= sorted.size()) return sorted.back();
  return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[lo + 1] - sorted[lo]);
}

double UpperTailMean(const std::vector<double>& sorted, double level) {
  if (sorted.empty()) return kNaN;
  const double n = static_cast<double>(sorted.size());
  // ⌈(1 − level) n⌉, guarded against 0.05·100 = 5.000000000000001 rounding up to 6.
  const auto k = static_cast<std::size_t>(std::max(1.0, std::ceil((1.0 - level) * n - 1e-9)));
  double sum = 0.0;
  for (std::size_t i = sorted.size() - k; i < sorted.size(); ++i) sum += sorted[i];
  return sum / static_cast<double>(k);
}

double StudentTQuantile(double p, double dof) {
  if (!(p > 0.0 && p < 1.0) || !(dof > 0.0)) return kNaN;
  if (p < 0.5) return -StudentTQuantile(1.0 - p, dof);
  // The CDF is increasing: bracket, then bisect until the interval stops shrinking.
  double lo = 0.0, hi = 1.0;
  while (StudentTCdf(hi, dof) < p) hi *= 2.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    (StudentTCdf(mid, dof) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

MetricStats ComputeStats(std::vector<double> values) {
  values.erase(std::remove_if(values.begin(), values.end(), [](double v) { return !std::isfinite(v); }), values.end());
  MetricStats s;
  s.mean = s.std = s.ci95_low = s.ci95_high = s.min = s.p5 = s.p50 = s.p95 = s.max = s.cvar95 = kNaN;
  s.n = static_cast<int>(values.size());
  if (values.empty()) return s;
  std::sort(values.begin(), values.end());
  const double n = static_cast<double>(values.size());
  s.mean = std::accumulate(values.begin(), values.end(), 0.0) / n;
  if (values.size() > 1) {
    double ss = 0.0;
    for (double v : values) ss += (v - s.mean) * (v - s.mean);
    s.std = std::sqrt(ss / (n - 1.0));
    const double half = StudentTQuantile(0.975, n - 1.0) * s.std / std::sqrt(n);
    s.ci95_low = s.mean - half;
    s.ci95_high = s.mean + half;
  }
  s.min = values.front();
  s.max = values.back();
  s.p5 = Percentile(values, 0.05);
  s.p50 = Percentile(values, 0.50);
  s.p95 = Percentile(values, 0.95);
  s.cvar95 = UpperTailMean(values, 0.95);
  return s;
}

std::vector<std::string> DefaultGroupBy(const std::vector<std::string>& grid_parameters) {
  std::vector<std::string> g;
  for (const auto& k : grid_parameters) {
    const bool seed = k.size() >= 4 && k.compare(k.size() - 4, 4, "seed") == 0;
    if (!seed) g.push_back(k);
  }
  return g;
}

void RankGroups(std::vector<GroupStats>& groups, const std::string& rank_metric) {
  // Sort key: (no usable metric, −completed fraction, mean). Fractions compare exactly as
  // cross-products of integers.
  auto mean_of = [&](const GroupStats& g) {
    const auto it = g.metrics.find(rank_metric);
    return it == g.metrics.end() || it->second.n == 0 ? kNaN : it->second.mean;
  };
  auto better = [&](const GroupStats& a, const GroupStats& b) {  // strictly better
    const double ma = mean_of(a), mb = mean_of(b);
    const bool ua = std::isfinite(ma), ub = std::isfinite(mb);
    if (ua != ub) return ua;
    const long long fa = static_cast<long long>(a.completed) * b.runs, fb = static_cast<long long>(b.completed) * a.runs;
    if (fa != fb) return fa > fb;
    return ua && ma < mb;
  };
  for (auto& g : groups) {
    g.rank = 1;
    for (const auto& other : groups)
      if (better(other, g)) ++g.rank;
  }
}

SummaryTable ReadSummaryTable(const std::string& dir) {
  const std::string json_path = (fs::path(dir) / "sweep.json").string();
  SummaryTable t;
  t.path = (fs::path(dir) / "summary.csv").string();
  const nlohmann::json meta = json::ReadFile(json_path, /*object=*/true);
  t.name = json::Value(json_path, meta, "name", fs::path(dir).filename().string());
  if (meta.contains("grid_parameters")) {
    t.grid_parameters = json::Value(json_path, meta, "grid_parameters", std::vector<std::string>());
    t.has_grid_parameters = true;
  }
  const std::string text = ReadText(t.path);
  std::vector<std::string> lines;
  for (std::size_t pos = 0; pos < text.size();) {
    const std::size_t nl = text.find('\n', pos);
    lines.push_back(text.substr(pos, nl == std::string::npos ? std::string::npos : nl - pos));
    if (nl == std::string::npos) break;
    pos = nl + 1;
  }
  std::vector<std::string>& header = t.header;
  if (lines.empty() || !SplitCsvLine(lines[0], header) || header.empty() || header[0] != "run_id")
    throw ConfigError(t.path, 1, "", "not a sweep summary (its header does not start with run_id)");
  const auto status_it = std::find(header.begin(), header.end(), "status");
  if (status_it == header.end()) throw ConfigError(t.path, 1, "", "no status column");
  t.parameters.assign(header.begin() + 1, status_it);
  for (const auto& h : header)
    if (const char* now = RenamedMetric(h))
      throw ConfigError(t.path, 1, h,
                        fmt::format("written before this version's metric renames ({} is now {}): fly the sweep again",
                                    h, now));
  // The estimation metrics are columns of the sweeps that fly an estimator.
  for (const MetricDef* m : SummaryMetrics(true))
    if (m->statistics && t.Column(m->name) < header.size()) t.metrics.emplace_back(m->name);
  std::vector<std::string> f;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    if (lines[i].empty()) continue;
    if (!SplitCsvLine(lines[i], f) || f.size() != header.size())
      throw ConfigError(t.path, static_cast<int>(i + 1), "", "malformed row");
    t.rows.push_back(f);
  }
  return t;
}

std::string MissingSummaryMetricMessage(const std::string& name, const std::vector<std::string>& known) {
  const MetricDef* m = FindMetric(name);
  if (m && m->group == MetricGroup::kEstimation && m->statistics)
    return "a summary.csv column only of sweeps whose runs fly an estimator (estimator.type other than truth); "
           "this sweep's runs fly none";
  return UnknownMetricMessage(name, known);
}

std::size_t SummaryTable::Column(const std::string& column) const {
  return static_cast<std::size_t>(std::find(header.begin(), header.end(), column) - header.begin());
}

SweepStats ComputeSweepStats(const std::string& dir, std::vector<std::string> group_by, const std::string& rank_metric) {
  const SummaryTable t = ReadSummaryTable(dir);
  const std::string& summary_path = t.path;
  const std::vector<std::string>& params = t.parameters;
  SweepStats s;
  s.name = t.name;
  s.metrics = t.metrics;
  auto column = [&](const std::string& name) { return t.Column(name); };

  if (group_by.empty())  // a sweep directory written before the split was recorded: every parameter
    group_by = DefaultGroupBy(t.has_grid_parameters ? t.grid_parameters : params);
  for (const auto& g : group_by)
    if (std::find(params.begin(), params.end(), g) == params.end())
      throw ConfigError("--by", 0, g,
                        fmt::format("not a parameter of {} (its parameters: {})", summary_path,
                                    params.empty() ? std::string("none") : fmt::format("{}", fmt::join(params, ", "))));
  s.group_by = group_by;
  s.rank_metric = rank_metric.empty() ? kDefaultRankMetric : rank_metric;
  if (std::find(s.metrics.begin(), s.metrics.end(), s.rank_metric) == s.metrics.end())
    throw ConfigError("--rank", 0, s.rank_metric, MissingSummaryMetricMessage(s.rank_metric, s.metrics));

  struct Acc {
    GroupStats g;
    std::map<std::string, std::vector<double>> done, failed;
  };
  std::vector<Acc> acc;
  std::map<std::vector<std::string>, std::size_t> index;
  const std::size_t status_col = column("status");
  for (const std::vector<std::string>& f : t.rows) {
    std::vector<std::string> key;
    for (const auto& g : group_by) key.push_back(f[column(g)]);
    auto [it, added] = index.emplace(key, acc.size());
    if (added) {
      acc.emplace_back();
      acc.back().g.values = key;
    }
    Acc& a = acc[it->second];
    const bool completed = RanToEnd(f[status_col]);  // completed, or landed (docs/sweeps.md "Statistics")
    ++a.g.runs;
    ++s.runs;
    a.g.completed += completed ? 1 : 0;
    ++a.g.statuses[f[status_col]];
    for (const auto& m : s.metrics) {
      double v = 0.0;
      if (ParseDouble(f[column(m)], v)) (completed ? a.done : a.failed)[m].push_back(v);
    }
  }
  for (auto& a : acc) {
    for (const auto& m : s.metrics) {
      a.g.metrics[m] = ComputeStats(a.done[m]);
      if (a.g.completed < a.g.runs) a.g.not_completed[m] = ComputeStats(a.failed[m]);
    }
    s.groups.push_back(std::move(a.g));
  }
  RankGroups(s.groups, s.rank_metric);
  return s;
}

std::string StatsCsv(const SweepStats& s) {
  std::vector<std::string> header = s.group_by;
  for (const char* c : {"runs", "completed", "completed_fraction", "rank", "metric", "n", "mean", "std", "ci95_low",
                        "ci95_high", "min", "p5", "p50", "p95", "max", "cvar95", "not_completed_n",
                        "not_completed_mean", "not_completed_max"})
    header.emplace_back(c);
  std::string out = CsvLine(header) + "\n";
  for (const auto& g : s.groups) {
    for (const auto& m : s.metrics) {
      const MetricStats& x = g.metrics.at(m);
      std::vector<std::string> row = g.values;
      row.push_back(std::to_string(g.runs));
      row.push_back(std::to_string(g.completed));
      row.push_back(Num(static_cast<double>(g.completed) / g.runs));
      row.push_back(std::to_string(g.rank));
      row.push_back(m);
      row.push_back(std::to_string(x.n));
      for (double v : {x.mean, x.std, x.ci95_low, x.ci95_high, x.min, x.p5, x.p50, x.p95, x.max, x.cvar95})
        row.push_back(Num(v));
      const auto nc = g.not_completed.find(m);
      row.push_back(std::to_string(nc == g.not_completed.end() ? 0 : nc->second.n));
      row.push_back(nc == g.not_completed.end() ? "" : Num(nc->second.mean));
      row.push_back(nc == g.not_completed.end() ? "" : Num(nc->second.max));
      out += CsvLine(row) + "\n";
    }
  }
  return out;
}

std::string StatsJson(const SweepStats& s, const std::vector<std::string>& metrics) {
  auto str = [](const std::string& v) { return nlohmann::json(v).dump(); };
  auto list = [&](const std::vector<std::string>& v) {
    std::string o = "[";
    for (std::size_t i = 0; i < v.size(); ++i) o += (i ? ", " : "") + str(v[i]);
    return o + "]";
  };
  auto stats = [&](const MetricStats& x) {
    return fmt::format(
        "{{\"n\": {}, \"mean\": {}, \"std\": {}, \"ci95\": [{}, {}], \"min\": {}, \"p5\": {}, \"p50\": {}, "
        "\"p95\": {}, \"max\": {}, \"cvar95\": {}}}",
        x.n, JsonNum(x.mean), JsonNum(x.std), JsonNum(x.ci95_low), JsonNum(x.ci95_high), JsonNum(x.min), JsonNum(x.p5),
        JsonNum(x.p50), JsonNum(x.p95), JsonNum(x.max), JsonNum(x.cvar95));
  };
  std::string o = fmt::format("{{\n  \"sweep\": {},\n  \"runs\": {},\n  \"group_by\": {},\n  \"rank_metric\": {},\n",
                              str(s.name), s.runs, list(s.group_by), str(s.rank_metric));
  o += "  \"groups\": [";
  for (std::size_t gi = 0; gi < s.groups.size(); ++gi) {
    const GroupStats& g = s.groups[gi];
    o += gi ? ",\n    {" : "\n    {";
    o += "\"values\": {";
    for (std::size_t i = 0; i < g.values.size(); ++i)
      o += fmt::format("{}{}: {}", i ? ", " : "", str(s.group_by[i]), str(g.values[i]));
    o += fmt::format("}}, \"runs\": {}, \"completed\": {}, \"completed_fraction\": {}, \"rank\": {}, \"statuses\": {{",
                     g.runs, g.completed, JsonNum(static_cast<double>(g.completed) / g.runs), g.rank);
    bool first = true;
    for (const auto& [st, n] : g.statuses) {
      o += fmt::format("{}{}: {}", first ? "" : ", ", str(st), n);
      first = false;
    }
    o += "},\n     \"metrics\": {";
    for (std::size_t i = 0; i < metrics.size(); ++i)
      o += fmt::format("{}\n       {}: {}", i ? "," : "", str(metrics[i]), stats(g.metrics.at(metrics[i])));
    o += "},\n     \"not_completed\": {";
    if (!g.not_completed.empty())
      for (std::size_t i = 0; i < metrics.size(); ++i)
        o += fmt::format("{}\n       {}: {}", i ? "," : "", str(metrics[i]), stats(g.not_completed.at(metrics[i])));
    o += "}}";
  }
  o += "\n  ]\n}\n";
  return o;
}

void WriteStatsCsv(const std::string& dir) {
  WriteFileAtomic((fs::path(dir) / "stats.csv").string(), StatsCsv(ComputeSweepStats(dir)));
}

}  // namespace mambosim

namespace mambosim {

WilcoxonResult WilcoxonSignedRank(const std::vector<double>& d_all) {
  WilcoxonResult r;
  const std::size_t n_all = d_all.size();
  std::size_t zeros = 0;
  for (double v : d_all) zeros += v == 0.0 ? 1 : 0;
  std::vector<double> d;
  for (double v : d_all)
    if (v != 0.0) d.push_back(v);
  r.n = static_cast<int>(d.size());
  if (d.empty()) {
    r.statistic = r.p_value = kNaN;
    return r;
  }
  // Mid-ranks of |d| (ties share the mean of their ranks), as scipy.stats.rankdata.
  const std::size_t n = d.size();
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) { return std::abs(d[i]) < std::abs(d[j]); });
  std::vector<double> rank(n);
  std::vector<double> tie_sizes;
  for (std::size_t i = 0; i < n;) {
    std::size_t j = i;
    while (j + 1 < n && std::abs(d[order[j + 1]]) == std::abs(d[order[i]])) ++j;
    const double mid = 0.5 * static_cast<double>(i + j) + 1.0;
    for (std::size_t k = i; k <= j; ++k) rank[order[k]] = mid;
    if (j > i) tie_sizes.push_back(static_cast<double>(j - i + 1));
    i = j + 1;
  }
  double w_plus = 0.0, w_minus = 0.0;
  for (std::size_t i = 0; i < n; ++i) (d[i] > 0.0 ? w_plus : w_minus) += rank[i];
  r.statistic = std::min(w_plus, w_minus);
  const double nd = static_cast<double>(n);
  if (n_all <= 50 && zeros == 0 && tie_sizes.empty()) {
    // Exact: the number of subsets of {1..n} with each rank sum (exact in doubles: ≤ 2^50).
    r.exact = true;
    const std::size_t total = n * (n + 1) / 2;
    std::vector<double> count(total + 1, 0.0);
    count[0] = 1.0;
    for (std::size_t k = 1; k <= n; ++k)
      for (std::size_t s = total; s >= k; --s) count[s] += count[s - k];
    const double scale = std::ldexp(1.0, -static_cast<int>(n));
    const auto w = static_cast<std::size_t>(w_plus);
    if (w == total / 2) {
      r.p_value = 1.0;  // the centre of the distribution (scipy's convention)
    } else {
      double p_less = 0.0, p_greater = 0.0;
      for (std::size_t s = 0; s <= w; ++s) p_less += count[s] * scale;
      for (std::size_t s = w; s <= total; ++s) p_greater += count[s] * scale;
      r.p_value = std::clamp(2.0 * std::min(p_less, p_greater), 0.0, 1.0);
    }
    return r;
  }
  const double mean = nd * (nd + 1.0) * 0.25;
  double var = nd * (nd + 1.0) * (2.0 * nd + 1.0);
  for (double t : tie_sizes) var -= 0.5 * t * (t * t - 1.0);
  const double z = (r.statistic - mean) / std::sqrt(var / 24.0);
  r.p_value = std::erfc(std::abs(z) / std::sqrt(2.0));
  return r;
}

PairedStats ComputePairedStats(const std::string& dir, const std::string& column, const std::string& a,
                               const std::string& b, const std::vector<std::string>& metrics,
                               std::vector<std::string> group_by) {
  const SummaryTable t = ReadSummaryTable(dir);
  const std::vector<std::string>& params = t.parameters;
  auto is_param = [&](const std::string& c) { return std::find(params.begin(), params.end(), c) != params.end(); };
  if (!is_param(column))
    throw ConfigError("--paired-by", 0, column,
                      fmt::format("not a parameter of {} (its parameters: {})", t.path,
                                  params.empty() ? std::string("none") : fmt::format("{}", fmt::join(params, ", "))));
  if (a == b) throw ConfigError("--paired", 0, a, "compares a value with itself");
  for (const auto& m : metrics)
    if (std::find(t.metrics.begin(), t.metrics.end(), m) == t.metrics.end())
      throw ConfigError("--metric", 0, m, MissingSummaryMetricMessage(m, t.metrics));
  if (group_by.empty()) {
    for (const auto& g : DefaultGroupBy(t.has_grid_parameters ? t.grid_parameters : params))
      if (g != column) group_by.push_back(g);
  }
  for (const auto& g : group_by)
    if (g == column || !is_param(g))
      throw ConfigError("--by", 0, g,
                        g == column ? std::string("is the compared column")
                                    : fmt::format("not a parameter of {}", t.path));
  PairedStats p;
  p.name = t.name;
  p.column = column;
  p.a = a;
  p.b = b;
  p.group_by = group_by;
  for (const auto& c : params)
    if (c != column) p.pair_by.push_back(c);

  const std::size_t col = t.Column(column), status_col = t.Column("status");
  // Runs of A and of B by their values of every other parameter.
  std::map<std::vector<std::string>, std::size_t> run_a, run_b;
  bool seen_a = false, seen_b = false;
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    const auto& f = t.rows[i];
    const bool is_a = f[col] == a, is_b = f[col] == b;
    if (!is_a && !is_b) continue;
    seen_a |= is_a;
    seen_b |= is_b;
    std::vector<std::string> key;
    for (const auto& c : p.pair_by) key.push_back(f[t.Column(c)]);
    auto& runs = is_a ? run_a : run_b;
    if (!runs.emplace(key, i).second)
      throw ConfigError(t.path, 0, column,
                        fmt::format("two runs of {} = {} have the same values of every other parameter (run ids {} "
                                    "and {}): pairs are not unique",
                                    column, f[col], t.rows[runs[key]][0], f[0]));
  }
  for (const auto& [v, seen] : {std::pair<std::string, bool>{a, seen_a}, {b, seen_b}})
    if (!seen) throw ConfigError("--paired", 0, v, fmt::format("no run of {} has {} = {}", t.path, column, v));

  struct Acc {
    PairedComparison c;
    std::vector<double> va, vb, d;
  };
  std::vector<std::vector<std::string>> group_keys;
  std::map<std::vector<std::string>, std::vector<Acc>> groups;
  auto parse = [&](const std::vector<std::string>& f, const std::string& m, double& v) {
    return ParseDouble(f[t.Column(m)], v);
  };
  for (const auto& [key, ia] : run_a) {
    const auto it = run_b.find(key);
    if (it == run_b.end()) {
      ++p.unmatched;
      continue;
    }
    const auto& fa = t.rows[ia];
    const auto& fb = t.rows[it->second];
    std::vector<std::string> g;
    for (const auto& c : group_by) g.push_back(fa[t.Column(c)]);
    auto [gi, added] = groups.emplace(g, std::vector<Acc>(metrics.size()));
    if (added) group_keys.push_back(g);
    const bool ca = RanToEnd(fa[status_col]), cb = RanToEnd(fb[status_col]);
    for (std::size_t k = 0; k < metrics.size(); ++k) {
      Acc& acc = gi->second[k];
      ++acc.c.pairs;
      if (!ca && !cb) ++acc.c.both_failed;
      else if (!ca) ++acc.c.a_failed;
      else if (!cb) ++acc.c.b_failed;
      double x = 0.0, y = 0.0;
      if (ca && cb && parse(fa, metrics[k], x) && parse(fb, metrics[k], y)) {
        acc.va.push_back(x);
        acc.vb.push_back(y);
        acc.d.push_back(x - y);
        acc.c.a_lower += x < y ? 1 : 0;
        acc.c.b_lower += y < x ? 1 : 0;
      }
    }
  }
  for (const auto& [key, ib] : run_b)
    if (!run_a.count(key)) ++p.unmatched;
  // Groups in the order of their first run id among A's runs.
  std::vector<std::pair<std::size_t, std::vector<std::string>>> order;
  for (const auto& g : group_keys) {
    std::size_t first = t.rows.size();
    for (const auto& [key, ia] : run_a) {
      std::vector<std::string> gv;
      for (const auto& c : group_by) gv.push_back(t.rows[ia][t.Column(c)]);
      if (gv == g) first = std::min(first, ia);
    }
    order.emplace_back(first, g);
  }
  std::sort(order.begin(), order.end());
  for (const auto& [first, g] : order) {
    auto& accs = groups[g];
    for (std::size_t k = 0; k < metrics.size(); ++k) {
      Acc& acc = accs[k];
      acc.c.values = g;
      acc.c.metric = metrics[k];
      acc.c.both_completed = static_cast<int>(acc.d.size());
      acc.c.a = ComputeStats(acc.va);
      acc.c.b = ComputeStats(acc.vb);
      acc.c.difference = ComputeStats(acc.d);
      acc.c.wilcoxon = WilcoxonSignedRank(acc.d);
      p.comparisons.push_back(std::move(acc.c));
    }
  }
  return p;
}

std::string PairedStatsJson(const PairedStats& p) {
  auto str = [](const std::string& v) { return nlohmann::json(v).dump(); };
  auto list = [&](const std::vector<std::string>& v) {
    std::string o = "[";
    for (std::size_t i = 0; i < v.size(); ++i) o += (i ? ", " : "") + str(v[i]);
    return o + "]";
  };
  auto brief = [&](const MetricStats& x) {
    return fmt::format("{{\"n\": {}, \"mean\": {}, \"std\": {}, \"ci95\": [{}, {}]}}", x.n, JsonNum(x.mean),
                       JsonNum(x.std), JsonNum(x.ci95_low), JsonNum(x.ci95_high));
  };
  std::string o = fmt::format(
      "{{\n  \"sweep\": {},\n  \"column\": {},\n  \"a\": {},\n  \"b\": {},\n  \"group_by\": {},\n  \"pair_by\": {},\n"
      "  \"unmatched_runs\": {},\n  \"comparisons\": [",
      str(p.name), str(p.column), str(p.a), str(p.b), list(p.group_by), list(p.pair_by), p.unmatched);
  for (std::size_t i = 0; i < p.comparisons.size(); ++i) {
    const PairedComparison& c = p.comparisons[i];
    o += i ? ",\n    {" : "\n    {";
    o += "\"values\": {";
    for (std::size_t k = 0; k < c.values.size(); ++k)
      o += fmt::format("{}{}: {}", k ? ", " : "", str(p.group_by[k]), str(c.values[k]));
    o += fmt::format(
        "}}, \"metric\": {}, \"pairs\": {}, \"both_completed\": {}, \"a_failed\": {}, \"b_failed\": {}, "
        "\"both_failed\": {},\n     \"a\": {}, \"b\": {},\n     \"difference\": {}, \"a_lower\": {}, \"b_lower\": {},\n"
        "     \"wilcoxon\": {{\"statistic\": {}, \"p_value\": {}, \"method\": {}, \"n\": {}}}}}",
        str(c.metric), c.pairs, c.both_completed, c.a_failed, c.b_failed, c.both_failed, brief(c.a), brief(c.b),
        brief(c.difference), c.a_lower, c.b_lower, JsonNum(c.wilcoxon.statistic), JsonNum(c.wilcoxon.p_value),
        str(c.wilcoxon.exact ? "exact" : "normal"), c.wilcoxon.n);
  }
  o += "\n  ]\n}\n";
  return o;
}

}  // namespace mambosim
