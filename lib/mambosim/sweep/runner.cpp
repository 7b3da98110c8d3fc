#include <mambosim/sweep/runner.h>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>

#include <mambosim/io/atomic_file.h>
#include <mambosim/io/dir_lock.h>
#include <mambosim/io/io_error.h>
#include <mambosim/io/text_file.h>
#include <mambosim/sweep/journal.h>
#include <mambosim/sweep/progress.h>
#include <mambosim/sweep/stats.h>
#include <mambosim/sweep/summary.h>
#include <mambosim/sweep/sweep_json.h>
#include <mambosim/sweep/thread_pool.h>

namespace mambosim {
namespace fs = std::filesystem;

SweepOutcome RunSweep(const SweepSpec& spec, const SweepOptions& options) {
  bool estimation = false;  // a run flies an estimator: summary.csv has the estimation metrics
  const std::string resolved_probes = CheckSweepParameters(spec, options.search_dirs, &estimation);
  const std::vector<std::string> params = ParameterColumns(spec);
  const std::vector<SweepRun> runs = ExpandSweep(spec);
  const std::string fingerprint = SweepFingerprint(spec, runs, resolved_probes);
  const std::string base_fingerprint = SweepBaseFingerprint(spec, resolved_probes);
  const int total = static_cast<int>(runs.size());
  const fs::path out(options.out_dir);
  const DirectoryLock lock(out.string());  // one sweep per directory; creates it
  CheckOutputKind(out.string(), OutputKind::kSweep);
  const std::string journal_path = (out / "journal.csv").string();
  const std::string json_path = (out / "sweep.json").string();
  const std::string header = JournalHeader(params, estimation);

  std::map<int, std::string> rows;
  if (PathPresent(journal_path) || PathPresent(json_path)) {
    if (!options.resume)
      throw std::runtime_error(fmt::format("{} already holds sweep results; pass --resume to continue that sweep, "
                                           "or choose another --out", out.string()));
    const SweepManifest j = ReadSweepManifest(out.string());
    if (j.estimation != estimation)
      throw std::runtime_error(fmt::format(
          "{} holds a sweep whose summary columns {} the estimation metrics, and this sweep's runs {}: it was flown "
          "by a version that {} them; choose another --out",
          out.string(), j.estimation ? "have" : "lack", estimation ? "fly an estimator" : "fly none",
          j.estimation ? "wrote" : "did not write"));
    const Shard was = j.shard;
    if (was.index != options.shard.index || was.count != options.shard.count)
      throw std::runtime_error(fmt::format("{} holds shard {}/{}, not {}/{}", out.string(), was.index, was.count,
                                           options.shard.index, options.shard.count));
    // The same sweep, or the same one with more random samples: then the old runs keep their
    // results under their new ids (matched by controller and overrides) and only new runs fly.
    std::map<int, int> new_id;  // old id → new id
    const int old_total = j.total_runs;
    // The name is not in the fingerprint (no run depends on it), but sweep.json records it.
    if (!j.name.empty() && j.name != spec.name)
      throw std::runtime_error(fmt::format("{} holds the sweep named '{}', not '{}': the sweep file changed; choose "
                                           "another --out",
                                           out.string(), j.name, spec.name));
    if (j.fingerprint == fingerprint) {
      for (int id = 0; id < total; ++id) new_id[id] = id;
    } else {
      // The one change allowed: more random samples. Then the sweep as it was is this one with
      // the old sample count, to the fingerprint (an added grid value, another controller or
      // override is not: its old runs would all be found among the new ones, too).
      bool extends = j.base_fingerprint == base_fingerprint && was.count == 1 && j.has_runs && spec.samples > 0 &&
                     total % spec.samples == 0 && old_total > 0 && old_total % (total / spec.samples) == 0;
      if (extends) {
        SweepSpec before = spec;
        before.samples = old_total / (total / spec.samples);
        extends = before.samples < spec.samples &&
                  SweepFingerprint(before, ExpandSweep(before), resolved_probes) == j.fingerprint;
      }
      if (extends) {
        std::map<std::string, int> now;
        for (const auto& r : runs) {
          const LoadOptions lo = RunLoadOptions(spec, params, r, {});
          now[RunKey(lo.controller, lo.overrides)] = r.id;
        }
        for (const auto& r : j.runs) {
          const auto it = now.find(RunKey(r.controller, r.overrides));
          if (r.id < 0 || it == now.end()) {
            extends = false;
            break;
          }
          new_id[r.id] = it->second;
        }
      }
      if (!extends)
        throw std::runtime_error(fmt::format("{} holds a different sweep ({}, fingerprint {}; this one is {}): the sweep "
                                             "file or its base scenario changed (beyond adding random samples to an "
                                             "unsharded sweep); choose another --out",
                                             out.string(), j.sweep_file, j.fingerprint, fingerprint));
    }
    if (PathPresent(journal_path)) {
      const std::size_t status_col = StatusColumn(params);
      std::vector<std::string> fields;
      std::vector<int> repeated;
      std::map<int, std::string> journal_rows =
          ReadJournal(journal_path, header, std::max(total, old_total), nullptr, &repeated);
      // A tampered row (a status or metric this program never writes, two rows for one run) is
      // not a result: reported, and its run flown again, as a row of another run's values is.
      DropInvalidRows(journal_rows, params, repeated, journal_path, estimation);
      for (auto& [id, line] : journal_rows) {
        const auto it = new_id.find(id);
        if (it == new_id.end() || !options.shard.Contains(it->second)) continue;
        // A run whose outputs could not be written (disk full) is flown again.
        SplitCsvLine(line, fields);
        if (fields[status_col] == kStatusIoError) continue;
        if (it->second != id) line = std::to_string(it->second) + line.substr(line.find(','));
        rows.emplace(it->second, std::move(line));
      }
      DropMismatchedRows(
          rows, params,
          [&runs](int id, std::size_t c, const std::string& field) {
            return field == runs[static_cast<std::size_t>(id)].values[c].value_or("");
          },
          journal_path);
    }
  }
  // The journal's directory sync makes sweep.json's entry durable too. The journal is rewritten
  // with only its complete rows, so appends never continue a cut line.
  std::string sweep_json = SweepJsonText(spec, params, runs, fingerprint, base_fingerprint, options.shard, estimation);
  std::string journal_text = header + "\n";
  for (const auto& [id, line] : rows) journal_text += line + "\n";
  auto write_files = [json_path, journal_path, sweep_json = std::move(sweep_json),
                      journal_text = std::move(journal_text)] {
    WriteFileAtomic(json_path, sweep_json, Durability::kSyncFile);
    WriteFileAtomic(journal_path, journal_text, Durability::kSyncFileAndDirectory);
  };

  std::vector<const SweepRun*> pending;
  SweepOutcome o;
  o.total = total;
  for (const auto& r : runs) {
    if (!options.shard.Contains(r.id)) continue;
    ++o.selected;
    if (rows.count(r.id)) ++o.skipped;
    else pending.push_back(&r);
  }

  Journal journal(journal_path, std::move(write_files));
  Progress progress(o.selected, o.skipped, options.progress);
  std::atomic<int> done{0}, failed{0};
  const int width = std::max<int>(4, static_cast<int>(std::to_string(std::max(total - 1, 0)).size()));
  const ScenarioLoader loader;  // the base scenario parsed once, not once per run
  try {
    ParallelFor(
        pending.size(), options.jobs,
        [&](std::size_t i) {
          ThrowIfCancelled(options.cancel);  // no new runs; the runs in flight stop too
          const SweepRun& run = *pending[i];
          const std::string save_dir =
              options.save_runs ? (out / "runs" / fmt::format("{:0{}}", run.id, width)).string() : std::string();
          const RunOutcome outcome =
              ExecuteRun(spec.scenario, RunLoadOptions(spec, params, run, options.search_dirs), save_dir, &loader,
                         options.cancel);
          const std::string wall = outcome.has_report ? FormatNumber(outcome.report.wall_time) : "";
          journal.Append(SummaryRow(run.id, run.values, outcome, estimation) + "," + wall + "\n");
          if (!RanToEnd(outcome.status)) ++failed;
          ++done;
        },
        [&] { progress.Tick(done.load(), failed.load(), false); }, progress.Period());
  } catch (const Interrupted&) {
    // The finished runs' rows are made durable: --resume continues from them.
    journal.Close();
    progress.Tick(done.load(), failed.load(), true);
    throw;
  }
  journal.Close();
  progress.Tick(done.load(), failed.load(), true);
  o.ran = done.load();

  // The summary comes from the journal: what is on disk is what counts.
  std::map<int, std::string> final_rows;
  for (auto& [id, line] : ReadJournal(journal_path, header, total))
    if (options.shard.Contains(id)) final_rows.emplace(id, std::move(line));
  const SweepOutcome s = WriteSummaryFiles(out.string(), params, final_rows, estimation);
  o.rows = s.rows;
  o.completed = s.completed;
  o.statuses = s.statuses;
  o.summary_path = s.summary_path;
  WriteStatsCsv(out.string());
  for (const auto& r : runs)
    if (options.shard.Contains(r.id) && !final_rows.count(r.id)) o.missing.push_back(r.id);
  return o;
}

}  // namespace mambosim
