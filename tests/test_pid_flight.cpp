// The Simulink Parrot Minidrone PID in closed loop with the shipped (not retuned) gains
// (docs/design.md §5.1); its control law at one instant: lib/mambosim/control/test/test_pid.cpp.
#include <cstdio>

#include <gtest/gtest.h>

#include <mambosim/control/pid.h>
#include <mambosim/scenario/output.h>
#include "test_helpers.h"

namespace mambosim {
namespace {
using testing::LoadShipped;

TEST(Pid, TheShippedGainsAreTheSimulinkOnesTheUnitTestChecks) {
  // configs/controllers/pid.yaml gives PidParams' defaults, which the control-law test holds to
  // Simulink's literal constants: every key written the same way.
  ScenarioConfig shipped = LoadShipped("hover", "pid");
  ScenarioConfig defaults = shipped;
  PidParams p;
  p.ts = shipped.controller.Params<PidParams>().ts;  // the scenario's control period
  defaults.controller.params = p;
  EXPECT_EQ(ResolvedYaml(shipped), ResolvedYaml(defaults));
}

TEST(Pid, HoverHoldsWithinOneMillimetre) {
  const RunResult r = RunScenario(LoadShipped("hover"));
  ASSERT_EQ(r.report.status, RunStatus::kCompleted);
  EXPECT_LT(r.report.metrics.max_position_error, 1e-3);
}

TEST(Pid, HoverRecoversFromAnOffsetToWithinOneMillimetre) {
  // GIVEN a start 10 cm off in x, y and z
  ScenarioConfig c = LoadShipped("hover", "", {"initial_state.position_offset=[0.1, -0.1, 0.1]", "duration=40"});
  const RunResult r = RunScenario(c);
  ASSERT_EQ(r.report.status, RunStatus::kCompleted);
  // THEN, the slow lightly damped y mode (time constant ≈ 5 s) having decayed 100×, it holds
  // the point to within 1 mm from t = 30 s on.
  double late = 0.0;
  for (const Sample& s : r.sim.log)
    if (s.t > 30.0) late = std::max(late, (s.x.p_I - s.ref.p_I).norm());
  EXPECT_LT(late, 1e-3);
}

struct StepResponse {
  double overshoot;   // fraction of the 1 m step
  double settle_5;    // s after the step, last exit from the ±5 cm band
  double final_error; // m
};

StepResponse MeasureStep(const std::string& scenario, int axis) {
  const RunResult r = RunScenario(LoadShipped(scenario));
  EXPECT_EQ(r.report.status, RunStatus::kCompleted);
  StepResponse sr{0.0, 0.0, 0.0};
  for (const Sample& s : r.sim.log) {
    sr.overshoot = std::max(sr.overshoot, s.x.p_I[axis] - 1.0);
    if (std::abs(s.x.p_I[axis] - 1.0) > 0.05) sr.settle_5 = s.t - 1.0;
  }
  sr.final_error = std::abs(r.sim.log.back().x.p_I[axis] - 1.0);
  return sr;
}

TEST(Pid, StepsSettleWithTheSimulinkGainsOvershoot) {
  // GIVEN 1 m steps at t = 1 s from a 1 m hover, the shipped Simulink gains (not retuned)
  const StepResponse x = MeasureStep("step_x", 0);
  const StepResponse y = MeasureStep("step_y", 1);
  std::printf("step_x: overshoot %.1f %%, 5%% settling %.2f s; step_y: overshoot %.1f %%, settling %.2f s\n",
              100 * x.overshoot, x.settle_5, 100 * y.overshoot, y.settle_5);
  // THEN both are lightly damped, y more so (roll has less P and more D on a lighter axis),
  EXPECT_NEAR(x.overshoot, 0.484, 0.02);
  EXPECT_NEAR(y.overshoot, 0.658, 0.02);
  EXPECT_GT(y.overshoot, x.overshoot);
  // and both settle into ±5 cm within the 19 s after the step.
  EXPECT_LT(x.settle_5, 8.0);
  EXPECT_LT(y.settle_5, 16.0);
  EXPECT_LT(x.final_error, 0.02);
  EXPECT_LT(y.final_error, 0.05);
}

}  // namespace
}  // namespace mambosim
