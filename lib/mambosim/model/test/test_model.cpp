// Plant physics against closed forms (docs/design.md §2, §10).
#include <gtest/gtest.h>

#include "mambo_table.h"
#include <mambosim/model/mixer.h>
#include <mambosim/model/vehicle.h>

namespace mambosim {
namespace {

// docs/design.md §2's Mambo (test_config checks that configs/vehicles/mambo.yaml is this vehicle).
VehicleParams Mambo() { return testing::MamboTableParams(); }

TEST(Model, SimulinkHoverNumbersFollowFromTheDesignTable) {
  const VehicleParams v = Mambo();
  EXPECT_NEAR(v.thrust_coefficient, 4.7200e-8, 0.0001e-8);
  EXPECT_NEAR(v.torque_coefficient, 1.1393e-10, 0.0001e-10);
  const HoverPoint h = Hover(v);
  EXPECT_NEAR(h.rotor_thrust, 0.1545, 0.00005);
  EXPECT_NEAR(h.command, 236.5, 0.05);
  EXPECT_NEAR(h.rotor_speed, 1809.0, 0.5);
  // Rotor offsets xy = d·√2/2 = 0.044123 m.
  EXPECT_NEAR(v.rotor_position_B[0].x(), 0.044123, 1e-6);
  EXPECT_NEAR(v.rotor_position_B[0].y(), -0.044123, 1e-6);
  // Simulink's Q2Ts entries are the inverse allocation: 0.25, 103.5736 (b/4k), 5.66592 (1/4xy).
  const Mixer mixer(v);
  EXPECT_NEAR(mixer.inverse_allocation()(0, 0), 0.25, 1e-12);
  EXPECT_NEAR(std::abs(mixer.inverse_allocation()(0, 3)), 103.5736, 0.01);
  EXPECT_NEAR(std::abs(mixer.inverse_allocation()(0, 2)), 5.66592, 0.0005);
  EXPECT_NEAR(1.0 / (v.thrust_coefficient * v.command_to_speed_sq), 1530.7268, 0.01);
  EXPECT_NEAR(4 * 0.92 * MaxRotorThrust(v), 1.20204, 0.00005);
}

TEST(Model, HoverCommandsGiveZeroDerivative) {
  for (double tau_m : {0.0, 0.015}) {
    VehicleParams v = Mambo();
    v.motor_time_constant = tau_m;
    State x;
    x.p_I = Vector3d(0.3, -0.2, -1.0);
    x.q_IB = Quaterniond(Eigen::AngleAxisd(0.7, Vector3d::UnitZ()));  // any yaw
    const HoverPoint h = Hover(v);
    x.rotor_speed.setConstant(h.rotor_speed);
    const StateDerivative d = CalcTimeDerivatives(v, x, Vector4d::Constant(h.command));
    constexpr double kTol = 1e-12;  // round-off of m g − Σ b ω²
    EXPECT_LT(d.v_I_dot.norm(), kTol);
    EXPECT_LT(d.w_B_dot.norm(), 1e-9);  // torques ~1e-17 N·m over J ~ 6e-5
    EXPECT_LT(d.rotor_speed_dot.norm(), 1e-9);
    EXPECT_LT(d.q_IB_dot.norm(), kTol);
  }
}

TEST(Model, TorqueSignsMatchTheDesignClosedForms) {
  const VehicleParams v = Mambo();
  const Vector4d omega(1700, 1800, 1900, 2000);
  const Vector4d T = RotorThrusts(v, omega);
  const Wrench w = RotorWrench(v, omega);
  const double xy = 0.0624 * std::sqrt(0.5);
  constexpr double kTol = 1e-15;
  EXPECT_NEAR(w.tau_B.y(), xy * (T[0] + T[1] - T[2] - T[3]), kTol);
  EXPECT_NEAR(w.tau_B.x(), xy * (T[0] - T[1] - T[2] + T[3]), kTol);
  EXPECT_NEAR(w.tau_B.z(), -(v.torque_coefficient / v.thrust_coefficient) * (T[0] - T[1] + T[2] - T[3]), kTol);
  EXPECT_NEAR(w.thrust, T.sum(), 1e-15);
}

TEST(Model, MixerInvertsTheAllocation) {
  const VehicleParams v = Mambo();
  const Mixer mixer(v);
  EXPECT_LT((mixer.allocation() * mixer.inverse_allocation() - Matrix4d::Identity()).norm(), 1e-12);
  // Any wrench → rotor thrusts → wrench.
  const double F = 0.7;
  const Vector3d tau(1e-3, -2e-3, 5e-4);
  const Wrench back = mixer.WrenchFromThrusts(mixer.RotorThrusts(F, tau));
  EXPECT_NEAR(back.thrust, F, 1e-14);
  EXPECT_LT((back.tau_B - tau).norm(), 1e-16);
  // Through commands and the plant's forward map (inside the saturation limits).
  const Vector4d cmd = mixer.CommandsFromThrusts(mixer.RotorThrusts(F, tau));
  ASSERT_TRUE((cmd.array() > v.command_min).all() && (cmd.array() < v.command_max).all());
  const Wrench plant = RotorWrench(v, RotorSpeedFromCommand(v, cmd));
  EXPECT_NEAR(plant.thrust, F, 1e-14);
  EXPECT_LT((plant.tau_B - tau).norm(), 1e-16);
}

}  // namespace
}  // namespace mambosim
