#pragma once
// Exit codes (docs/cli.md "Exit codes"), and the one place an exception a command ends with becomes a
// message and one of them:
//   0 success; 1 a run ended early / a regression failed / a sweep had failing runs;
//   2 bad input (configuration or command line); 3 internal error; 4 I/O error (disk full, permission
//   denied, ...); 128 + signal number when interrupted (130 SIGINT, 143 SIGTERM).

#include <exception>

#include <mambosim/io/io_error.h>

namespace mambosim::app {

inline constexpr int kExitOk = 0;
inline constexpr int kExitRunFailed = 1;
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitInternal = 3;
inline constexpr int kExitIoError = 4;
inline constexpr int kExitInterruptedBase = 128;  // + signal number

/// The process's cancellation token: SIGINT and SIGTERM cancel it (main installs the handlers
/// with it), and every command passes it to the runs, sweeps and tunes it starts.
CancellationToken& Interrupts();

/// Print what `error` (a command's exception, not a CLI11 parse error) says on stderr, and return
/// its exit code: ConfigError 2; IoError and std::filesystem::filesystem_error 4; Interrupted
/// 128 + signal; std::logic_error (a failed MAMBOSIM_CHECK, an out-of-range index), std::bad_alloc
/// (every input size is bounded, so exhausted memory is a bug too) and anything that is not a
/// std::exception 3, "internal error"; any other std::exception 2. Once Interrupts() is cancelled
/// (SIGINT/SIGTERM) every failure is the interruption's (a read cut short with EINTR, say).
int ExitForException(const std::exception_ptr& error);

}  // namespace mambosim::app
