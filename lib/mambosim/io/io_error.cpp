#include <mambosim/io/io_error.h>
#include <mambosim/io/config_error.h>

#include <csignal>
#include <cerrno>
#include <cstring>

#include <fmt/format.h>

namespace mambosim {

ConfigError::ConfigError(std::string file, int line, std::string key, const std::string& what)
    : std::runtime_error(fmt::format("{}{}: {}{}", file, line > 0 ? fmt::format(":{}", line) : "",
                                     key.empty() ? "" : key + ": ", what)),
      file_(std::move(file)),
      line_(line),
      key_(std::move(key)) {}

namespace {

// The token the handlers cancel: set once, before they are installed; read only by them.
std::atomic<CancellationToken*> g_handled_token{nullptr};
static_assert(std::atomic<CancellationToken*>::is_always_lock_free);

void RecordSignal(int signal) {
  if (CancellationToken* t = g_handled_token.load(std::memory_order_relaxed)) t->cancel(signal);
}

}  // namespace

void ThrowIoError(const std::string& what, const std::string& path) {
  const int err = errno;
  throw IoError(fmt::format("{} {}: {}", what, path, std::strerror(err)), err);
}

void InstallInterruptHandlers(CancellationToken& token) {
  g_handled_token.store(&token, std::memory_order_relaxed);
  struct sigaction sa {};
  sa.sa_handler = RecordSignal;
  sigemptyset(&sa.sa_mask);
  // No SA_RESTART: a blocking call (open of a FIFO, a read) returns EINTR, so nothing hangs on the
  // first signal; the writes retry on EINTR, and main() reports any failure after a signal as the
  // interruption.
  sa.sa_flags = SA_RESETHAND;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

}  // namespace mambosim
