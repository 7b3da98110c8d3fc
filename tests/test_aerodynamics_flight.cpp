// Rotor aerodynamics and body drag in closed loop (docs/design.md §11): nothing changes in hover in
// still air, a hovering vehicle leans into a steady headwind, and the section's errors. The forces
// themselves: lib/mambosim/model/test/test_aerodynamics.cpp.
#include <cmath>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <mambosim/scenario/output.h>
#include <mambosim/model/aerodynamics.h>
#include <mambosim/sim/engine.h>
#include "test_helpers.h"

namespace mambosim {
namespace {
using testing::LoadShipped;
using testing::MamboParams;

// The Mambo's coefficients as derived in docs/hardware-like.md (rotor geometry, blade-element theory).
AeroParams MamboAero() {
  AeroParams a;
  a.rotor_drag = 6.96e-7;
  a.inflow_drag = 8.35e-6;
  a.flapping = 8.08e-9;
  a.body_drag = 1.48e-3;
  return a;
}
const std::string kAeroSet = "aerodynamics={rotor_drag: 6.96e-7, inflow_drag: 8.35e-6, flapping: 8.08e-9, body_drag: 1.48e-3}";

TEST(Aerodynamics, HoverInStillAirIsUnchangedBitForBit) {
  // GIVEN the hover state: no air-relative velocity, no rates
  const VehicleParams v = MamboParams();
  const HoverPoint h = Hover(v);
  const AeroWrench w = CalcAerodynamics(v, MamboAero(), Vector3d::Zero(), Vector3d::Zero(), Vector4d::Constant(h.rotor_speed));
  // THEN the aerodynamic wrench is exactly zero ...
  EXPECT_EQ(w.f_B, Vector3d::Zero());
  EXPECT_EQ(w.tau_B, Vector3d::Zero());
  // ... and the whole closed-loop hover run with aerodynamics on is the run without, bit for bit.
  const RunResult off = RunScenario(LoadShipped("hover", "tgelqr", {"duration=2"}));
  const RunResult on = RunScenario(LoadShipped("hover", "tgelqr", {"duration=2", kAeroSet}));
  EXPECT_EQ(TimeseriesCsv(on.sim.log, 1), TimeseriesCsv(off.sim.log, 1));
}

TEST(Aerodynamics, AHoveringVehicleLeansIntoASteadyHeadwind) {
  // GIVEN TG-ELQR hovering (heading north) in a steady 3 m/s wind from the north (towards −x)
  const ScenarioConfig c = LoadShipped("hover", "tgelqr", {"duration=30", "wind.mean=[-3, 0, 0]", kAeroSet});
  const RunResult r = RunScenario(c);
  ASSERT_EQ(r.report.status, RunStatus::kCompleted);
  const Sample& last = r.sim.log.back();
  const Vector3d euler = EulerZyxFromQuaternion(last.x.q_IB);
  // THEN it pitches nose-down, into the wind, ...
  EXPECT_LT(euler.y(), -0.01);
  // ... by the angle at which its thrust axis balances gravity plus the aerodynamic force at the
  // final state (computed here independently of the engine, from the logged state)
  const VehicleParams plant = BuildPlant(c);
  const Matrix3d R_IB = last.x.q_IB.toRotationMatrix();
  const AeroWrench a = CalcAerodynamics(plant, MamboAero(), R_IB.transpose() * (last.x.v_I - last.wind_I), last.x.w_B,
                                        last.x.rotor_speed);
  const Vector3d f_I = R_IB * a.f_B;
  EXPECT_LT(f_I.x(), 0.0);  // the wind pushes it south
  const Vector3d needed_thrust_dir = -(plant.mass * plant.gravity * Vector3d::UnitZ() + f_I).normalized();
  const Vector3d thrust_dir = -R_IB.col(2);
  // Nearly settled after 30 s (|v| < 1e-3 m/s, decaying at ≲ 1 /s, so the residual acceleration is
  // < 1e-3 m/s²): the thrust axis is within 1e-3/g ≈ 1e-4 rad of the balance direction; 3e-4 allows
  // for that and the motor lag.
  EXPECT_LT(last.x.v_I.norm(), 1e-3);
  EXPECT_LT(std::acos(std::min(1.0, needed_thrust_dir.dot(thrust_dir))), 3e-4);
  // Without aerodynamics the same wind is rejected: nothing would couple it.
  EXPECT_THROW(LoadShipped("hover", "tgelqr", {"wind.mean=[-3, 0, 0]"}), ConfigError);
}

TEST(Aerodynamics, RequiredCoefficientsAndResolvedYaml) {
  EXPECT_THROW(LoadShipped("hover", "", {"aerodynamics={rotor_drag: 1e-7}"}), ConfigError);
  EXPECT_THROW(LoadShipped("hover", "", {"aerodynamics={rotor_drag: -1, inflow_drag: 0, flapping: 0, body_drag: 0}"}),
               ConfigError);
  EXPECT_EQ(ResolvedYaml(LoadShipped("hover")).find("aerodynamics"), std::string::npos);
  const std::string yaml = ResolvedYaml(LoadShipped("hover", "", {kAeroSet}));
  EXPECT_NE(yaml.find("aerodynamics:\n  rotor_drag: 6.96e-07\n  inflow_drag: 8.35e-06\n"), std::string::npos) << yaml;
}

}  // namespace
}  // namespace mambosim
