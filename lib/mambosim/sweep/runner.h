#pragma once
/// Running a sweep: its shard's runs on the worker pool (thread_pool.h), each row appended to the
/// crash-safe journal (journal.h; --resume continues from it), summary.csv and stats.csv from the
/// journal at the end. Shards (shard.h) are united by merge (merge.h). The output directory of a
/// sweep holds:
///   sweep.json    the sweep's fingerprint, shard, parameters and expanded run list (sweep_json.h;
///                 merge and resume check it)
///   journal.csv   one line per finished run, appended and fsync'ed as each run ends (any order);
///                 columns of summary.csv plus wall_time_s; a truncated last line is ignored
///   summary.csv   built from the journal at the end: header + one row per run, sorted by run id;
///                 only deterministic columns, so it is byte-identical whatever --jobs or sharding
///   timing.csv    run_id, wall_time_s (simulation wall time, s), same order
///   runs/<id>/    per-run outputs, with --save-runs only

#include <string>
#include <vector>

#include <mambosim/sweep/shard.h>
#include <mambosim/sweep/summary.h>
#include <mambosim/sweep/sweep.h>

namespace mambosim {

struct SweepOptions {
  int jobs = 0;                         // worker threads; 0: all cores
  std::string out_dir;                  // created if needed
  Shard shard;
  bool resume = false;                  // keep the runs already in out_dir's journal
  bool save_runs = false;               // write out_dir/runs/<id>/ for every run
  bool progress = true;                 // progress on stderr (a bar on a TTY, else lines)
  std::vector<std::string> search_dirs; // for --controller NAME (LoadOptions::search_dirs)
  const CancellationToken* cancel = nullptr;  // once cancelled: no new runs, the runs in flight stop
};

/// Run (the shard of) a sweep into options.out_dir. Checks the parameters first
/// (CheckSweepParameters: a ConfigError fails the whole sweep); after that every failure is a
/// row. Throws std::runtime_error if out_dir holds another sweep, or holds results without
/// --resume.
SweepOutcome RunSweep(const SweepSpec& spec, const SweepOptions& options);

}  // namespace mambosim
