#pragma once
/// Reading input files and checking input text: every configuration, sweep, baseline, journal and
/// metrics file is read with ReadInputFile, and every name or value that reaches a JSON or CSV
/// output passes Utf8Problem first.

#include <cstddef>
#include <string>
#include <string_view>

namespace mambosim {

/// The whole of the regular file `path`. Throws ConfigError (file `path`, no line) saying why not:
/// the system's reason (no such file, permission denied, too many levels of symbolic links, ...),
/// or what the path is when it is not a regular file (a directory, a FIFO, a device). A FIFO or a
/// device is refused before anything is read from it, so nothing ever blocks on it.
std::string ReadInputFile(const std::string& path);

/// "" if `path` is (or links to) a regular file, else why not, for "cannot open" messages: the
/// system's reason ("no such file or directory", "too many levels of symbolic links", "permission
/// denied") or what it is ("a directory, not a regular file", "a FIFO (named pipe), not a regular
/// file"). Only stat(2): nothing is opened, so a FIFO never blocks.
std::string RegularFileProblem(const std::string& path);

/// Whether anything is at `path`: a file, a directory, a FIFO, or a link (also one that dangles or
/// loops, which std::filesystem::exists reports as absent or throws for). A file there that cannot
/// be read is then refused by ReadInputFile with its reason, instead of being taken as absent
/// (and replaced) or failing with a raw library message.
bool PathPresent(const std::string& path) noexcept;

/// Where `text` stops being valid UTF-8 (RFC 3629: no overlong forms, no surrogates, nothing above
/// U+10FFFF), or std::string_view::npos when all of it is valid.
std::size_t InvalidUtf8Offset(std::string_view text);

/// "" if `text` is valid UTF-8, else what is wrong and where, e.g. "invalid UTF-8 (byte 0xFF at
/// byte 3)"; JSON outputs (metrics.json, sweep.json) can hold only UTF-8.
std::string Utf8Problem(std::string_view text);

/// `text` with every byte that is not printable ASCII or valid UTF-8 shown as \xNN, for messages.
/// With `keep_lines`, line breaks and tabs stay (a Python traceback's lines).
std::string Printable(std::string_view text, bool keep_lines = false);

}  // namespace mambosim
