// Rotor aerodynamics and body drag (docs/design.md §11), built in code: every force opposes the
// air-relative velocity, flapping and the hubs' H-force pitch the nose away from the flow. The
// aerodynamics in closed loop: tests/test_aerodynamics_flight.cpp.
#include <random>

#include <gtest/gtest.h>

#include <mambosim/model/aerodynamics.h>
#include "mambo_table.h"

namespace mambosim {
namespace {
using testing::MamboTableParams;

TEST(Aerodynamics, EveryForceOpposesTheAirRelativeVelocity) {
  // GIVEN random air-relative velocities and rotor speeds, no body rates (every rotor then sees
  // the body's velocity)
  const VehicleParams v = MamboTableParams();
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> speed(-8.0, 8.0), omega(300.0, 3000.0);
  for (int trial = 0; trial < 200; ++trial) {
    const Vector3d v_air(speed(rng), speed(rng), speed(rng));
    const Vector4d w(omega(rng), omega(rng), omega(rng), omega(rng));
    // THEN each effect alone does negative work on the air-relative motion
    for (int effect = 0; effect < 3; ++effect) {
      AeroParams a;
      if (effect == 0) a.rotor_drag = 6.96e-7;
      if (effect == 1) a.inflow_drag = 8.35e-6;
      if (effect == 2) a.body_drag = 1.48e-3;
      const AeroWrench f = CalcAerodynamics(v, a, v_air, Vector3d::Zero(), w);
      const Vector3d v_axis = effect == 0 ? Vector3d(v_air.x(), v_air.y(), 0.0)
                              : effect == 1 ? Vector3d(0.0, 0.0, v_air.z())
                                            : v_air;
      EXPECT_LT(f.f_B.dot(v_air), 0.0);
      // and is exactly antiparallel to the velocity component it acts on
      EXPECT_LT((f.f_B.normalized() + v_axis.normalized()).norm(), 1e-12);
    }
  }
  // A spinning body: each rotor's H-force opposes its own hub velocity w × D_i, so the rotor drag
  // damps the rotation (negative power f·v summed over the hubs).
  AeroParams a;
  a.rotor_drag = 6.96e-7;
  a.inflow_drag = 8.35e-6;
  const Vector3d w_B(2.0, -1.0, 3.0);
  const AeroWrench f = CalcAerodynamics(v, a, Vector3d::Zero(), w_B, Vector4d::Constant(1800.0));
  EXPECT_LT(f.tau_B.dot(w_B), 0.0);
}

TEST(Aerodynamics, FlappingAndRotorDragPitchTheNoseAwayFromTheFlow) {
  // GIVEN forward flight through still air (air arrives from the front: v_air along +x_B)
  const VehicleParams v = MamboTableParams();
  AeroParams flap;
  flap.flapping = 8.08e-9;
  const Vector4d w = Vector4d::Constant(1800.0);
  const AeroWrench m = CalcAerodynamics(v, flap, Vector3d(2.0, 0.0, 0.0), Vector3d::Zero(), w);
  // THEN the flapping moment pitches the nose up (FRD: +y), = k_flap Σω |v|, and nothing else
  EXPECT_NEAR(m.tau_B.y(), 8.08e-9 * 4 * 1800.0 * 2.0, 1e-18);
  EXPECT_EQ(m.tau_B.x(), 0.0);
  EXPECT_EQ(m.f_B, Vector3d::Zero());
  // Sideways flight (+y_B) rolls away from the flow: left side up, a negative roll moment.
  EXPECT_LT(CalcAerodynamics(v, flap, Vector3d(0.0, 2.0, 0.0), Vector3d::Zero(), w).tau_B.x(), 0.0);
  // The H-force acts at the hubs, above the centre of mass (rotor_height < 0): also nose up.
  AeroParams drag;
  drag.rotor_drag = 6.96e-7;
  const AeroWrench d = CalcAerodynamics(v, drag, Vector3d(2.0, 0.0, 0.0), Vector3d::Zero(), w);
  const double h = -v.rotor_position_B[0].z();  // m, hub height above the CoM
  EXPECT_NEAR(d.tau_B.y(), h * 4 * 1800.0 * 6.96e-7 * 2.0, 1e-15);
}

}  // namespace
}  // namespace mambosim
