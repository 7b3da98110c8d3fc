#pragma once
/// Parallel sweep runner: a std::thread worker pool, a crash-safe journal (--resume), shards
/// (--shard K/N) and merge. The output directory of a sweep holds:
///   sweep.json    the sweep's fingerprint, shard and expanded run list (merge and resume check it)
///   journal.csv   one line per finished run, appended and fsync'ed as each run ends (any order);
///                 columns of summary.csv plus wall_time_s; a truncated last line is ignored
///   summary.csv   built from the journal at the end: header + one row per run, sorted by run id;
///                 only deterministic columns, so it is byte-identical whatever --jobs or sharding
///   timing.csv    run_id, wall_time_s (simulation wall time, s), same order
///   runs/<id>/    per-run outputs, with --save-runs only

#include <cstddef>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "sweep/sweep.h"

namespace mambosim {

/// A deterministic 1/N slice of the runs: run id `id` belongs to shard K (1-based) iff
/// id % N == K - 1. Shard 1/1 is the whole sweep.
struct Shard {
  int index = 1;  // K, 1-based
  int count = 1;  // N
  bool Contains(int id) const { return id % count == index - 1; }
};

/// Parse "K/N" with 1 ≤ K ≤ N. Throws ConfigError (file "--shard") otherwise.
Shard ParseShard(const std::string& text);

struct SweepOptions {
  int jobs = 0;                         // worker threads; 0: all cores
  std::string out_dir;                  // created if needed
  Shard shard;
  bool resume = false;                  // keep the runs already in out_dir's journal
  bool save_runs = false;               // write out_dir/runs/<id>/ for every run
  bool progress = true;                 // progress on stderr (a bar on a TTY, else lines)
  std::vector<std::string> search_dirs; // for --controller NAME (LoadOptions::search_dirs)
};

/// Rows per status and where the summary went.
struct SweepOutcome {
  int total = 0;      // runs in the whole sweep
  int selected = 0;   // runs in this shard
  int skipped = 0;    // already in the journal (--resume)
  int ran = 0;        // run by this call
  int rows = 0;       // rows in summary.csv
  int completed = 0;  // rows with status completed
  std::vector<int> missing;             // run ids of the shard with no row (merge: of the sweep)
  std::map<std::string, int> statuses;  // rows per status
  std::string summary_path;
  /// Every run of the slice has a row, and every row completed.
  bool AllCompleted() const { return missing.empty() && completed == rows; }
};

/// Run (the shard of) a sweep into options.out_dir. Checks the parameters first
/// (CheckSweepParameters: a ConfigError fails the whole sweep); after that every failure is a
/// row. Throws std::runtime_error if out_dir holds another sweep, or holds results without
/// --resume.
SweepOutcome RunSweep(const SweepSpec& spec, const SweepOptions& options);

/// Union of shard directories into `out_dir` (an unsharded sweep directory: summary.csv is
/// byte-identical to the unsharded run's). Throws ConfigError if the directories come from
/// different sweeps or share run ids; ids none of them has are listed in `missing`.
SweepOutcome MergeSweeps(const std::vector<std::string>& dirs, const std::string& out_dir);

/// Worker threads used for `jobs` (0: std::thread::hardware_concurrency(), at least 1).
int ResolveJobs(int jobs);

/// Call task(i) for every i in [0, n) on `jobs` threads (each i once, in no fixed order); calls
/// tick() on the calling thread about every tick_period seconds and once at the end. If a task
/// throws, no new tasks start and the first exception is re-thrown after all threads joined.
void ParallelFor(std::size_t n, int jobs, const std::function<void(std::size_t)>& task,
                 const std::function<void()>& tick = {}, double tick_period = 1.0);

/// Write `content` to `path` durably: temp file, fsync, rename, and (unless told not to) fsync of
/// the directory, which makes the new name itself durable.
void WriteFileDurable(const std::string& path, const std::string& content, bool sync_directory = true);

}  // namespace mambosim
