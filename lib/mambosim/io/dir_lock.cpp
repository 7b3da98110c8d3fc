#include <mambosim/io/dir_lock.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <initializer_list>
#include <string_view>
#include <system_error>

#include <fmt/format.h>

#include <mambosim/io/atomic_file.h>
#include <mambosim/io/config_error.h>
#include <mambosim/io/io_error.h>

namespace mambosim {
namespace fs = std::filesystem;

namespace {

// pid from "NAME.mambosim-tmp.PID" (AtomicFile's temporaries), or 0 when the name is not one.
long TemporaryPid(const std::string& name) {
  const std::string_view marker = kTemporaryMarker;
  const auto pos = name.rfind(marker);
  if (pos == std::string::npos || pos == 0) return 0;
  const std::string digits = name.substr(pos + marker.size());
  if (digits.empty() || digits.size() > 9 || digits.find_first_not_of("0123456789") != std::string::npos) return 0;
  return std::strtol(digits.c_str(), nullptr, 10);
}

bool ProcessExists(long pid) { return ::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH; }

}  // namespace

DirectoryLock::DirectoryLock(const std::string& dir) : path_((fs::path(dir) / kLockFileName).string()) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw IoError(fmt::format("cannot create directory {}: {}", dir, ec.message()), ec.value());
  for (;;) {
    // Never through a link (a symlink planted as the lock would have its target, anywhere,
    // overwritten with a pid, or created outside DIR when dangling), and never a FIFO or device
    // (O_NONBLOCK: opening a FIFO does not wait for a writer): only a regular file inside DIR.
    fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW | O_NONBLOCK, 0644);
    if (fd_ < 0) {
      if (errno == ELOOP)
        throw IoError(fmt::format("cannot create lock file {}: it is a symbolic link (remove it; mambosim "
                                  "creates the lock file itself)",
                                  path_),
                      ELOOP);
      ThrowIoError("cannot create lock file", path_);
    }
    struct stat opened {};
    if (::fstat(fd_, &opened) != 0 || !S_ISREG(opened.st_mode)) {
      ::close(fd_);
      fd_ = -1;
      throw IoError(fmt::format("cannot create lock file {}: it is not a regular file (remove it; mambosim "
                                "creates the lock file itself)",
                                path_),
                    EEXIST);
    }
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      const int err = errno;
      char pid[32] = {};
      const ssize_t n = ::pread(fd_, pid, sizeof pid - 1, 0);
      ::close(fd_);
      fd_ = -1;
      if (err == EWOULDBLOCK) {
        throw IoError(fmt::format("{} is being written by another mambosim process{}; wait for it to finish or "
                                  "choose another --out",
                                  dir, n > 0 ? fmt::format(" (pid {})", std::string(pid, static_cast<std::size_t>(n))) : ""),
                      err);
      }
      errno = err;
      ThrowIoError("cannot lock", path_);
    }
    // The previous holder may have unlinked the file between our open and our flock: then the
    // lock is on a file nobody else can find; take a fresh one.
    struct stat held {}, named {};
    if (::fstat(fd_, &held) == 0 && ::lstat(path_.c_str(), &named) == 0 && held.st_ino == named.st_ino &&
        held.st_dev == named.st_dev)
      break;
    ::close(fd_);
    fd_ = -1;
  }
  const std::string pid = std::to_string(::getpid());
  if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, pid.data(), pid.size(), 0) != static_cast<ssize_t>(pid.size())) {
    const int err = errno;
    ::unlink(path_.c_str());
    ::close(fd_);
    errno = err;
    ThrowIoError("cannot write lock file", path_);
  }
  RemoveStaleTemporaries(dir);
}

DirectoryLock::~DirectoryLock() {
  if (fd_ < 0) return;
  ::unlink(path_.c_str());  // while still holding the lock: see the constructor
  ::close(fd_);
}

void CheckOutputKind(const std::string& dir, OutputKind kind) {
  struct Kind {
    OutputKind kind;
    const char* what;
    std::initializer_list<const char*> marks;
  };
  static const Kind kKinds[] = {
      {OutputKind::kRun, "a run's outputs", {"metrics.json", "resolved.yaml", "timeseries.csv", "timeseries.npy"}},
      {OutputKind::kSweep, "a sweep's results", {"sweep.json", "journal.csv"}},
      {OutputKind::kTune, "a tune's results", {"tune.json", "history.csv"}},
  };
  const char* want = "";
  for (const Kind& k : kKinds)
    if (k.kind == kind) want = k.what;
  for (const Kind& k : kKinds) {
    if (k.kind == kind) continue;
    for (const char* mark : k.marks) {
      std::error_code ec;
      if (fs::symlink_status(fs::path(dir) / mark, ec).type() == fs::file_type::not_found) continue;
      throw ConfigError(dir, 0, "",
                        fmt::format("holds {} ({}), so it cannot take {} too: choose another --out", k.what, mark, want));
    }
  }
}

int RemoveStaleTemporaries(const std::string& dir) {
  int removed = 0;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const long pid = TemporaryPid(it->path().filename().string());
    if (pid <= 0 || pid == ::getpid() || ProcessExists(pid)) continue;
    std::error_code rm;
    if (it->is_regular_file(rm) && fs::remove(it->path(), rm)) ++removed;
  }
  return removed;
}

}  // namespace mambosim
