#include <mambosim/control/mellinger.h>

#include <algorithm>

namespace mambosim {

void VisitMellingerParams(Archive& a, MellingerParams& p) {
  a.Section("params", [&p](Archive& s) { VisitTrackingGains(s, p.gains); }, false, {"", "the loop gains"});
}

MellingerController::MellingerController(const MellingerParams& params, const VehicleParams& model)
    : TrackingController(params.gains, model) {}

Wrench MellingerController::Step(double /*t*/, const State& x, const FlatOutput& ref) {
  const double m = model_.mass;
  const Vector3d e3 = Vector3d::UnitZ();
  const Matrix3d R = x.q_IB.normalized().toRotationMatrix();
  // Mellinger & Kumar Eqs 6–7 in NED (gravity +g e3, thrust along −z_B).
  const Vector3d F_des = -k_.k_x.cwiseProduct(x.p_I - ref.p_I) - k_.k_v.cwiseProduct(x.v_I - ref.v_I) -
                         m * model_.gravity * e3 + m * ref.a_I;
  const double u1 = -F_des.dot(R * e3);
  // Eq. 8 and the flatness map of §III: z_B,des ∥ −F_des, x_B,des from the heading; ω_des from
  // h_ω = (m/‖F_des‖)(I − z_B z_Bᵀ) j_T (p = h_ω·y_B, q = −h_ω·x_B in NED) and the yaw rate.
  // The reference's jerk only: F_des's own derivative (the error terms') is not fed forward.
  desired_ = DesiredFrameFromForce(F_des, m * ref.j_I, Vector3d::Zero(), ref.yaw, ref.yaw_rate, 0.0, m);
  desired_.w_dot_B.setZero();
  const Vector3d e_R = AttitudeError(desired_.R_IB, R);
  const Vector3d e_w = x.w_B - desired_.w_B;
  Wrench out;
  out.thrust = std::max(0.0, u1);
  out.tau_B = -k_.k_R.cwiseProduct(e_R) - k_.k_W.cwiseProduct(e_w);  // Eq. 10
  return out;
}

}  // namespace mambosim
