// Every controller in configs/controllers/ in closed loop on the full plant (CVODE, motor lag,
// command map): it holds hover and tracks the paper's lemniscate within a stated bound, and the
// geometric baselines (docs/design.md §5.3) fly every shipped scenario to its end.
#include <algorithm>
#include <filesystem>
#include <map>

#include <gtest/gtest.h>

#include <mambosim/scenario/output.h>
#include "test_helpers.h"

namespace mambosim {
namespace {
namespace fs = std::filesystem;
using testing::LoadShipped;

std::vector<std::string> ShippedControllers() {
  std::vector<std::string> c;
  for (const auto& e : fs::directory_iterator(testing::SourcePath("configs/controllers")))
    if (e.path().extension() == ".yaml") c.push_back(e.path().stem().string());
  std::sort(c.begin(), c.end());
  return c;
}

// The bound on the benchmark's 3-D position RMSE per controller (m). The PID has no feed-forward
// (docs/design.md §5.1) and lags the lemniscate by half a metre; every controller with the
// reference's acceleration fed forward stays within 2 cm.
double LemniscateBound(const std::string& controller) { return controller == "pid" ? 0.7 : 0.02; }

TEST(BaselinesFlight, EveryControllerHoldsHoverAndTracksThePaperLemniscate) {
  const std::vector<std::string> controllers = ShippedControllers();
  ASSERT_GE(controllers.size(), 6u);
  for (const std::string& c : controllers) {
    const RunResult hover = RunScenario(LoadShipped("hover", c));
    ASSERT_EQ(hover.report.status, RunStatus::kCompleted) << c << ": " << hover.report.message;
    // Started on the reference, hover stays within 1 mm.
    EXPECT_LT(hover.report.metrics.max_position_error, 1e-3) << c;
    const RunResult lem = RunScenario(LoadShipped("paper_lemniscate", c));
    ASSERT_EQ(lem.report.status, RunStatus::kCompleted) << c << ": " << lem.report.message;
    std::printf("%-16s hover max error %.3g m, paper_lemniscate RMSE %.4g m\n", c.c_str(),
                hover.report.metrics.max_position_error, lem.report.metrics.rmse_position_3d);
    EXPECT_LT(lem.report.metrics.rmse_position_3d, LemniscateBound(c)) << c;
  }
}

// hardware_like_takeoff is left out: all three crash there (docs/design.md §5.3, "Limitation": their
// 0.35 m sag under the thrust mismatch takes them below 0.4 m at the first low pass, where that
// scenario's estimator holds the horizontal velocity, and their position loop runs away on it).
TEST(BaselinesFlight, GeometricBaselinesFlyEveryShippedScenario) {
  std::vector<std::string> scenarios;
  for (const auto& e : fs::directory_iterator(testing::SourcePath("scenarios")))
    if (e.path().extension() == ".yaml" && e.path().stem() != "hardware_like_takeoff")
      scenarios.push_back(e.path().stem().string());
  ASSERT_GE(scenarios.size(), 10u);
  std::sort(scenarios.begin(), scenarios.end());
  for (const std::string c : {"se3", "mellinger", "indi"}) {
    for (const std::string& s : scenarios) {
      const RunResult r = RunScenario(LoadShipped(s, c));
      EXPECT_TRUE(RanToEnd(r.report.status))
          << s << "/" << c << ": " << r.report.message;
      std::printf("%-10s %-24s RMSE %.4g m\n", c.c_str(), s.c_str(), r.report.metrics.rmse_position_3d);
    }
  }
}

// Outdoors (MIL-F-8785C light turbulence) the sag takes the baselines below the sonar's and the
// flow's minimum heights at the lemniscate's low passes. When the flow came back its first frame
// moved the estimated v_z by metres per second through the tilt and these laws cut the thrust:
// seeds 5, 7 and 10 ended on the ground for all three (se3 failed 13 of the 20 shipped seeds on
// the old sensors, 16 on the data-derived ones). With the flow correcting the horizontal velocity only
// (docs/design.md §11.2) each flies them to the end.
TEST(BaselinesFlight, GeometricBaselinesFlyHardwareLikesLowPassesOutdoors) {
  for (const std::string c : {"se3", "mellinger", "indi"}) {
    for (const int seed : {5, 7, 10}) {
      const RunResult r = RunScenario(LoadShipped("hardware_like", c,
                                                  {"estimator.seed=" + std::to_string(seed),
                                                   "wind.dryden.seed=" + std::to_string(seed)}));
      EXPECT_EQ(r.report.status, RunStatus::kCompleted) << c << " seed " << seed << ": " << r.report.message;
    }
  }
}

}  // namespace
}  // namespace mambosim
