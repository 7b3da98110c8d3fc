#include <mambosim/sweep/merge.h>

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <fmt/format.h>

#include <mambosim/io/atomic_file.h>
#include <mambosim/scenario/config.h>
#include <mambosim/io/dir_lock.h>
#include <mambosim/io/text_file.h>
#include <mambosim/sweep/journal.h>
#include <mambosim/sweep/stats.h>
#include <mambosim/sweep/summary.h>
#include <mambosim/sweep/sweep_json.h>

namespace mambosim {
namespace fs = std::filesystem;

SweepOutcome MergeSweeps(const std::vector<std::string>& dirs, const std::string& out_dir) {
  if (dirs.empty()) throw ConfigError("merge", 0, "", "no shard directories given");
  std::vector<SweepManifest> meta;
  for (const auto& d : dirs) {
    std::error_code ec;
    if (fs::equivalent(d, out_dir, ec) && !ec)
      throw ConfigError(d, 0, "", "--out must not be one of the shard directories");
    meta.push_back(ReadSweepManifest(d));
  }
  const SweepManifest& ref = meta.front();
  const std::string& fingerprint = ref.fingerprint;
  for (std::size_t i = 1; i < dirs.size(); ++i) {
    if (meta[i].fingerprint != fingerprint)
      throw ConfigError(meta[i].path, 0, "fingerprint",
                        fmt::format("from a different sweep ({}, fingerprint {}) than {} ({}, fingerprint {})",
                                    meta[i].sweep_file, meta[i].fingerprint, dirs[0], ref.sweep_file, fingerprint));
    // The same sweep flown by a version before summary.csv carried the estimation metrics.
    if (meta[i].estimation != ref.estimation)
      throw ConfigError(meta[i].path, 0, "columns",
                        fmt::format("{} the estimation metrics and {} {} them: shards of one sweep flown by two "
                                    "versions; fly the shard again",
                                    meta[i].estimation ? "has" : "lacks", dirs[0], ref.estimation ? "has" : "lacks"));
  }
  // One fingerprint is one sweep: every shard's sweep.json must then say the same of it (an edited
  // one would otherwise decide the run count, and list runs missing that no shard can have).
  for (std::size_t i = 0; i < dirs.size(); ++i) {
    const SweepManifest& m = meta[i];
    if (m.has_runs && m.runs.size() != static_cast<std::size_t>(m.total_runs))
      throw ConfigError(m.path, 0, "total_runs",
                        fmt::format("{} runs, but its run list holds {}: an edited sweep.json", m.total_runs, m.runs.size()));
    auto differs = [&](const char* key, const std::string& what) {
      throw ConfigError(m.path, 0, key,
                        fmt::format("{} from that of {} although the fingerprints agree: an edited sweep.json", what,
                                    ref.path));
    };
    if (m.total_runs != ref.total_runs)
      differs("total_runs", fmt::format("{} runs, which differs ({})", m.total_runs, ref.total_runs));
    if (m.parameters != ref.parameters) differs("parameters", "its parameter columns differ");
    if (m.has_runs && ref.has_runs) {
      for (std::size_t k = 0; k < m.runs.size(); ++k)
        if (m.runs[k].id != ref.runs[k].id || RunKey(m.runs[k].controller, m.runs[k].overrides) !=
                                                  RunKey(ref.runs[k].controller, ref.runs[k].overrides))
          differs("runs", fmt::format("its run list entry {} differs", k));
    }
  }
  const int total = ref.total_runs;
  const std::vector<std::string>& params = ref.parameters;
  const std::string header = JournalHeader(params, ref.estimation);

  // Like sweep, merge never replaces another sweep's results: DIR may be new, or hold this very
  // sweep merged before (its rows are kept: re-merging after more shards finished, or after
  // `sweep --resume --out DIR` flew the missing runs, loses nothing).
  const DirectoryLock lock(out_dir);
  CheckOutputKind(out_dir, OutputKind::kSweep);
  std::vector<std::string> sources = dirs;
  const fs::path out_json = fs::path(out_dir) / "sweep.json";
  if (PathPresent(out_json.string()) || PathPresent((fs::path(out_dir) / "journal.csv").string())) {
    const SweepManifest was = ReadSweepManifest(out_dir);
    if (was.fingerprint != fingerprint || was.estimation != ref.estimation)
      throw ConfigError(out_json.string(), 0, "fingerprint",
                        fmt::format("--out holds a different sweep ({}, fingerprint {}; the shards are {}); merge "
                                    "does not replace it: choose another --out",
                                    was.sweep_file, was.fingerprint, fingerprint));
    if (was.shard.index != 1 || was.shard.count != 1)
      throw ConfigError(out_json.string(), 0, "shard",
                        fmt::format("--out is shard {}/{} of this sweep, not a merged directory: choose another --out",
                                    was.shard.index, was.shard.count));
    if (PathPresent((fs::path(out_dir) / "journal.csv").string())) sources.push_back(out_dir);
  }

  // What each run id sets, from the run list of sweep.json: a journal row must carry those values.
  auto expected = [&](int id, std::size_t c, const std::string& field) {
    if (static_cast<std::size_t>(id) >= ref.runs.size()) return false;
    const ManifestRun& run = ref.runs[static_cast<std::size_t>(id)];
    if (run.id != id) return false;  // an entry of the wrong shape (id -1) lists no run
    // A block that does not set the `controller` column leaves it empty (the fixed controller runs).
    if (params[c] == "controller") return field.empty() || field == run.controller;
    std::string value;
    const std::string prefix = params[c] + "=";
    for (const auto& ov : run.overrides)
      if (ov.rfind(prefix, 0) == 0) value = ov.substr(prefix.size());
    return field == value;
  };

  std::map<int, std::string> rows;
  std::map<int, std::string> owner;
  std::vector<std::string> duplicates;
  for (const auto& dir : sources) {
    const std::string journal = (fs::path(dir) / "journal.csv").string();
    if (!PathPresent(journal)) throw ConfigError(journal, 0, "", "missing: the shard never started");
    std::vector<int> repeated;
    std::map<int, std::string> found = ReadJournal(journal, header, total, nullptr, &repeated);
    DropInvalidRows(found, params, repeated, journal, ref.estimation);
    DropMismatchedRows(found, params, expected, journal);
    for (auto& [id, line] : found) {
      if (const auto it = rows.find(id); it != rows.end()) {
        // DIR's own rows (it comes last) are those it merged before: the same row twice is fine.
        if (dir != out_dir || it->second != line)
          duplicates.push_back(fmt::format("{} ({} and {})", id, owner[id], dir));
        continue;
      }
      owner[id] = dir;
      rows.emplace(id, std::move(line));
    }
  }
  if (!duplicates.empty()) {
    std::string list;
    for (std::size_t i = 0; i < duplicates.size() && i < 20; ++i) list += (i ? ", " : "") + duplicates[i];
    if (duplicates.size() > 20) list += fmt::format(", ... ({} in all)", duplicates.size());
    throw ConfigError("merge", 0, "", fmt::format("run ids in more than one directory: {}", list));
  }

  WriteFileAtomic((fs::path(out_dir) / "sweep.json").string(), MergedSweepJsonText(ref), Durability::kSyncFile);
  std::string text = header + "\n";
  for (const auto& [id, line] : rows) text += line + "\n";
  WriteFileAtomic((fs::path(out_dir) / "journal.csv").string(), text, Durability::kSyncFileAndDirectory);
  SweepOutcome o = WriteSummaryFiles(out_dir, params, rows, ref.estimation);
  WriteStatsCsv(out_dir);
  o.total = o.selected = total;
  for (int id = 0; id < total; ++id)
    if (!rows.count(id)) o.missing.push_back(id);
  return o;
}

}  // namespace mambosim
