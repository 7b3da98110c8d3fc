#include <mambosim/sweep/journal.h>

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>

#include <mambosim/io/console.h>
#include <mambosim/io/io_error.h>
#include <mambosim/io/posix_file.h>
#include <mambosim/io/number_format.h>
#include <mambosim/io/text_file.h>
#include <mambosim/sweep/summary.h>

namespace mambosim {

namespace {

// At most one sync per kSyncInterval while runs are finishing (rows arriving meanwhile share
// it); the last one comes at once when the journal closes. A sync's kernel CPU is taken from the
// runs (docs/design.md §14); a crash loses at most the rows of the last interval, which --resume
// re-runs.
constexpr auto kSyncInterval = std::chrono::milliseconds(50);

}  // namespace

std::string JournalHeader(const std::vector<std::string>& parameters, bool estimation) {
  return CsvLine(SummaryHeader(parameters, estimation)) + "," + kWallColumn;
}

Journal::Journal(std::string path, std::function<void()> prologue) : path_(std::move(path)) {
  writer_ = std::thread([this, prologue = std::move(prologue)] {
    try {
      prologue();
      fd_ = ::open(path_.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
      if (fd_ < 0) ThrowIoError("cannot open", path_);
    } catch (...) {
      const std::lock_guard<std::mutex> lock(mutex_);
      error_ = std::current_exception();
      return;
    }
    WriteLoop();
  });
}

Journal::~Journal() {
  try {
    Close();
  } catch (...) {  // already failing: the first error is the one reported
  }
}

void Journal::Append(const std::string& line) {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (error_) std::rethrow_exception(error_);
  pending_ += line;
  cv_.notify_one();
}

void Journal::Close() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    closing_ = true;
    cv_.notify_one();
  }
  if (writer_.joinable()) writer_.join();
  if (fd_ >= 0) {
    ::close(fd_);
    fd_ = -1;
  }
  if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
}

void Journal::WriteLoop() {
  std::unique_lock<std::mutex> lock(mutex_);
  auto last_sync = std::chrono::steady_clock::now() - kSyncInterval;
  for (;;) {
    cv_.wait(lock, [this] { return !pending_.empty() || closing_; });
    cv_.wait_until(lock, last_sync + kSyncInterval, [this] { return closing_; });
    if (pending_.empty()) return;  // closing, nothing left
    std::string batch;
    batch.swap(pending_);
    lock.unlock();
    try {
      WriteAll(fd_, batch, path_);
      if (::fdatasync(fd_) != 0) ThrowIoError("cannot sync", path_);
      last_sync = std::chrono::steady_clock::now();
    } catch (...) {
      lock.lock();
      error_ = std::current_exception();
      return;
    }
    lock.lock();
  }
}

std::map<int, std::string> ReadJournal(const std::string& path, const std::string& header, int total, int* ignored,
                                       std::vector<int>* repeated) {
  std::map<int, std::string> rows;
  const std::string text = ReadInputFile(path);
  std::size_t pos = 0;
  bool first = true;
  int bad = 0;
  std::vector<std::string> fields;
  std::vector<std::string> header_fields;
  SplitCsvLine(header, header_fields);
  while (pos < text.size()) {
    const std::size_t nl = text.find('\n', pos);
    if (nl == std::string::npos) {  // truncated last line
      ++bad;
      break;
    }
    const std::string line = text.substr(pos, nl - pos);
    pos = nl + 1;
    if (first) {
      if (line != header)
        throw std::runtime_error(fmt::format("{}: its header does not match this sweep's columns", path));
      first = false;
      continue;
    }
    char* end = nullptr;
    if (!SplitCsvLine(line, fields) || fields.size() != header_fields.size() || fields[0].empty()) {
      ++bad;
      continue;
    }
    const long id = std::strtol(fields[0].c_str(), &end, 10);
    if (*end != '\0' || id < 0 || id >= total) {
      ++bad;
      continue;
    }
    const auto [it, fresh] = rows.insert_or_assign(static_cast<int>(id), line);
    if (!fresh && repeated && std::find(repeated->begin(), repeated->end(), it->first) == repeated->end())
      repeated->push_back(it->first);
  }
  if (ignored) *ignored = bad;
  return rows;
}

