#pragma once
/// Failures of the machine rather than of the input: a file system that refuses a write (disk
/// full, permission denied, read-only), an output directory another process is writing, and an
/// interruption by a signal. The command line gives each its own exit code (docs/cli.md "Exit codes").

#include <atomic>
#include <csignal>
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

/// A request to stop a long operation (a run, a sweep, a tune), passed in by whoever starts it
/// and checked by the work at its safe points (each sample of a run, each run of a sweep). The
/// CLI's signal handlers cancel the process's token; the Python binding makes one per call and
/// cancels it when KeyboardInterrupt arrives; two operations with two tokens stop independently.
/// cancel() is one store into a lock-free atomic: async-signal-safe.
class CancellationToken {
 public:
  /// Ask the work to stop, as `signal` would (SIGINT by default): Interrupted(signal) at its next check.
  void cancel(int signal = SIGINT) noexcept { signal_.store(signal, std::memory_order_relaxed); }
  bool cancelled() const noexcept { return signal() != 0; }
  /// The signal it was cancelled with, 0 if it was not.
  int signal() const noexcept { return signal_.load(std::memory_order_relaxed); }
  /// Throws Interrupted(signal()) if cancelled.
  void ThrowIfCancelled() const {
    if (const int s = signal(); s != 0) throw Interrupted(s);
  }
  /// Clears the request (for a token used again).
  void Reset() noexcept { signal_.store(0, std::memory_order_relaxed); }

 private:
  std::atomic<int> signal_{0};
  static_assert(std::atomic<int>::is_always_lock_free, "cancel() must be async-signal-safe");
};

/// ThrowIfCancelled on `token` when there is one (nullptr: the work cannot be cancelled).
inline void ThrowIfCancelled(const CancellationToken* token) {
  if (token != nullptr) token->ThrowIfCancelled();
}

/// Install handlers for SIGINT and SIGTERM that cancel `token` with the signal (a second signal of
/// the same kind kills the process as usual, SA_RESETHAND). `token` must outlive the process's
/// handling of signals (the CLI's lives in main's translation unit).
void InstallInterruptHandlers(CancellationToken& token);

}  // namespace mambosim
