#pragma once
/// Rotor aerodynamics and body drag (docs/design.md §11, after Pounds/Corke and RotorPy's multirotor
/// model): per rotor an H-force −ω_i K v_i (K = diag(k_d, k_d, k_z): rotor drag and induced
/// inflow), a blade-flapping moment −k_flap ω_i (v_i × e3) and, on the body, parasitic drag
/// −c_D |v| v. v_i is the air-relative velocity of rotor i in B (w_B × D_i included). Everything
/// vanishes in hover in still air.

#include <Eigen/Dense>

#include <mambosim/model/vehicle.h>
#include <mambosim/schema/archive.h>

namespace mambosim {

struct AeroParams {
  double rotor_drag = 0.0;   // k_d, kg/rad: in-plane H-force per (rad/s)·(m/s)
  double inflow_drag = 0.0;  // k_z, kg/rad: axial H-force per (rad/s)·(m/s)
  double flapping = 0.0;     // k_flap, kg·m/rad: flapping moment per (rad/s)·(m/s)
  double body_drag = 0.0;    // c_D, kg/m: parasitic drag per (m/s)²
  /// Some coefficient is non-zero: the wind acts on the vehicle through them.
  bool any() const { return rotor_drag > 0.0 || inflow_drag > 0.0 || flapping > 0.0 || body_drag > 0.0; }
};

/// AeroParams' keys (the scenario's `aerodynamics` section), once: every coefficient required.
void VisitAeroParams(Archive& a, AeroParams& p);

/// The aerodynamic force and torque on B, both in B.
struct AeroWrench {
  Vector3d f_B = Vector3d::Zero();    // N
  Vector3d tau_B = Vector3d::Zero();  // N·m, about B's origin
};

/// Aerodynamic wrench for the body's air-relative velocity v_air_B = R_IBᵀ (v_I − wind_I), its rates
/// w_B and the rotor speeds (magnitudes, rad/s).
AeroWrench CalcAerodynamics(const VehicleParams& v, const AeroParams& a, const Vector3d& v_air_B,
                            const Vector3d& w_B, const Vector4d& rotor_speed);

}  // namespace mambosim
