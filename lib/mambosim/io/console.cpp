#include <mambosim/io/console.h>

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>

#include <mambosim/io/io_error.h>

namespace mambosim {

namespace {

// errno of the first failed write to stdout (0: none seen): a later flush reports it, since the
// stream's error flag keeps no errno.
int g_stdout_errno = 0;

[[noreturn]] void ThrowStdout(int err) {
  throw IoError(std::string("cannot write standard output: ") + std::strerror(err), err);
}

}  // namespace

void WriteOutput(std::string_view text) {
  if (text.empty()) return;
  errno = 0;
  if (std::fwrite(text.data(), 1, text.size(), stdout) != text.size() || std::ferror(stdout)) {
    const int err = errno != 0 ? errno : EIO;
    if (g_stdout_errno == 0) g_stdout_errno = err;
    ThrowStdout(g_stdout_errno);
  }
}

void FlushOutput() {
  errno = 0;
  const bool flushed = std::fflush(stdout) == 0;
  if (flushed && !std::ferror(stdout)) return;
  const int err = g_stdout_errno != 0 ? g_stdout_errno : errno != 0 ? errno : EIO;
  g_stdout_errno = err;
  ThrowStdout(err);
}

void WriteDiagnostic(std::string_view text) noexcept {
  // Unbuffered, straight to the descriptor: nothing is left in a buffer to fail later, and no
  // stream state changes.
  const char* p = text.data();
  std::size_t left = text.size();
  while (left > 0) {
    const ssize_t n = ::write(STDERR_FILENO, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;
    p += n;
    left -= static_cast<std::size_t>(n);
  }
}

void ReserveStandardDescriptors() noexcept {
  for (int fd = 0; fd <= 2; ++fd) {
    if (::fcntl(fd, F_GETFD) != -1 || errno != EBADF) continue;
    const int opened = ::open("/dev/null", O_RDONLY);  // the lowest free number: `fd`
    if (opened >= 0 && opened != fd) {
      ::dup2(opened, fd);
      ::close(opened);
    }
  }
}

}  // namespace mambosim
