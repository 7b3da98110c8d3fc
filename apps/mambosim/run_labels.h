#pragma once
// Short labels of run directories (compare's columns, view's legend; scripts/plot.py labels its
// curves by the same rule).

#include <string>
#include <vector>

namespace mambosim::app {

/// What a label is made of, per run: its directory, and metrics.json's scenario and controller.
struct LabelledRun {
  std::string dir, scenario, controller;
};

/// A label per run, from what differs between the runs: the scenario when the runs fly different
/// scenarios, the controller, then each resolved.yaml value that differs (keys inside the
/// controller section only when the controllers are the same; none when the scenarios differ,
/// whose name says it). When that is more than kMaxLabelKeys keys or longer than kMaxLabelLength
/// characters, the run directory's name instead. Numbered ("#2") when two runs are alike.
std::vector<std::string> ShortLabels(const std::vector<LabelledRun>& runs);

inline constexpr std::size_t kMaxLabelKeys = 3;
inline constexpr std::size_t kMaxLabelLength = 48;

}  // namespace mambosim::app
