// view: one self-contained HTML page of run directories, flown in 3-D with linked time series.
//
// The page is the viewer's bundled script and style (three.js, uPlot and viewer/src, compiled in
// as viewer_assets.h) and the runs as one JSON element, every column decimated to --rate samples a
// second: nothing is fetched when it is opened, so it can be mailed, archived or opened offline.

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <regex>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "run_labels.h"
#include "viewer_assets.h"
#include <mambosim/io/atomic_file.h>
#include <mambosim/io/json_file.h>
#include <mambosim/io/text_file.h>
#include <mambosim/io/yaml.h>
#include <mambosim/metrics/metric_table.h>

namespace mambosim::app {
namespace {
namespace fs = std::filesystem;

/// A run's time series: column names and the rows' values, column by column.
struct Series {
  std::vector<std::string> names;
  std::vector<std::vector<double>> columns;
  const std::vector<double>* find(const std::string& name) const {
    const auto it = std::find(names.begin(), names.end(), name);
    return it == names.end() ? nullptr : &columns[static_cast<std::size_t>(it - names.begin())];
  }
};

std::vector<std::string> Split(std::string_view line) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    out.emplace_back(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
    if (comma == std::string_view::npos) return out;
    start = comma + 1;
  }
}

Series ReadCsv(const std::string& path) {
  const std::string text = ReadInputFile(path);
  Series s;
  std::size_t pos = 0, line_no = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    const std::string_view line(text.data() + pos, end - pos);
    pos = end + 1;
    ++line_no;
    if (line.empty()) continue;
    if (s.names.empty()) {
      s.names = Split(line);
      s.columns.resize(s.names.size());
      continue;
    }
    std::size_t col = 0, start = 0;
    while (start <= line.size()) {
      std::size_t comma = line.find(',', start);
      if (comma == std::string_view::npos) comma = line.size();
      double v = 0;
      const auto [ptr, ec] = std::from_chars(line.data() + start, line.data() + comma, v);
      if (ec != std::errc() || ptr != line.data() + comma || col >= s.columns.size())
        throw ConfigError(path, static_cast<int>(line_no), "", "not a timeseries.csv row (a number per header column)");
      s.columns[col++].push_back(v);
      start = comma + 1;
    }
    if (col != s.columns.size())
      throw ConfigError(path, static_cast<int>(line_no), "", fmt::format("{} values for {} columns", col, s.columns.size()));
  }
  if (s.names.empty() || s.columns[0].empty()) throw ConfigError(path, 0, "", "no rows");
  return s;
}

/// timeseries.npy as `output.format: npy` writes it (docs/outputs.md): NumPy format 1.0, a 1-D
/// structured array of little-endian float64 fields.
Series ReadNpy(const std::string& path) {
  const std::string bytes = ReadInputFile(path);
  if (bytes.size() < 10 || bytes.compare(0, 6, "\x93NUMPY") != 0) throw ConfigError(path, 0, "", "not a NumPy .npy file");
  const std::size_t header_len = static_cast<unsigned char>(bytes[8]) | (static_cast<unsigned char>(bytes[9]) << 8);
  if (bytes[6] != 1 || 10 + header_len > bytes.size()) throw ConfigError(path, 0, "", "not a NumPy format 1.0 file");
  const std::string header = bytes.substr(10, header_len);
  Series s;
  const std::regex field(R"(\('([^']*)', '<f8'\))");
  for (auto it = std::sregex_iterator(header.begin(), header.end(), field); it != std::sregex_iterator(); ++it)
    s.names.push_back((*it)[1]);
  std::smatch shape;
  if (s.names.empty() || !std::regex_search(header, shape, std::regex(R"('shape': \((\d+),\))")))
    throw ConfigError(path, 0, "", "expected a 1-D structured array of '<f8' fields");
  const std::size_t rows = std::stoul(shape[1]), cols = s.names.size();
  const std::size_t data = 10 + header_len;
  if (bytes.size() < data + rows * cols * 8) throw ConfigError(path, 0, "", "shorter than its header says");
  s.columns.assign(cols, std::vector<double>(rows));
  for (std::size_t r = 0; r < rows; ++r)
    for (std::size_t c = 0; c < cols; ++c) std::memcpy(&s.columns[c][r], bytes.data() + data + 8 * (r * cols + c), 8);
  if (rows == 0) throw ConfigError(path, 0, "", "no rows");
  return s;
}

