#pragma once
/// Ground plane with compliant contact (docs/design.md §11): four feet, each a Hunt–Crossley
/// spring–damper normal force f_n = k δ^{3/2} (1 + d δ̇) ≥ 0 (δ: penetration) and regularised
/// Coulomb friction −μ f_n v_t / √(|v_t|² + v_s²); optional ground effect (Cheeseman–Bennett).

#include <array>

#include <Eigen/Dense>

#include <mambosim/model/vehicle.h>
#include <mambosim/schema/archive.h>

namespace mambosim {

/// The ground as configured (the scenario's `ground` section): the feet's height and the contact's
/// and ground effect's parameters. Declared once by VisitGroundParams.
struct GroundParams {
  double foot_height = 0.02;          // m, the feet's z_B (below the CoM), at the rotors' x, y
  double stiffness = 4900.0;          // N/m^1.5 per foot (k)
  double damping = 25.0;              // s/m (d)
  double friction = 0.5;              // μ, Coulomb coefficient
  double slip_speed = 0.05;           // m/s (v_s), regularisation of the friction's sign
  double crash_speed = 2.0;           // m/s: a foot arriving faster ends the run "crashed"
  bool ground_effect = false;         // Cheeseman–Bennett thrust gain near the ground
};

/// GroundParams' keys: name, bounds, unit and doc line, once (schema/archive.h).
void VisitGroundParams(Archive& a, GroundParams& p);

/// The ground the engine flies against: the configured parameters placed, the plane and the feet
/// under a vehicle's rotors (scenario's BuildGround).
struct GroundPlane : GroundParams {
  double z = 0.0;                     // m, the plane (NED: the ground is z > z)
  std::array<Vector3d, 4> feet_B{};   // m, contact points in B
  double rotor_radius = 0.0;          // m, for the ground effect (the vehicle's)
};

/// Contact force (in I) and its torque about B's origin (in B) for state x.
struct ContactWrench {
  Vector3d f_I = Vector3d::Zero();    // N
  Vector3d tau_B = Vector3d::Zero();  // N·m
  double normal_force = 0.0;          // N, Σ f_n
};
ContactWrench CalcGroundContact(const GroundPlane& g, const State& x);

/// Foot f: penetration δ (m, > 0 in contact) and its rate δ̇ (m/s, > 0 moving into the ground).
struct FootState {
  double penetration = 0.0;
  double penetration_rate = 0.0;
};
FootState CalcFoot(const GroundPlane& g, const State& x, int foot);

/// Cheeseman–Bennett ground effect T/T∞ = 1 / (1 − (r/(4 z))²) for a rotor of radius r at height z
/// above the ground; z is clamped to ≥ r/2 (gain ≤ 4/3), where the formula leaves its validity.
double GroundEffectGain(double rotor_radius, double height);

/// The extra thrust of ground effect, as a force and torque in B, for the rotor speeds `omega`.
struct GroundEffectWrench {
  Vector3d f_B = Vector3d::Zero();    // N
  Vector3d tau_B = Vector3d::Zero();  // N·m
};
GroundEffectWrench CalcGroundEffect(const VehicleParams& v, const GroundPlane& g,
                                    const State& x, const Vector4d& omega);

/// Penetration of each foot when the level vehicle rests on the ground holding its weight m g.
double RestingPenetration(const GroundPlane& g, double weight);

}  // namespace mambosim
