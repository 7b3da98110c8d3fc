#pragma once
// How a key's bounds and default read in errors, the configuration reference and written YAML:
// one spelling for the scenario archives and the study files' FileReader/FileDocumenter.

#include <fmt/format.h>

#include <limits>
#include <string>
#include <vector>

#include <mambosim/io/number_format.h>
#include <mambosim/schema/archive.h>

namespace mambosim {

/// In an error: "a finite number", "a number ≥ 0", "a number in (0, 0.5]".
inline std::string DescribeBounds(const Bounds& b) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  if (b.lo == -kInf && b.hi == kInf) return "a finite number";
  if (b.hi == kInf) return fmt::format("a number {} {}", b.lo_open ? ">" : "≥", b.lo);
  if (b.lo == -kInf) return fmt::format("a number {} {}", b.hi_open ? "<" : "≤", b.hi);
  return fmt::format("a number in {}{}, {}{}", b.lo_open ? "(" : "[", b.lo, b.hi, b.hi_open ? ")" : "]");
}

/// In a reference table's "allowed" column: "any", "≥ 0", "(0, 0.5]".
inline std::string AllowedBounds(const Bounds& b) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  if (b.lo == -kInf && b.hi == kInf) return "any";
  if (b.hi == kInf) return fmt::format("{} {}", b.lo_open ? ">" : "≥", b.lo);
  if (b.lo == -kInf) return fmt::format("{} {}", b.hi_open ? "<" : "≤", b.hi);
  return fmt::format("{}{}, {}{}", b.lo_open ? "(" : "[", b.lo, b.hi, b.hi_open ? ")" : "]");
}

/// A YAML flow list of shortest round-trip numbers: "[1, 0.5, -2]".
inline std::string FlowList(const std::vector<double>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + FormatShortestString(v[i]);
  return s + "]";
}

}  // namespace mambosim
