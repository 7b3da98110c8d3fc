#include <mambosim/model/aerodynamics.h>

namespace mambosim {

void VisitAeroParams(Archive& a, AeroParams& p) {
  a.Number("rotor_drag", p.rotor_drag, kNonNegative, true, {"kg/rad", "k_d: in-plane H-force −ω_i k_d v_i"});
  a.Number("inflow_drag", p.inflow_drag, kNonNegative, true, {"kg/rad", "k_z: axial H-force −ω_i k_z v_i,z"});
  a.Number("flapping", p.flapping, kNonNegative, true, {"kg·m/rad", "k_flap: moment −k_flap ω_i (v_i × e3)"});
  a.Number("body_drag", p.body_drag, kNonNegative, true, {"kg/m", "c_D: −c_D |v| v"});
}

AeroWrench CalcAerodynamics(const VehicleParams& v, const AeroParams& a, const Vector3d& v_air_B,
                            const Vector3d& w_B, const Vector4d& rotor_speed) {
  AeroWrench out;
  const Vector3d e3 = Vector3d::UnitZ();
  for (int i = 0; i < 4; ++i) {
    const Vector3d& D_i = v.rotor_position_B[i];
    // Air-relative velocity of the rotor hub: the body's plus the rotation's, w × D_i.
    const Vector3d v_i = v_air_B + w_B.cross(D_i);
    const double omega = rotor_speed[i];
    // H-force, applied at the hub:  H_i = −ω_i diag(k_d, k_d, k_z) v_i.
    const Vector3d H_i = -omega * Vector3d(a.rotor_drag * v_i.x(), a.rotor_drag * v_i.y(), a.inflow_drag * v_i.z());
    out.f_B += H_i;
    out.tau_B += D_i.cross(H_i);
    // Blade flapping tilts the disc away from the relative flow: in FRD (e3 down) the moment
    // −k_flap ω_i (v_i × e3) pitches the nose up for air arriving from the front (v_i along +x).
    out.tau_B -= a.flapping * omega * v_i.cross(e3);
  }
  // Parasitic (quadratic) body drag at the centre of mass.
  out.f_B -= a.body_drag * v_air_B.norm() * v_air_B;
  return out;
}

}  // namespace mambosim
