// The Simulink Parrot Minidrone PID's control law against the Simulink expressions (docs/design.md
// §5.1), built in code: PidParams' defaults are the Simulink gains (tests/test_pid_flight.cpp checks
// configs/controllers/pid.yaml gives them, and flies them), the vehicle the table's Mambo.
#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include <mambosim/control/pid.h>
#include <mambosim/model/allocator.h>
#include "mambo_table.h"

namespace mambosim {
namespace {
using testing::MamboTableParams;

PidParams SimulinkGains() { return PidParams{}; }

TEST(Pid, MatchesTheSimulinkExpressionsAtOneInstant) {
  // GIVEN an arbitrary state and reference (yawed, moving, off the reference)
  const VehicleParams v = MamboTableParams();
  PidController pid(SimulinkGains(), v);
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
  const VehicleParams v = MamboTableParams();
  const PidParams g = SimulinkGains();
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

}  // namespace
}  // namespace mambosim
