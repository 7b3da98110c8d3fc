// Hardware-like plant effects (docs/design.md §2 fidelity extensions, §11): plant/model mismatch
// and actuation delay. Each is proven against a closed form or an equivalent configuration.
#include <cmath>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <mambosim/scenario/output.h>
#include <mambosim/model/mixer.h>
#include <mambosim/sim/engine.h>
#include "test_helpers.h"

namespace mambosim {
namespace {
using testing::LoadShipped;

// Round-off of a handful of products and sums of O(1) quantities.
constexpr double kAlgebraTol = 1e-12;

std::string Shortest(double v) { return fmt::format("{}", v); }

// ---- Plant mismatch ----

TEST(PlantMismatch, EachFactorScalesThePlantAndLeavesTheControllerModel) {
  // GIVEN a scenario whose plant is 10 % heavier, 10 % weaker, with other inertia, yaw torque and lag
  const ScenarioConfig c = LoadShipped("hover", "tgelqr",
                                       {"plant_mismatch={mass: 1.1, inertia: 1.3, thrust: 0.9, torque: 0.8, "
                                        "motor_time_constant: 2.0}"});
  const VehicleParams believed = BuildVehicle(c.vehicle);
  const VehicleParams plant = BuildPlant(c);
  const VehicleParams model = BuildControllerModel(believed, c.controller.model);
  // THEN the controller keeps the vehicle file's values ...
  EXPECT_EQ(model.mass, believed.mass);
  EXPECT_EQ(model.thrust_coefficient, believed.thrust_coefficient);
  // ... and the plant's derivative at the controller's hover command is the closed form:
  // v̇_z = g − (thrust · b ω_h² · 4)/(mass · m) = g (1 − thrust/mass), since 4 b ω_h² = m g.
  const HoverPoint h = Hover(model);
  State x;
  x.rotor_speed.setConstant(h.rotor_speed);
  const StateDerivative d = CalcTimeDerivatives(plant, x, Vector4d::Constant(h.command));
  EXPECT_NEAR(d.v_I_dot.z(), believed.gravity * (1.0 - 0.9 / 1.1), kAlgebraTol);
  // A yaw-differential rotor speed: yaw acceleration ∝ torque / inertia factors, roll/pitch
  // acceleration ∝ thrust / inertia (each relative to the believed vehicle's).
  State xs = x;
  xs.rotor_speed = Vector4d(1.1, 0.9, 1.1, 0.9) * h.rotor_speed;  // more on rotors 1, 3 (clockwise)
  xs.rotor_speed[0] *= 1.05;                                       // and a roll/pitch moment
  const Vector4d cmd = xs.rotor_speed.cwiseAbs2() / believed.command_to_speed_sq;
  const StateDerivative d_plant = CalcTimeDerivatives(plant, xs, cmd);
  const StateDerivative d_believed = CalcTimeDerivatives(believed, xs, cmd);
  const Wrench w_plant = RotorWrench(plant, xs.rotor_speed), w_believed = RotorWrench(believed, xs.rotor_speed);
  EXPECT_NEAR(w_plant.thrust, 0.9 * w_believed.thrust, kAlgebraTol);
  const Vector3d tau_roll_pitch(w_believed.tau_B.x(), w_believed.tau_B.y(), 0.0);
  const Vector3d tau_yaw_only = w_believed.tau_B - tau_roll_pitch;
  const Vector3d tau_expected = 0.9 * tau_roll_pitch + 0.8 * tau_yaw_only;
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(d_plant.w_B_dot[i], tau_expected[i] / (1.3 * believed.inertia(i, i)),
                kAlgebraTol * std::abs(d_believed.w_B_dot[i]) + 1e-15);
  }
  // The motor lag: ω̇ = (ω_cmd − ω)/(2 τ_m).
  xs.rotor_speed.setConstant(h.rotor_speed);
  const StateDerivative d_lag = CalcTimeDerivatives(plant, xs, Vector4d::Constant(400.0));
  EXPECT_NEAR(d_lag.rotor_speed_dot[0],
              (std::sqrt(believed.command_to_speed_sq * 400.0) - h.rotor_speed) / (2.0 * believed.motor_time_constant),
              1e-9);
}

TEST(PlantMismatch, AHeavierPlantEqualsTheControllerModelOverrideBitForBit) {
  // GIVEN the same physical situation configured two ways: the plant 15 % heavier than the
  // vehicle file, or the vehicle file made heavier and the controller told the old mass
  const double m = LoadShipped("hover").vehicle.mass;
  const RunResult a = RunScenario(LoadShipped("paper_lemniscate", "tgelqr", {"plant_mismatch.mass=1.15"}));
  const RunResult b = RunScenario(LoadShipped(
      "paper_lemniscate", "tgelqr", {"vehicle.mass=" + Shortest(m * 1.15), "controller.model.mass=" + Shortest(m)}));
  // THEN the flights are identical, and the heavier plant sags (the mismatch is really flown)
  ASSERT_EQ(a.report.status, RunStatus::kCompleted);
  EXPECT_EQ(TimeseriesCsv(a.sim.log, 1), TimeseriesCsv(b.sim.log, 1));
  const RunResult nominal = RunScenario(LoadShipped("paper_lemniscate", "tgelqr"));
  EXPECT_GT(a.report.metrics.rmse_position.z(), 10.0 * nominal.report.metrics.rmse_position.z());
}

TEST(PlantMismatch, WeakerThrustSagsTheLqrHoverByTheClosedForm) {
  // GIVEN TG-ELQR (no integral action) hovering a plant 10 % heavier with 10 % weaker thrust
  ScenarioConfig c = LoadShipped("hover", "tgelqr", {"plant_mismatch={mass: 1.1, thrust: 0.9}", "duration=30"});
  const VehicleParams model = BuildControllerModel(BuildVehicle(c.vehicle), c.controller.model);
  const TgElqrController ctrl(c.controller.Params<TgElqrParams>(), model);
  const RunResult r = RunScenario(c);
  ASSERT_EQ(r.report.status, RunStatus::kCompleted);
  // THEN at steady state the plant's thrust 0.9 F_cmd holds its weight 1.1 m g, and the LQR's
  // thrust row makes F_cmd = m g − K_{F,z} δz: δz = −(1.1/0.9 − 1) m g / K_{F,z} (a sag: δz > 0).
  const double K_Fz = ctrl.hover_gains().K(0, 2);
  const double sag = -(1.1 / 0.9 - 1.0) * model.mass * model.gravity / K_Fz;
  EXPECT_GT(sag, 0.0);
  const Sample& last = r.sim.log.back();
  // 30 s is > 20 time constants of the slowest closed-loop pole (≈ −1 rad/s): converged to 1e-6.
  constexpr double kSteadyTol = 1e-6;
  EXPECT_NEAR(last.x.p_I.z() - last.ref.p_I.z(), sag, kSteadyTol);
  EXPECT_NEAR(last.u.thrust * 0.9, 1.1 * model.mass * model.gravity, 1e-6);
}

TEST(PlantMismatch, ConfigurationErrorsAndResolvedYaml) {
  // Factors must be positive; a factor on a static motor map (τ_m = 0) cannot create a lag.
  EXPECT_THROW(LoadShipped("hover", "", {"plant_mismatch.mass=0"}), ConfigError);
  try {
    LoadShipped("hover", "", {"vehicle.motor_time_constant=0", "plant_mismatch.motor_time_constant=2"});
    ADD_FAILURE() << "accepted a lag factor on a static motor map";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "plant_mismatch.motor_time_constant");
    EXPECT_NE(std::string(e.what()).find("--set plant_mismatch.motor_time_constant=2"), std::string::npos) << e.what();
  }
  try {
    LoadShipped("hover", "", {"plant_mismatch.thrus=0.9"});
    ADD_FAILURE() << "accepted an unknown key";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown key"), std::string::npos);
  }
  // Nominal: no new keys in resolved.yaml. Switched on: written, and the resolved file reproduces it.
  EXPECT_EQ(ResolvedYaml(LoadShipped("hover")).find("plant_mismatch"), std::string::npos);
  EXPECT_EQ(ResolvedYaml(LoadShipped("hover")).find("actuator"), std::string::npos);
  const ScenarioConfig on = LoadShipped("hover", "", {"plant_mismatch.thrust=0.9", "actuator.delay_steps=2"});
  const std::string yaml = ResolvedYaml(on);
  EXPECT_NE(yaml.find("plant_mismatch:\n  mass: 1\n  inertia: 1\n  thrust: 0.9\n"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("actuator:\n  delay_steps: 2\n"), std::string::npos) << yaml;
}

// ---- Actuation delay ----

TEST(ActuationDelay, TheMotorsApplyTheCommandOfNPeriodsBefore) {
  // GIVEN the static motor map (rotor speed = √(c cmd) at once), so the logged rotor speeds at t_k
  // show exactly which command was held over [t_{k−1}, t_k)
  for (const int n : {0, 1, 3}) {
    const RunResult r = RunScenario(LoadShipped("step_x", "pid",
                                                {"vehicle.motor_time_constant=0", "duration=2",
                                                 fmt::format("actuator.delay_steps={}", n)}));
    ASSERT_EQ(r.report.status, RunStatus::kCompleted);
    const VehicleParams plant = BuildPlant(LoadShipped("step_x"));
    const std::vector<Sample>& log = r.sim.log;
    // THEN the speeds at t_k come from the command computed at t_{k−1−n}; before any has arrived,
    // from the command that holds the initial speeds.
    for (std::size_t k = 1; k < log.size(); ++k) {
      const Vector4d expected =
          k >= static_cast<std::size_t>(n) + 1
              ? RotorSpeedFromCommand(plant, log[k - 1 - n].motor_cmd)
              : RotorSpeedFromCommand(plant, log[0].x.rotor_speed.cwiseAbs2() / plant.command_to_speed_sq);
      ASSERT_EQ(log[k].x.rotor_speed, expected) << "n = " << n << ", k = " << k;
    }
    // The commands change during the step (so the check above sees a real shift).
    EXPECT_NE(log[250].motor_cmd, log[240].motor_cmd);
  }
}

TEST(ActuationDelay, DelayErodesThePidAttitudeLoop) {
  // GIVEN the Simulink PID's 1 m x step (a 12° pitch manoeuvre) with n periods of actuation delay
  auto peak_pitch_rate = [](int n) {
    const RunResult r = RunScenario(LoadShipped("step_x", "pid", {fmt::format("actuator.delay_steps={}", n)}));
    double peak = 0.0;
    for (const Sample& s : r.sim.log) peak = std::max(peak, std::abs(s.x.w_B.y()));
    return std::make_pair(r.report.status, peak);
  };
  // THEN a pure delay only removes phase from the attitude loop: the pitch-rate peak grows with
  // every extra period (measured 1.47, 1.77, 2.17 rad/s for n = 0, 2, 4), and at 40 ms (n = 8)
  // the loop rings at > 10× the undelayed peak (20 rad/s measured; at n = 12 it crashes).
  const auto [s0, q0] = peak_pitch_rate(0);
  const auto [s2, q2] = peak_pitch_rate(2);
  const auto [s4, q4] = peak_pitch_rate(4);
  const auto [s8, q8] = peak_pitch_rate(8);
  EXPECT_EQ(s0, RunStatus::kCompleted);
  EXPECT_EQ(s4, RunStatus::kCompleted);
  EXPECT_GT(q2, 1.1 * q0);
  EXPECT_GT(q4, 1.1 * q2);
  EXPECT_GT(q8, 10.0 * q0);
  (void)s2;
  (void)s8;
}

}  // namespace
}  // namespace mambosim
