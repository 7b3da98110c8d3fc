#include <mambosim/model/ground.h>

#include <algorithm>
#include <cmath>

namespace mambosim {

void VisitGroundParams(Archive& a, GroundParams& g) {
  a.Number("foot_height", g.foot_height, kPositive, false, {"m", "z_B of the four feet (at the rotors' x, y)"});
  a.Number("stiffness", g.stiffness, kPositive, false, {"N/m^1.5", "per foot: f_n = k δ^1.5 (1 + d δ̇)"});
  a.Number("damping", g.damping, kNonNegative, false, {"s/m", "d"});
  a.Number("friction", g.friction, kNonNegative, false, {"", "μ, Coulomb"});
  a.Number("slip_speed", g.slip_speed, kPositive, false, {"m/s", "regularisation of the friction's direction"});
  a.Number("crash_speed", g.crash_speed, kPositive, false, {"m/s", "a foot arriving faster ends the run crashed"});
  a.Bool("ground_effect", g.ground_effect, false, {"", "the Cheeseman–Bennett thrust gain near the ground"});
}

FootState CalcFoot(const GroundPlane& g, const State& x, int foot) {
  const Matrix3d R_IB = x.q_IB.normalized().toRotationMatrix();
  const Vector3d& D = g.feet_B[foot];
  FootState f;
  f.penetration = x.p_I.z() + (R_IB * D).z() - g.z;
  f.penetration_rate = x.v_I.z() + (R_IB * x.w_B.cross(D)).z();
  return f;
}

ContactWrench CalcGroundContact(const GroundPlane& g, const State& x) {
  ContactWrench out;
  const Matrix3d R_IB = x.q_IB.normalized().toRotationMatrix();
  for (int i = 0; i < 4; ++i) {
    const Vector3d& D = g.feet_B[i];
    const Vector3d p_foot_I = x.p_I + R_IB * D;
    const double delta = p_foot_I.z() - g.z;
    if (delta <= 0.0) continue;
    // Velocity of the foot point in I: v + R (w × D).
    const Vector3d v_foot_I = x.v_I + R_IB * x.w_B.cross(D);
    // Hunt–Crossley: the force and its slope vanish at first touch (δ^{3/2}), so CVODE sees a C¹
    // force; the damping grows with the penetration and cannot pull the foot down (f_n ≥ 0).
    const double f_n = std::max(0.0, g.stiffness * delta * std::sqrt(delta) * (1.0 + g.damping * v_foot_I.z()));
    if (f_n == 0.0) continue;
    const Eigen::Vector2d v_t = v_foot_I.head<2>();
    const Eigen::Vector2d f_t = -g.friction * f_n * v_t / std::sqrt(v_t.squaredNorm() + g.slip_speed * g.slip_speed);
    const Vector3d f_I(f_t.x(), f_t.y(), -f_n);  // the ground pushes up (−z)
    out.f_I += f_I;
    out.tau_B += D.cross(R_IB.transpose() * f_I);
    out.normal_force += f_n;
  }
  return out;
}

double GroundEffectGain(double rotor_radius, double height) {
  const double z = std::max(height, 0.5 * rotor_radius);
  const double r = rotor_radius / (4.0 * z);
  return 1.0 / (1.0 - r * r);
}

GroundEffectWrench CalcGroundEffect(const VehicleParams& v, const GroundPlane& g,
                                    const State& x, const Vector4d& omega) {
  GroundEffectWrench out;
  const Matrix3d R_IB = x.q_IB.normalized().toRotationMatrix();
  for (int i = 0; i < 4; ++i) {
    const Vector3d& D = v.rotor_position_B[i];
    const double height = g.z - (x.p_I + R_IB * D).z();  // m above the ground
    const double extra = (GroundEffectGain(g.rotor_radius, height) - 1.0) * v.thrust_coefficient * omega[i] * omega[i];
    const Vector3d f_B(0.0, 0.0, -extra);
    out.f_B += f_B;
    out.tau_B += D.cross(f_B);
  }
  return out;
}

double RestingPenetration(const GroundPlane& g, double weight) {
  // Four feet share m g at rest: k δ^{3/2} = m g / 4.
  return std::pow(weight / (4.0 * g.stiffness), 2.0 / 3.0);
}

}  // namespace mambosim