/// The columns the page draws, with the significant digits each keeps (position and time finely,
/// angles, commands and speeds to 4 digits: below a pixel at any zoom the page offers).
struct Column {
  const char* name;
  int digits;
  bool required;
};
constexpr Column kColumns[] = {
    {"t", 7, true},        {"x", 6, true},       {"y", 6, true},       {"z", 6, true},      {"qw", 5, true},
    {"qx", 5, true},       {"qy", 5, true},      {"qz", 5, true},      {"roll", 4, true},   {"pitch", 4, true},
    {"yaw", 4, true},      {"rotor_speed1", 4, true}, {"rotor_speed2", 4, true}, {"rotor_speed3", 4, true},
    {"rotor_speed4", 4, true}, {"cmd1", 4, true}, {"cmd2", 4, true},  {"cmd3", 4, true},   {"cmd4", 4, true},
    {"ref_x", 6, true},    {"ref_y", 6, true},   {"ref_z", 6, true},   {"ref_yaw", 4, true}, {"ex", 4, true},
    {"ey", 4, true},       {"ez", 4, true},      {"wind_x", 4, false}, {"wind_y", 4, false}, {"wind_z", 4, false},
    {"est_x", 6, false},   {"est_y", 6, false},  {"est_z", 6, false},  {"est_roll", 4, false}, {"est_pitch", 4, false},
    {"est_yaw", 4, false},
};

/// Rows kept: the first, then the first at or after each 1/rate step, and the last.
std::vector<std::size_t> Decimate(const std::vector<double>& t, double rate) {
  std::vector<std::size_t> keep;
  double next = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] >= next - 1e-9) {
      keep.push_back(i);
      next = t[i] + 1.0 / rate;
    }
  if (keep.back() != t.size() - 1) keep.push_back(t.size() - 1);
  return keep;
}

/// A JSON string safe inside a <script> element: "<" written as \u003c.
std::string ScriptSafe(const std::string& json) {
  std::string out;
  out.reserve(json.size());
  for (char c : json) out += c == '<' ? std::string("\\u003c") : std::string(1, c);
  return out;
}

double FlatNumber(const std::map<std::string, std::string>& flat, const std::string& key, const std::string& file) {
  const auto it = flat.find(key);
  double v = 0;
  if (it == flat.end()) throw ConfigError(file, 0, key, "missing (is this a resolved.yaml of mambosim run?)");
  const auto [ptr, ec] = std::from_chars(it->second.data(), it->second.data() + it->second.size(), v);
  if (ec != std::errc() || ptr != it->second.data() + it->second.size())
    throw ConfigError(file, 0, key, fmt::format("expected a number, got '{}'", it->second));
  return v;
}

/// One run directory as the page's JSON object (its label filled in later).
std::string RunJson(const std::string& dir, const std::string& label, double rate, const nlohmann::json& metrics) {
  const fs::path d(dir);
  const bool npy = fs::exists(d / "timeseries.npy");
  const std::string series_path = (d / (npy ? "timeseries.npy" : "timeseries.csv")).string();
  if (!npy && !fs::exists(d / "timeseries.csv"))
    throw ConfigError(dir, 0, "", "not a run directory (no timeseries.csv or timeseries.npy)");
  const Series s = npy ? ReadNpy(series_path) : ReadCsv(series_path);
  const std::string resolved = (d / "resolved.yaml").string();
  std::map<std::string, std::string> flat;
  for (auto& [k, v] : yaml::FlattenFile(resolved)) flat.emplace(k, v);
  nlohmann::json vehicle;
  for (const char* k : {"arm_length", "rotor_radius", "rotor_height", "command_min", "command_max", "command_to_speed_sq"})
    vehicle[k] = FlatNumber(flat, std::string("vehicle.") + k, resolved);
  vehicle["rotor_speed_min"] = std::sqrt(vehicle["command_to_speed_sq"].get<double>() * vehicle["command_min"].get<double>());
  vehicle["rotor_speed_max"] = std::sqrt(vehicle["command_to_speed_sq"].get<double>() * vehicle["command_max"].get<double>());

  nlohmann::json run;
  run["label"] = label;
  run["dir"] = dir;
  for (const char* k : {"scenario", "controller", "status"}) run[k] = metrics.value(k, std::string("?"));
  nlohmann::json m = nlohmann::json::object();
  for (const MetricDef& def : MetricTable()) {
    const auto it = metrics.find(def.name);
    if (it != metrics.end() && it->is_number()) m[def.name] = it->get<double>();
  }
  run["metrics"] = m;
  run["vehicle"] = vehicle;
  run["rate_hz"] = rate;
  const auto* t = s.find("t");
  if (!t) throw ConfigError(series_path, 0, "t", "no time column");
  const std::vector<std::size_t> keep = Decimate(*t, rate);
  run["samples"] = keep.size();
  // The columns are written by hand, each number to its digits (a JSON library writes 17).
  std::string text = ScriptSafe(run.dump());
  text.pop_back();  // the closing brace: the columns follow
  std::string cols = ",\"columns\":{";
  bool first = true;
  for (const Column& c : kColumns) {
    const auto* col = s.find(c.name);
    if (!col) {
      if (c.required)
        throw ConfigError(series_path, 0, c.name, "missing column (written by another version of mambosim? fly the run again)");
      continue;
    }
    cols += fmt::format("{}\"{}\":[", first ? "" : ",", c.name);
    first = false;
    for (std::size_t k = 0; k < keep.size(); ++k) {
      const double v = (*col)[keep[k]];
      cols += k ? "," : "";
      cols += std::isfinite(v) ? fmt::format("{:.{}g}", v, c.digits) : std::string("null");
    }
    cols += "]";
  }
  return text + cols + "}}";
}

