#pragma once
/// The standard streams, written so that their failures have the documented outcome whatever
/// they are (a full disk, /dev/full, a closed descriptor): what a command prints on stdout is its
/// output, and a failure to write it is an I/O error (exit 4); what goes to stderr (progress,
/// warnings, the final error message) is a diagnostic, and a failure to write it never changes
/// the outcome (README "Exit codes").

#include <string_view>

#include <fmt/format.h>

namespace mambosim {

/// Writes `text` to standard output (buffered). Throws IoError "cannot write standard output: …"
/// when the stream has failed: the output is lost, so the command must not report success.
void WriteOutput(std::string_view text);

/// fmt::print to standard output through WriteOutput.
template <typename... Args>
void PrintOutput(fmt::format_string<Args...> format, Args&&... args) {
  WriteOutput(fmt::format(format, std::forward<Args>(args)...));
}

/// Flushes standard output. Throws IoError if that, or any earlier write to it (also one by
/// another writer of the stream, such as CLI11's --help), failed.
void FlushOutput();

/// Writes `text` to standard error, best effort: never throws, whatever stderr is.
void WriteDiagnostic(std::string_view text) noexcept;

/// fmt::print to standard error through WriteDiagnostic (a formatting failure is dropped too).
template <typename... Args>
void PrintDiagnostic(fmt::format_string<Args...> format, Args&&... args) noexcept {
  try {
    WriteDiagnostic(fmt::format(format, std::forward<Args>(args)...));
  } catch (...) {  // out of memory while formatting a message: nothing more to say
  }
}

/// Makes descriptors 0, 1 and 2 refer to something: a closed one is opened on /dev/null, read
/// only, so that writes to it fail (EBADF) instead of the process's first open(2) taking the
/// number and then receiving what was meant for stdout or stderr. Call first thing in main().
void ReserveStandardDescriptors() noexcept;

}  // namespace mambosim
