#pragma once
/// Failures of the machine rather than of the input: a file system that refuses a write (disk
/// full, permission denied, read-only), an output directory another process is writing, and an
/// interruption by a signal. The command line gives each its own exit code (docs/cli.md "Exit codes").

#include <atomic>
#include <stdexcept>
#include <string>

namespace mambosim {

/// A file-system operation failed (errno `error()`, 0 if none applies): exit code 4.
class IoError : public std::runtime_error {
 public:
  IoError(const std::string& what, int error) : std::runtime_error(what), error_(error) {}
  int error() const { return error_; }

 private:
  int error_;
};

/// `what` `path`: strerror(errno), as an IoError carrying errno.
[[noreturn]] void ThrowIoError(const std::string& what, const std::string& path);

/// Thrown where a long operation notices a pending SIGINT/SIGTERM: everything unwinds (temporary
/// files are removed by their owners), nothing half-written is left under a final name.
class Interrupted : public std::exception {
 public:
  explicit Interrupted(int signal) : signal_(signal) {}
  int signal() const { return signal_; }
  const char* what() const noexcept override { return "interrupted"; }

 private:
  int signal_;
};

/// Install handlers for SIGINT and SIGTERM that record the signal (the first one only: a second
/// signal of the same kind kills the process as usual, SA_RESETHAND).
void InstallInterruptHandlers();

/// The signal received (0: none). Async-signal-safe to set, cheap to read.
int PendingInterrupt();

/// Throws Interrupted if a signal was received.
inline void ThrowIfInterrupted() {
  if (const int s = PendingInterrupt(); s != 0) throw Interrupted(s);
}

/// For tests: record `signal` as if it had been received (0 clears it).
void SetPendingInterrupt(int signal);

}  // namespace mambosim
