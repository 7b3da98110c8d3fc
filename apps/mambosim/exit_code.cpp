#include "exit_code.h"

#include <cstdio>
#include <filesystem>
#include <new>
#include <stdexcept>

#include <fmt/format.h>

#include <mambosim/io/console.h>
#include <mambosim/io/io_error.h>
#include <mambosim/io/text_file.h>
#include <mambosim/scenario/config.h>

namespace mambosim::app {

namespace {

int InterruptedExit(int signal) {
  PrintDiagnostic("mambosim: interrupted (signal {}); finished work is kept, nothing half-written\n", signal);
  return kExitInterruptedBase + signal;
}

}  // namespace

CancellationToken& Interrupts() {
  static CancellationToken token;
  return token;
}

namespace {

int Failed(const char* kind, const char* what, int code) {
  if (const int signal = Interrupts().signal(); signal != 0) return InterruptedExit(signal);
  // Messages may quote a plugin's or a file's bytes: never raw control characters on a terminal.
  PrintDiagnostic("mambosim: {}{}\n", kind, Printable(what, true));
  return code;
}

}  // namespace

int ExitForException(const std::exception_ptr& error) {
  try {
    std::rethrow_exception(error);
  } catch (const ConfigError& e) {
    return Failed("error: ", e.what(), kExitBadInput);
  } catch (const Interrupted& e) {
    return InterruptedExit(e.signal());
  } catch (const IoError& e) {
    return Failed("I/O error: ", e.what(), kExitIoError);
  } catch (const std::filesystem::filesystem_error& e) {
    return Failed("I/O error: ", e.what(), kExitIoError);
  } catch (const std::logic_error& e) {
    return Failed("internal error: ", e.what(), kExitInternal);
  } catch (const std::bad_alloc& e) {
    return Failed("internal error: out of memory: ", e.what(), kExitInternal);
  } catch (const std::exception& e) {
    return Failed("error: ", e.what(), kExitBadInput);
  } catch (...) {
    return Failed("internal error: ", "an exception that is not a std::exception", kExitInternal);
  }
}

}  // namespace mambosim::app