std::string JournalRowProblem(const std::string& line, const std::vector<std::string>& parameters, bool estimation) {
  std::vector<std::string> f;
  if (!SplitCsvLine(line, f) || f.size() != SummaryHeader(parameters, estimation).size() + 1)
    return "not a row of this sweep";
  const std::size_t status_col = StatusColumn(parameters);
  const std::string& status = f[status_col];
  const bool flown = status == kStatusCompleted || status == kStatusLanded || status == "diverged" ||
                     status == "crashed" || status == "integrator_failed" || status == "controller_failed";
  if (!flown && status != kStatusConfigError && status != kStatusIoError && status != kStatusError)
    return fmt::format("status '{}' is not a run status", Printable(status));
  // A number as this program writes it (FormatNumber): shortest round-trip text, or empty for a
  // value that is not finite.
  auto canonical = [](const std::string& s, bool integer) {
    if (s.empty()) return true;
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(s.c_str(), &end);
    return end == s.c_str() + s.size() && errno == 0 && std::isfinite(v) && FormatNumber(v, integer) == s;
  };
  const auto& metrics = SummaryMetrics(estimation);
  bool samples = false;
  for (std::size_t k = 0; k < metrics.size(); ++k) {
    const std::string& v = f[status_col + 1 + k];
    if (!canonical(v, metrics[k]->integer))
      return fmt::format("{}='{}' is not a number", metrics[k]->name, Printable(v));
    if (!flown && !v.empty()) return fmt::format("{} has a value, but a run that is {} has no metrics", metrics[k]->name, status);
    if (std::string_view(metrics[k]->name) == "samples") {
      if (flown && v.empty()) return "samples is empty in a run that flew";  // a count, always written
      samples = v != "" && v != "0";
    }
  }
  if (RanToEnd(status) && samples) {
    // The estimation metrics are empty together in a run that flew no estimator (SummaryRow).
    int estimation_cells = 0, estimation_empty = 0;
    for (std::size_t k = 0; k < metrics.size(); ++k) {
      const bool empty = f[status_col + 1 + k].empty();
      if (metrics[k]->group == MetricGroup::kEstimation) {
        ++estimation_cells;
        estimation_empty += empty ? 1 : 0;
      } else if (empty) {
        return fmt::format("{} is empty in a {} run", metrics[k]->name, status);
      }
    }
    if (estimation_empty != 0 && estimation_empty != estimation_cells)
      return fmt::format("{} of its {} estimation metrics are empty in a {} run (none or all are)", estimation_empty,
                         estimation_cells, status);
  }
  if (!canonical(f.back(), false)) return fmt::format("{}='{}' is not a number", kWallColumn, Printable(f.back()));
  return "";
}

int DropInvalidRows(std::map<int, std::string>& rows, const std::vector<std::string>& parameters,
                    const std::vector<int>& repeated, const std::string& journal_path, bool estimation) {
  int dropped = 0;
  for (auto it = rows.begin(); it != rows.end();) {
    const bool twice = std::find(repeated.begin(), repeated.end(), it->first) != repeated.end();
    const std::string problem = twice ? "it holds more than one row for this run" : JournalRowProblem(it->second, parameters, estimation);
    if (problem.empty()) {
      ++it;
      continue;
    }
    PrintDiagnostic("mambosim: {}: the row of run {} is not one this program wrote ({}); row ignored, the run "
                    "counts as not done\n",
                    journal_path, it->first, problem);
    it = rows.erase(it);
    ++dropped;
  }
  return dropped;
}

int DropMismatchedRows(std::map<int, std::string>& rows, const std::vector<std::string>& params,
                       const std::function<bool(int, std::size_t, const std::string&)>& expected,
                       const std::string& journal_path) {
  int dropped = 0;
  std::vector<std::string> fields;
  for (auto it = rows.begin(); it != rows.end();) {
    SplitCsvLine(it->second, fields);
    std::size_t bad = params.size();
    for (std::size_t c = 0; c < params.size() && bad == params.size(); ++c)
      if (!expected(it->first, c, fields[1 + c])) bad = c;
    if (bad == params.size()) {
      ++it;
      continue;
    }
    PrintDiagnostic("mambosim: {}: the row of run {} has {}={}, which is not that run's value (sweep.json); "
               "row ignored, the run counts as not done\n", journal_path, it->first, params[bad], fields[1 + bad]);
    it = rows.erase(it);
    ++dropped;
  }
  return dropped;
}

}  // namespace mambosim