void View(const std::vector<std::string>& dirs, std::vector<std::string> labels, const std::string& out, double rate) {
  if (!ViewerAssetsAvailable())
    throw ConfigError("view", 0, "", fmt::format("this mambosim was built without the viewer: {}", ViewerAssetsMissingReason()));
  if (!labels.empty() && labels.size() != dirs.size())
    throw ConfigError("--label", 0, "", fmt::format("given {} times for {} run directories", labels.size(), dirs.size()));
  std::vector<nlohmann::json> metrics;
  std::vector<LabelledRun> named;
  for (const auto& d : dirs) {
    const std::string p = (fs::path(d) / "metrics.json").string();
    if (!fs::exists(fs::symlink_status(p))) throw ConfigError(p, 0, "", fmt::format("no such file (is {} a run directory?)", d));
    nlohmann::json j = json::ReadFile(p, /*object=*/true);
    // Checked here, once: RunJson reads them again.
    for (const char* k : {"scenario", "controller", "status"})
      if (j.contains(k) && j[k].is_null()) j.erase(k);
      else json::Value(p, j, k, std::string());
    named.push_back({d, j.value("scenario", std::string("?")), j.value("controller", std::string("?"))});
    metrics.push_back(std::move(j));
  }
  if (labels.empty()) labels = ShortLabels(named);
  std::string runs;
  for (std::size_t i = 0; i < dirs.size(); ++i) runs += (i ? "," : "") + RunJson(dirs[i], labels[i], rate, metrics[i]);
  std::string title;
  for (const auto& l : labels) title += (title.empty() ? "" : " · ") + l;
  nlohmann::json escaped_title = "mambosim view: " + title;
  std::string html;
  html += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  html += "<meta name=\"generator\" content=\"mambosim view\">\n";
  std::string t = escaped_title.get<std::string>();
  std::string safe_title;
  for (char c : t) safe_title += c == '<' ? "&lt;" : c == '&' ? "&amp;" : std::string(1, c);
  html += "<title>" + safe_title + "</title>\n<style>\n" + std::string(ViewerStyle()) + "\n</style>\n</head>\n<body>\n";
  html += "<div id=\"app\"></div>\n<script id=\"mambosim-data\" type=\"application/json\">{\"generator\":\"mambosim 0.1.0\",\"runs\":[";
  html += runs + "]}</script>\n<script>\n" + std::string(ViewerScript()) + "\n</script>\n</body>\n</html>\n";
  WriteFileAtomic(out, html);
  PrintOutput("{}: {} run{}, {:.2f} MB (open it in a web browser; it loads nothing else)\n", out, dirs.size(),
             dirs.size() == 1 ? "" : "s", static_cast<double>(html.size()) / 1e6);
}

}  // namespace

void AddViewCommands(CLI::App& app) {
  struct ViewArgs {
    std::vector<std::string> dirs, labels;
    std::string out = "view.html";
    double rate = 30;
  };
  auto va = std::make_shared<ViewArgs>();
  CLI::App* view = app.add_subcommand("view", "Write one self-contained HTML page flying run directories in 3-D");
  view->add_option("dirs", va->dirs, "Run directories (as mambosim run writes them)")->required();
  view->add_option("--out", va->out, "The HTML file to write (default view.html)")->check(kNonEmpty);
  view->add_option("--label", va->labels,
                   "Legend label of each run, in order (default: what differs between the runs, as compare)")
      ->allow_extra_args(false);
  view->add_option("--rate", va->rate, "Samples per second kept of each run (default 30; the control rate is 200)")
      ->check(CLI::Range(1.0, 1000.0));
  view->callback([va] { View(va->dirs, va->labels, va->out, va->rate); });
}

}  // namespace mambosim::app
