#pragma once
/// sweep.json, a sweep directory's identity: the sweep's fingerprint, its shard, its parameter
/// and summary columns and the expanded run list. Resume and merge read it back and check it.

#include <string>
#include <vector>

#include <mambosim/sweep/shard.h>
#include <mambosim/sweep/sweep.h>

namespace mambosim {

/// One entry of sweep.json's run list. An entry of the wrong shape reads as id -1 (it lists no run).
struct ManifestRun {
  int id = -1;
  std::string controller;
  std::vector<std::string> overrides;
};

/// The fields of a sweep.json that resume and merge use, each checked for its type.
struct SweepManifest {
  std::string path;              // the sweep.json read
  std::string sweep_file;        // "?" when absent
  std::string name;              // the sweep's `name:`; "" when absent
  std::string fingerprint;       // the expanded sweep: runs, base scenario, resolved probes
  std::string base_fingerprint;  // the same without the random samples' count
  int total_runs = 0;
  Shard shard;
  std::vector<std::string> parameters;  // the parameter columns of summary.csv, in order
  bool estimation = false;              // its columns hold the estimation metrics (SummaryHeader)
  bool has_runs = false;
  std::vector<ManifestRun> runs;
};

/// A run's identity across sweep versions: its controller and overrides.
std::string RunKey(const std::string& controller, const std::vector<std::string>& overrides);

/// The sweep.json text of (the shard of) a sweep whose parameter columns are `parameters` (and
/// whose summary holds the estimation metrics with `estimation`).
std::string SweepJsonText(const SweepSpec& spec, const std::vector<std::string>& parameters,
                          const std::vector<SweepRun>& runs, const std::string& fingerprint,
                          const std::string& base_fingerprint, const Shard& shard, bool estimation = false);

/// DIR/sweep.json, checked: a missing, malformed or foreign file is a ConfigError naming the key.
/// A sweep.json written before the parameter list was stored (no "parameters") has its parameters
/// recovered from "columns", which must then be exactly this version's summary columns.
SweepManifest ReadSweepManifest(const std::string& dir);

/// DIR/sweep.json as the sweep.json of the merged (unsharded) sweep: shard 1/1, the parameter list
/// stored; every other field as it was.
std::string MergedSweepJsonText(const SweepManifest& manifest);

}  // namespace mambosim
