// The wind in closed loop (docs/design.md §11): a steady wind tilts the hovering PID as the closed
// form says, gusts and turbulence push the vehicle and are logged, and the wind section's errors.
// The wind fields themselves: lib/mambosim/model/test/test_wind.cpp.
#include <cmath>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <mambosim/scenario/output.h>
#include <mambosim/sim/engine.h>
#include "test_helpers.h"

namespace mambosim {
namespace {
using testing::LoadShipped;

TEST(Wind, ASteadyWindTiltsTheHoveringPidIntoItAsTheClosedForm) {
  // GIVEN the PID hovering in a steady 2 m/s wind towards +x (from the south) with linear drag
  const double c = 0.02, w = 2.0;
  const RunResult r = RunScenario(LoadShipped(
      "hover", "pid", {"duration=20", fmt::format("disturbance.drag_coefficient={}", c), "wind.mean=[2, 0, 0]"}));
  ASSERT_EQ(r.report.status, RunStatus::kCompleted);
  // THEN at rest the thrust's horizontal part balances the drag c w: the thrust axis tilts back
  // into the wind by θ with tan θ = c w/(m g) (nose up, pitch > 0) ...
  const VehicleParams v = testing::MamboParams();
  const double theta = std::atan(c * w / (v.mass * v.gravity));
  const Sample& last = r.sim.log.back();
  // 20 s is many time constants of the PID's slowest (xy) mode: settled to < 1e-4 rad.
  constexpr double kSettledTol = 1e-4;
  EXPECT_NEAR(EulerZyxFromQuaternion(last.x.q_IB).y(), theta, kSettledTol);
  EXPECT_LT(last.x.v_I.norm(), 1e-4);
  // ... and the logged wind is the configured one.
  EXPECT_EQ(last.wind_I, Vector3d(2.0, 0.0, 0.0));
  // The same constant wind given as disturbance.wind is the same flight bit for bit.
  const RunResult legacy = RunScenario(LoadShipped(
      "hover", "pid", {"duration=20", fmt::format("disturbance.drag_coefficient={}", c), "disturbance.wind=[2, 0, 0]"}));
  EXPECT_EQ(TimeseriesCsv(r.sim.log, 1), TimeseriesCsv(legacy.sim.log, 1));
}

TEST(Wind, GustsAndTurbulencePushTheVehicleAndAreLogged) {
  // GIVEN TG-ELQR hovering through a 1.5 m/s gust and light Dryden turbulence, with body drag
  const ScenarioConfig cfg = LoadShipped(
      "hover", "tgelqr",
      {"duration=10", "disturbance.drag_coefficient=0.02",
       "wind={gust: {start_time: 2, length: 1, amplitude: [0, 1.5, 0]}, dryden: {wind_speed_20ft: 3, seed: 9}}"});
  const RunResult r = RunScenario(cfg);
  ASSERT_EQ(r.report.status, RunStatus::kCompleted);
  // THEN the logged wind is gust + turbulence (σ_w = 0.3 m/s), the vehicle is pushed along y
  // by the gust and recovers, and the CSV carries the wind columns.
  double max_y = 0.0, max_w = 0.0;
  for (const Sample& s : r.sim.log) {
    if (s.t > 2.0) max_y = std::max(max_y, s.x.p_I.y());
    max_w = std::max(max_w, std::abs(s.wind_I.z()));
  }
  EXPECT_GT(max_y, 0.005);
  EXPECT_GT(max_w, 0.05);
  EXPECT_LT(max_w, 6 * 0.3);
  const std::string csv = TimeseriesCsv(r.sim.log, 1, TimeseriesFormat::kCsv, OutputColumns(cfg));
  EXPECT_NE(csv.substr(0, csv.find('\n')).find(",ex,ey,ez,wind_x,wind_y,wind_z"), std::string::npos);
  // Deterministic for the seed, and the resolved configuration reproduces it.
  const std::string yaml = ResolvedYaml(cfg);
  EXPECT_NE(yaml.find("dryden:"), std::string::npos);
  EXPECT_EQ(TimeseriesCsv(RunScenario(cfg).sim.log, 1), TimeseriesCsv(r.sim.log, 1));
}

TEST(Wind, ConfigurationErrors) {
  auto message = [](const std::vector<std::string>& sets) {
    try {
      LoadShipped("hover", "", sets);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  // A wind that nothing couples to the vehicle is an error, whichever way it is given.
  EXPECT_NE(message({"wind.mean=[1, 0, 0]"}).find("nothing couples the wind"), std::string::npos);
  EXPECT_NE(message({"disturbance.wind=[1, 0, 0]"}).find("disturbance.wind: nothing couples"), std::string::npos);
  // Dryden needs W20 or explicit σ and L; the constant wind is given once.
  EXPECT_NE(message({"disturbance.drag_coefficient=0.01", "wind.dryden.seed=3"}).find("give wind_speed_20ft"),
            std::string::npos);
  EXPECT_NE(message({"disturbance.drag_coefficient=0.01", "wind.mean=[1, 0, 0]", "disturbance.wind=[1, 0, 0]"})
                .find("give the constant wind once"),
            std::string::npos);
  EXPECT_NE(message({"disturbance.drag_coefficient=0.01", "wind.gust={start_time: 1, length: -1, amplitude: [1, 0, 0]}"}).find("wind.gust.length"),
            std::string::npos);
  // Nominal scenarios: no wind section, no wind columns.
  EXPECT_EQ(ResolvedYaml(LoadShipped("paper_lemniscate")).find("wind:\n"), std::string::npos);
  EXPECT_EQ(TimeseriesColumns(OutputColumns(LoadShipped("paper_lemniscate"))).size(), 42u);
}

}  // namespace
}  // namespace mambosim
