#include <mambosim/sweep/progress.h>

#include <unistd.h>

#include <cstdio>

#include <fmt/format.h>

#include <mambosim/io/console.h>

namespace mambosim {

Progress::Progress(int total, int before, bool enabled)
    : total_(total), before_(before), enabled_(enabled && total > before), tty_(::isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()), last_print_(start_) {}

void Progress::Tick(int done, int failed, bool final) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (!tty_ && !final && now - last_print_ < std::chrono::seconds(5)) return;
  last_print_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double rate = elapsed > 0.0 ? done / elapsed : 0.0;
  const int finished = before_ + done;
  const int remaining = total_ - finished;
  const std::string eta = rate > 0.0 ? Clock(remaining / rate) : "--:--";
  const std::string fails = failed ? fmt::format(", {} not completed", failed) : "";
  if (tty_) {
    constexpr int kWidth = 30;
    const int filled = total_ > 0 ? kWidth * finished / total_ : kWidth;
    PrintDiagnostic("\r[{}{}] {}/{} runs  {:.2f} runs/s  {} {}{}   ", std::string(filled, '#'),
               std::string(kWidth - filled, '.'), finished, total_, rate, final ? "took" : "ETA",
               final ? Clock(elapsed) : eta, fails);
    if (final) PrintDiagnostic("\n");
  } else {
    PrintDiagnostic("sweep: {}/{} runs ({:.0f}%), {:.2f} runs/s, {} {}{}\n", finished, total_,
               total_ > 0 ? 100.0 * finished / total_ : 100.0, rate, final ? "took" : "ETA",
               final ? Clock(elapsed) : eta, fails);
  }
}

std::string Progress::Clock(double s) {
  const long t = static_cast<long>(s + 0.5);
  return t >= 3600 ? fmt::format("{}:{:02}:{:02}", t / 3600, t / 60 % 60, t % 60)
                   : fmt::format("{}:{:02}", t / 60, t % 60);
}

}  // namespace mambosim
