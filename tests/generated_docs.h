#pragma once
// A generated part of a committed doc (between `begin`, the first words of its opening comment,
// and kGeneratedEnd) must equal what the code generates; MAMBOSIM_WRITE_DOCS=1 rewrites it.

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

namespace mambosim::testing {

inline constexpr const char* kGeneratedEnd = "<!-- End of the generated part. -->\n";

inline std::string ReadDoc(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Expects `doc`'s part from `begin` to kGeneratedEnd to be `generated` + kGeneratedEnd (first
/// rewriting it so when MAMBOSIM_WRITE_DOCS is set); `test` names the binary that rewrites it.
inline void ExpectGeneratedPart(const std::string& doc, const char* begin, const std::string& generated_text,
                                const char* test) {
  const std::string generated = generated_text + kGeneratedEnd;
  const std::string end_marker = kGeneratedEnd;
  std::string written = ReadDoc(doc);
  const std::size_t b0 = written.find(begin), e0 = written.find(end_marker);
  if (std::getenv("MAMBOSIM_WRITE_DOCS")) {
    written = b0 == std::string::npos || e0 == std::string::npos
                  ? written + "\n" + generated
                  : written.substr(0, b0) + generated + written.substr(e0 + end_marker.size());
    std::ofstream(doc, std::ios::binary) << written;
  }
  written = ReadDoc(doc);
  const std::size_t b = written.find(begin), e = written.find(end_marker);
  ASSERT_TRUE(b != std::string::npos && e != std::string::npos)
      << doc << " has no generated part: run MAMBOSIM_WRITE_DOCS=1 build/release/tests/" << test;
  EXPECT_TRUE(written.substr(b, e + end_marker.size() - b) == generated)
      << doc << " differs from what the code generates: rerun MAMBOSIM_WRITE_DOCS=1 build/release/tests/" << test;
}

}  // namespace mambosim::testing
