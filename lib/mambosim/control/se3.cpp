#include <mambosim/control/se3.h>

#include <algorithm>

namespace mambosim {

void VisitSe3Params(Archive& a, Se3Params& p) {
  a.Section("params", [&p](Archive& s) { VisitTrackingGains(s, p.gains); }, false, {"", "the loop gains"});
}

Se3Controller::Se3Controller(const Se3Params& params, const VehicleParams& model)
    : TrackingController(params.gains, model) {}

Wrench Se3Controller::Step(double /*t*/, const State& x, const FlatOutput& ref) {
  const double m = model_.mass;
  const Vector3d e3 = Vector3d::UnitZ();
  const Matrix3d R = x.q_IB.normalized().toRotationMatrix();
  const Vector3d b3 = R * e3;
  const Vector3d e_x = x.p_I - ref.p_I;
  const Vector3d e_v = x.v_I - ref.v_I;
  // Lee et al. Eqs 11–12 in NED: A = −k_x e_x − k_v e_v − m g e3 + m ẍ_d, f = −A·R e3.
  const Vector3d A = -k_.k_x.cwiseProduct(e_x) - k_.k_v.cwiseProduct(e_v) - m * model_.gravity * e3 + m * ref.a_I;
  const double f = -A.dot(b3);
  // Ȧ and Ä along the closed loop: the model's acceleration a = g e3 − (f/m) b3 and its
  // derivative with ḃ3 = R (Ω × e3) and ḟ = −Ȧ·b3 − A·ḃ3 (the paper's "derivatives of the
  // desired force", here in closed form rather than numerically).
  const Vector3d a = model_.gravity * e3 - (f / m) * b3;
  const Vector3d e_v_dot = a - ref.a_I;
  const Vector3d A_dot = -k_.k_x.cwiseProduct(e_v) - k_.k_v.cwiseProduct(e_v_dot) + m * ref.j_I;
  const Vector3d b3_dot = R * x.w_B.cross(e3);
  const double f_dot = -A_dot.dot(b3) - A.dot(b3_dot);
  const Vector3d a_dot = -(f_dot * b3 + f * b3_dot) / m;
  const Vector3d e_v_ddot = a_dot - ref.j_I;
  const Vector3d A_ddot = -k_.k_x.cwiseProduct(e_v_dot) - k_.k_v.cwiseProduct(e_v_ddot) + m * ref.s_I;
  desired_ = DesiredFrameFromForce(A, A_dot, A_ddot, ref.yaw, ref.yaw_rate, ref.yaw_accel, m);

  // Attitude (Lee et al. Eqs 10, 13, 16): errors on SO(3) and the moment with its feed-forward.
  const Matrix3d& R_d = desired_.R_IB;
  const Matrix3d RtRd = R.transpose() * R_d;
  const Vector3d e_R = AttitudeError(R_d, R);
  const Vector3d w_d_B = RtRd * desired_.w_B;  // Rᵀ R_d Ω_d
  const Vector3d e_W = x.w_B - w_d_B;
  const Matrix3d& J = model_.inertia;
  Wrench out;
  out.thrust = std::max(0.0, f);
  out.tau_B = -k_.k_R.cwiseProduct(e_R) - k_.k_W.cwiseProduct(e_W) + x.w_B.cross(J * x.w_B) -
              J * (x.w_B.cross(w_d_B) - RtRd * desired_.w_dot_B);
  return out;
}

}  // namespace mambosim
