#pragma once
/// journal.csv, a sweep's crash-safe record: the summary.csv columns plus wall_time_s, one line
/// per finished run in the order runs finish, appended and synced as they do (--resume reads it).

#include <condition_variable>
#include <exception>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <mambosim/sweep/summary.h>

namespace mambosim {

/// The journal's first line for these parameter columns (and the estimation metrics' columns with
/// `estimation`: SummaryHeader).
std::string JournalHeader(const std::vector<std::string>& parameters, bool estimation = false);

/// Append-only journal with group commit: workers queue their finished rows and go on flying; a
/// writer thread writes whatever is queued with one write() and makes it durable with fdatasync.
/// A run counts as done only once its row is on disk (that is what --resume reads).
///
/// `prologue` runs first on the writer thread and creates the journal file (with sweep.json,
/// each synced to disk): the first runs fly meanwhile instead of waiting for those syncs
/// (docs/design.md §14). Rows queue until it is done, so none is durable before the files it
/// belongs to.
class Journal {
 public:
  Journal(std::string path, std::function<void()> prologue);
  ~Journal();
  Journal(const Journal&) = delete;
  Journal& operator=(const Journal&) = delete;

  /// Queue one line (with its line break). Throws if an earlier write failed.
  void Append(const std::string& line);

  /// Write and sync everything queued, stop the writer, close. Re-throws a write error.
  void Close();

 private:
  void WriteLoop();

  std::string path_;
  int fd_ = -1;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::string pending_;
  bool closing_ = false;
  std::exception_ptr error_;
  std::thread writer_;
};

/// Journal rows by run id (the last one wins); `header` must match the journal's first line
/// (std::runtime_error otherwise). Lines without a final line break (a write cut short by a
/// crash), malformed lines and ids outside [0, total) are ignored and counted in `ignored`. The
/// ids of which the journal holds more than one row (which a journal this program wrote never
/// does) are added to `repeated`.
std::map<int, std::string> ReadJournal(const std::string& path, const std::string& header, int total,
                                       int* ignored = nullptr, std::vector<int>* repeated = nullptr);

/// "" if the journal row `line` (of a sweep with these parameter columns) holds what this program
/// writes there, else what is wrong: a status that is not a run status, a metric that is not a
/// number in shortest round-trip form (or empty), a run that went its full duration over a
/// non-empty window without every metric, a wall time that is not a number.
/// `estimation`: the sweep's rows carry the estimation metrics (SummaryHeader), empty together in
/// a run that flew no estimator.
std::string JournalRowProblem(const std::string& line, const std::vector<std::string>& parameters,
                              bool estimation = false);

/// Drops the rows that JournalRowProblem finds wrong, and every row of the ids in `repeated`
/// (two rows for one run: neither can be trusted); each is reported on stderr, and its run counts
/// as not done (--resume flies it again; merge lists it missing). Returns how many were dropped.
int DropInvalidRows(std::map<int, std::string>& rows, const std::vector<std::string>& parameters,
                    const std::vector<int>& repeated, const std::string& journal_path, bool estimation = false);

/// Drops the rows whose parameter fields are not what run `id` sets (`expected(id, column, field)`
/// false): a journal edited, or copied from another sweep with the same columns, must not put
/// another run's results under this id. Each dropped row is reported on stderr; its run counts as
/// not done. Returns how many were dropped.
int DropMismatchedRows(std::map<int, std::string>& rows, const std::vector<std::string>& parameters,
                       const std::function<bool(int, std::size_t, const std::string&)>& expected,
                       const std::string& journal_path);

}  // namespace mambosim
