// The exception a command ends with becomes one exit code of the docs/cli.md "Exit codes" table
// (apps/mambosim/exit_code.cpp). Exit 3, internal error, is what a bug ends in: no input reaches
// it (tests/cli_robustness.sh makes every other code happen through the command line), so the
// mapping is proved here, with the exceptions the code really throws: a failed MAMBOSIM_CHECK, a
// std::vector's out-of-range access, exhausted memory.
#include <cerrno>
#include <csignal>
#include <filesystem>
#include <new>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "exit_code.h"
#include <mambosim/scenario/config.h>
#include <mambosim/io/io_error.h>
#include <mambosim/math/check.h>

namespace mambosim::app {
namespace {

/// The exit code and stderr of a command that ends by throwing what `command` throws.
struct Ending {
  int code;
  std::string stderr_text;
};

template <class Command>
Ending EndingOf(Command command) {
  ::testing::internal::CaptureStderr();
  int code = -1;
  try {
    command();
    ADD_FAILURE() << "the command did not throw";
  } catch (...) {
    code = ExitForException(std::current_exception());
  }
  return {code, ::testing::internal::GetCapturedStderr()};
}

void ExpectEnding(const Ending& e, int code, const std::string& message) {
  EXPECT_EQ(e.code, code) << e.stderr_text;
  EXPECT_EQ(e.stderr_text.rfind("mambosim: " + message, 0), 0u) << e.stderr_text;
}

TEST(ExitForException, AFailedInvariantIsAnInternalError) {
  ExpectEnding(EndingOf([] { MAMBOSIM_CHECK(1 + 1 == 3, "arithmetic"); }), kExitInternal,
               "internal error: MAMBOSIM_CHECK failed: 1 + 1 == 3");
  ExpectEnding(EndingOf([] { (void)std::vector<int>(2).at(2); }), kExitInternal, "internal error: ");
  ExpectEnding(EndingOf([] { throw std::bad_alloc(); }), kExitInternal, "internal error: out of memory");
  ExpectEnding(EndingOf([] { throw 42; }), kExitInternal, "internal error: an exception that is not a std::exception");
}

TEST(ExitForException, EveryOtherKindHasItsOwnCode) {
  ExpectEnding(EndingOf([] { throw ConfigError("s.yaml", 3, "duration", "expected a number"); }), kExitBadInput,
               "error: s.yaml:3: duration: expected a number");
  ExpectEnding(EndingOf([] { throw IoError("cannot write out/metrics.json: No space left on device", ENOSPC); }),
               kExitIoError, "I/O error: cannot write out/metrics.json");
  ExpectEnding(EndingOf([] {
                 throw std::filesystem::filesystem_error("cannot create directory", "/ro/x",
                                                         std::make_error_code(std::errc::read_only_file_system));
               }),
               kExitIoError, "I/O error: ");
  ExpectEnding(EndingOf([] { throw std::runtime_error("journal.csv: malformed row"); }), kExitBadInput,
               "error: journal.csv: malformed row");
  ExpectEnding(EndingOf([] { throw Interrupted(SIGTERM); }), kExitInterruptedBase + SIGTERM, "interrupted (signal 15)");
}

TEST(ExitForException, AfterASignalEveryFailureIsTheInterruption) {
  // A read cut short with EINTR after SIGINT surfaces as some other error: it is reported as 130.
  Interrupts().cancel(SIGINT);
  const Ending e = EndingOf([] { throw std::logic_error("a read returned EINTR"); });
  Interrupts().Reset();
  ExpectEnding(e, kExitInterruptedBase + SIGINT, "interrupted (signal 2)");
}

}  // namespace
}  // namespace mambosim::app
