#include <mambosim/sweep/summary.h>

#include <cmath>
#include <filesystem>
#include <optional>

#include <fmt/format.h>

#include <mambosim/io/atomic_file.h>
#include <mambosim/io/io_error.h>
#include <mambosim/io/number_format.h>
#include <mambosim/io/text_file.h>

namespace mambosim {

RunOutcome ExecuteRun(const std::string& scenario, const LoadOptions& options, const std::string& save_dir,
                      const ScenarioLoader* loader, const CancellationToken* cancel) {
  RunOutcome o;
  std::optional<Scenario> loaded;
  try {
    loaded.emplace(loader ? loader->Load(scenario, options) : LoadScenario(scenario, options));
  } catch (const Interrupted&) {
    throw;
  } catch (const ConfigError& e) {
    o.status = kStatusConfigError;
    o.message = Printable(e.what(), /*keep_lines=*/true);  // a plugin's create() message: any bytes
    return o;
  } catch (const std::exception& e) {
    o.status = kStatusError;
    o.message = Printable(e.what(), /*keep_lines=*/true);
    return o;
  }
  try {
    // Only metrics are needed unless the run's files are saved: no log is kept then.
    SampleOutput output;
    output.keep_log = !save_dir.empty();
    // A sweep's runs over one reference share its samples (the loader's), as they share its parse.
    const std::shared_ptr<const ReferenceSamples> samples = loader ? loader->ReferenceSamplesFor(*loaded) : nullptr;
    const RunResult result = RunScenario(*loaded, output, samples.get(), cancel);
    o.report = result.report;
    o.has_report = true;
    o.status = ToString(result.report.status);
    o.message = result.report.message;
    if (!save_dir.empty()) WriteRunOutputs(save_dir, loaded->config(), result);
  } catch (const Interrupted&) {
    throw;  // not a result: the run is flown again by --resume
  } catch (const IoError& e) {
    o.status = kStatusIoError;
    o.message = o.has_report ? fmt::format("writing {}: {}", save_dir, e.what()) : e.what();
  } catch (const std::exception& e) {
    o.status = kStatusError;
    o.message = o.has_report ? fmt::format("writing {}: {}", save_dir, e.what()) : e.what();
  } catch (...) {
    o.status = kStatusError;
    o.message = "unknown exception";
  }
  return o;
}

std::string FormatNumber(double v, bool integer) {
  if (!std::isfinite(v)) return "";
  if (integer) return fmt::format("{}", static_cast<long long>(v));
  return FormatShortestString(v);
}

std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) {
    if (c == '"') q += '"';
    q += c;
  }
  return q + "\"";
}

bool SplitCsvLine(const std::string& line, std::vector<std::string>& fields) {
  fields.clear();
  std::string cur;
  std::size_t i = 0;
  for (;;) {
    cur.clear();
    if (i < line.size() && line[i] == '"') {
      for (++i;; ++i) {
        if (i >= line.size()) return false;  // unterminated quote
        if (line[i] == '"') {
          if (i + 1 < line.size() && line[i + 1] == '"') {
            cur += '"';
            ++i;
          } else {
            ++i;
            break;
          }
        } else {
          cur += line[i];
        }
      }
      if (i < line.size() && line[i] != ',') return false;
    } else {
      while (i < line.size() && line[i] != ',') {
        if (line[i] == '"') return false;
        cur += line[i++];
      }
    }
    fields.push_back(cur);
    if (i >= line.size()) return true;
    ++i;  // the comma
  }
}

std::vector<std::string> SummaryHeader(const std::vector<std::string>& parameters, bool estimation) {
  std::vector<std::string> h{"run_id"};
  h.insert(h.end(), parameters.begin(), parameters.end());
  h.emplace_back("status");
  for (const MetricDef* m : SummaryMetrics(estimation)) h.emplace_back(m->name);
  h.emplace_back("message");
  return h;
}

std::string CsvLine(const std::vector<std::string>& fields) {
  std::string s;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (i) s += ',';
    s += CsvField(fields[i]);
  }
  return s;
}

std::string SummaryRow(int id, const std::vector<std::optional<std::string>>& values, const RunOutcome& outcome,
                       bool estimation) {
  std::vector<std::string> f{std::to_string(id)};
  for (const auto& v : values) f.push_back(v.value_or(""));
  f.push_back(outcome.status);
  for (const MetricDef* m : SummaryMetrics(estimation)) {
    // A run without an estimator in the loop has no estimation error (not a zero one).
    const bool measured =
        outcome.has_report && (m->group != MetricGroup::kEstimation || outcome.report.estimation);
    f.push_back(measured ? FormatNumber(m->get(Numbers(outcome.report)), m->integer) : "");
  }
  std::string msg = outcome.message;
  for (char& c : msg)
    if (c == '\n' || c == '\r') c = ' ';
  f.push_back(msg);
  return CsvLine(f);
}

SweepOutcome WriteSummaryFiles(const std::string& out_dir, const std::vector<std::string>& params,
                               const std::map<int, std::string>& rows, bool estimation) {
  SweepOutcome o;
  std::string summary = CsvLine(SummaryHeader(params, estimation)) + "\n";
  std::string timing = fmt::format("run_id,{}\n", kWallColumn);
  std::vector<std::string> fields;
  const std::size_t status_col = StatusColumn(params);
  for (const auto& [id, line] : rows) {
    const std::size_t cut = line.rfind(',');  // wall time is the last field, a bare number
    summary += line.substr(0, cut) + "\n";
    timing += fmt::format("{},{}\n", id, line.substr(cut + 1));
    SplitCsvLine(line, fields);
    ++o.statuses[fields[status_col]];
    if (RanToEnd(fields[status_col])) ++o.completed;
    ++o.rows;
  }
  // Derived from the durable journal: atomic (never a truncated file), not worth an fsync.
  o.summary_path = (std::filesystem::path(out_dir) / "summary.csv").string();
  WriteFileAtomic(o.summary_path, summary);
  WriteFileAtomic((std::filesystem::path(out_dir) / "timing.csv").string(), timing);
  return o;
}

}  // namespace mambosim
