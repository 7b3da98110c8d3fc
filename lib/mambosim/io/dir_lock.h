#pragma once
/// One writer per output directory: run, sweep, merge and reference outputs are written by the
/// process holding the directory's lock, so two commands aimed at the same --out never mix their
/// files (docs/design.md §8).

#include <string>

namespace mambosim {

/// Name of the lock file inside a locked directory; it exists only while the lock is held.
inline constexpr const char* kLockFileName = ".mambosim.lock";

/// Creates `dir` (and parents) and takes an exclusive flock(2) on `dir`/.mambosim.lock without
/// waiting: if another process holds it, throws IoError "DIR is being written by another mambosim
/// process (pid P)". Then removes stale temporaries (RemoveStaleTemporaries). The destructor
/// removes the lock file and releases the lock. The lock file is unlinked only by its holder, and
/// a lock taken on a file that was unlinked meanwhile is retried, so two holders are impossible.
class DirectoryLock {
 public:
  explicit DirectoryLock(const std::string& dir);
  ~DirectoryLock();
  DirectoryLock(const DirectoryLock&) = delete;
  DirectoryLock& operator=(const DirectoryLock&) = delete;

 private:
  std::string path_;
  int fd_ = -1;
};

/// What a command's output directory holds: one run's set, one sweep, or one tune.
enum class OutputKind { kRun, kSweep, kTune };

/// Refuses (ConfigError naming `dir`: exit 2) to write `kind` into a directory that holds another
/// kind's outputs (a run into a sweep's directory, a tune into a sweep's, a sweep into a tune's):
/// their files would mix, and resume, merge and compare would read the wrong ones. Marks: a run's
/// metrics.json, resolved.yaml or time series; a sweep's sweep.json or journal.csv; a tune's
/// tune.json or history.csv. Subdirectories (a sweep's runs/, a tune's sweeps) are not looked at.
void CheckOutputKind(const std::string& dir, OutputKind kind);

/// Removes `dir`/NAME.mambosim-tmp.PID files (AtomicFile's temporaries, io/atomic_file.h) whose process PID no longer
/// exists: what a killed or crashed writer left. Returns how many were removed. Temporaries of
/// live processes are left alone.
int RemoveStaleTemporaries(const std::string& dir);

}  // namespace mambosim
