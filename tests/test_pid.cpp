// The Simulink Parrot Minidrone PID: its control law against the Simulink expressions, and its
// closed-loop behaviour with the shipped (not retuned) gains (docs/design.md §5.1).
#include <gtest/gtest.h>

#include <mambosim/control/pid.h>
#include <mambosim/scenario/output.h>
#include "test_helpers.h"

namespace mambosim {
namespace {
using testing::LoadShipped;
using testing::MamboParams;

PidParams ShippedGains() { return LoadShipped("hover").controller.Params<PidParams>(); }

TEST(Pid, MatchesTheSimulinkExpressionsAtOneInstant) {
  // GIVEN an arbitrary state and reference (yawed, moving, off the reference)
  const VehicleParams v = MamboParams();
  PidController pid(ShippedGains(), v);
  State x;
  x.p_I = Vector3d(0.3, -0.2, -0.9);
  x.v_I = Vector3d(0.1, 0.2, -0.05);
  x.q_IB = QuaternionFromEulerZyx(0.05, -0.03, 0.4);
  x.w_B = Vector3d(0.1, -0.2, 0.05);
  FlatOutput ref;
  ref.p_I = Vector3d(1.0, 0.5, -1.2);
  ref.yaw = 0.5;
  // WHEN the first step is computed (integrators at 0: forward Euler outputs the old state)
  const Wrench u = pid.Step(0.0, x, ref);
  // THEN it equals docs/design.md §5.1 written out with Simulink's literal constants, the
  // allocator (mixing with the controller's model) being Simulink's Q2Ts block.
  const Allocation a = Allocator(pid.model(), v).Allocate(u);
  const Vector3d e = EulerZyxFromQuaternion(x.q_IB);
  const double c = std::cos(e.z()), s = std::sin(e.z());
  const double ex = c * 0.7 + s * 0.7, ey = -s * 0.7 + c * 0.7;
  const Vector3d v_B = x.q_IB.conjugate() * x.v_I;
  const double pitch_ref = -0.24 * ex + 0.1 * v_B.x(), roll_ref = 0.24 * ey - 0.1 * v_B.y();
  const double tau_pitch = 0.013 * (pitch_ref - e.y()) - 0.002 * x.w_B.y();
  const double tau_roll = 0.01 * (roll_ref - e.x()) - 0.0028 * x.w_B.x();
  const double tau_yaw = 0.004 * (0.5 - e.z()) - 0.0012 * x.w_B.z();
  const double f_s = std::clamp(0.8 * (-1.2 + 0.9) - 0.3 * (-0.05) - 0.063 * 9.81, -1.20204, 1.20204);
  const double sy[4] = {1, -1, 1, -1}, sp[4] = {-1, -1, 1, 1}, sr[4] = {-1, 1, 1, -1};
  for (int i = 0; i < 4; ++i) {
    const double f_i = 0.25 * f_s + 103.5736 * tau_yaw * sy[i] + 5.66592 * tau_pitch * sp[i] + 5.66592 * tau_roll * sr[i];
    const double cmd = std::clamp(-1530.7268 * f_i, 10.0, 500.0);
    EXPECT_NEAR(a.motor_cmd[i], cmd, 2e-4 * cmd) << "rotor " << i + 1;  // Simulink constants are rounded to ~6 digits
  }
  EXPECT_NEAR(u.thrust, -f_s, 1e-12);
  EXPECT_NEAR(u.tau_B.x(), tau_roll, 1e-15);
  EXPECT_NEAR(u.tau_B.y(), tau_pitch, 1e-15);
  EXPECT_NEAR(u.tau_B.z(), tau_yaw, 1e-15);
}

TEST(Pid, IntegratorIsForwardEulerClampedWithDelayedAntiWindup) {
  // GIVEN a constant pitch error of 1 rad (target far ahead, level vehicle)
  const VehicleParams v = MamboParams();
  const PidParams g = ShippedGains();
  PidController pid(g, v);
  State x;
  FlatOutput ref;
  // e_x saturates at 3 m → pitch_ref = −0.72 rad.
  ref.p_I = Vector3d(100.0, 0.0, 0.0);
  double state = 0.0, prev_out = 0.0;
  for (int k = 0; k < 3000; ++k) {
    const Wrench u = pid.Step(k * g.ts, x, ref);
    const double out = state;
    EXPECT_NEAR(u.tau_B.y(), 0.013 * -0.72 + 0.01 * out, 1e-12) << k;
    state = std::clamp(state + g.ts * (-0.72 - 0.001 * prev_out), -2.0, 2.0);
    prev_out = out;
  }
  // THEN after 15 s the integrator has hit its −2 clamp.
  EXPECT_DOUBLE_EQ(state, -2.0);
  pid.Reset();
  EXPECT_NEAR(pid.Step(0.0, x, ref).tau_B.y(), 0.013 * -0.72, 1e-15);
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
