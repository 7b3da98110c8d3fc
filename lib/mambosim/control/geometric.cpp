#include <mambosim/control/geometric.h>

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include <mambosim/control/flatness.h>

namespace mambosim {

namespace {

void CheckLoop(double frequency, double damping, const char* what) {
  if (!(std::isfinite(frequency) && frequency > 0.0 && std::isfinite(damping) && damping > 0.0))
    throw std::invalid_argument(fmt::format("{}: natural frequency and damping must be positive and finite", what));
}

/// n = u/‖u‖ and its first two time derivatives from u, u̇, ü.
struct Unit {
  Vector3d n, n_dot, n_ddot;
};
Unit Normalise(const Vector3d& u, const Vector3d& u_dot, const Vector3d& u_ddot) {
  const double norm = u.norm();
  Unit r;
  r.n = u / norm;
  const double norm_dot = r.n.dot(u_dot);                        // d‖u‖/dt
  r.n_dot = (u_dot - norm_dot * r.n) / norm;                    // (I − n nᵀ) u̇ / ‖u‖
  const double norm_ddot = r.n_dot.dot(u_dot) + r.n.dot(u_ddot);
  r.n_ddot = (u_ddot - norm_ddot * r.n - 2.0 * norm_dot * r.n_dot) / norm;
  return r;
}

}  // namespace

void VisitTrackingGains(Archive& a, TrackingGains& g) {
  const Bounds frequency = Range(0.01, 1000.0), damping = Range(0.01, 10.0);
  a.Number("position_frequency_xy", g.position_frequency_xy, frequency, false,
           {"rad/s", "natural frequency of the north and east position loops"});
  a.Number("position_frequency_z", g.position_frequency_z, frequency, false,
           {"rad/s", "natural frequency of the down position loop"});
  a.Number("position_damping", g.position_damping, damping, false, {"", "damping ratio of the position loops"});
  a.Number("attitude_frequency_rp", g.attitude_frequency_rp, frequency, false,
           {"rad/s", "natural frequency of the roll and pitch loops"});
  a.Number("attitude_frequency_yaw", g.attitude_frequency_yaw, frequency, false,
           {"rad/s", "natural frequency of the yaw loop"});
  a.Number("attitude_damping", g.attitude_damping, damping, false, {"", "damping ratio of the attitude loops"});
}

GeometricGains GainsFor(const TrackingGains& g, const VehicleParams& model) {
  CheckLoop(g.position_frequency_xy, g.position_damping, "position loop (xy)");
  CheckLoop(g.position_frequency_z, g.position_damping, "position loop (z)");
  CheckLoop(g.attitude_frequency_rp, g.attitude_damping, "attitude loop (roll, pitch)");
  CheckLoop(g.attitude_frequency_yaw, g.attitude_damping, "attitude loop (yaw)");
  const Vector3d wp(g.position_frequency_xy, g.position_frequency_xy, g.position_frequency_z);
  const Vector3d wa(g.attitude_frequency_rp, g.attitude_frequency_rp, g.attitude_frequency_yaw);
  const Vector3d J = model.inertia.diagonal();
  GeometricGains k;
  k.k_x = model.mass * wp.cwiseAbs2();
  k.k_v = 2.0 * g.position_damping * model.mass * wp;
  k.k_R = J.cwiseProduct(wa.cwiseAbs2());
  k.k_W = 2.0 * g.attitude_damping * J.cwiseProduct(wa);
  return k;
}

DesiredFrame DesiredFrameFromForce(const Vector3d& A, const Vector3d& A_dot, const Vector3d& A_ddot, double yaw,
                                   double yaw_rate, double yaw_accel, double mass) {
  if (!(A.norm() >= mass * kMinSpecificThrust)) {
    throw FlatnessError(fmt::format("desired force ({:.4g}, {:.4g}, {:.4g}) N leaves no thrust direction", A.x(),
                                    A.y(), A.z()));
  }
  const Unit b3 = Normalise(-A, -A_dot, -A_ddot);
  const double c = std::cos(yaw), s = std::sin(yaw);
  const Vector3d b1(c, s, 0.0);
  const Vector3d b1_dot = yaw_rate * Vector3d(-s, c, 0.0);
  const Vector3d b1_ddot = yaw_accel * Vector3d(-s, c, 0.0) - yaw_rate * yaw_rate * b1;
  const Vector3d C = b3.n.cross(b1);
  if (!(C.norm() > 1e-9)) {
    throw FlatnessError(fmt::format("thrust direction along the heading (yaw {:.4g} rad): desired frame undefined", yaw));
  }
  const Vector3d C_dot = b3.n_dot.cross(b1) + b3.n.cross(b1_dot);
  const Vector3d C_ddot = b3.n_ddot.cross(b1) + 2.0 * b3.n_dot.cross(b1_dot) + b3.n.cross(b1_ddot);
  const Unit b2 = Normalise(C, C_dot, C_ddot);
  DesiredFrame f;
  f.R_IB.col(0) = b2.n.cross(b3.n);
  f.R_IB.col(1) = b2.n;
  f.R_IB.col(2) = b3.n;
  Matrix3d R_dot, R_ddot;
  R_dot.col(0) = b2.n_dot.cross(b3.n) + b2.n.cross(b3.n_dot);
  R_dot.col(1) = b2.n_dot;
  R_dot.col(2) = b3.n_dot;
  R_ddot.col(0) = b2.n_ddot.cross(b3.n) + 2.0 * b2.n_dot.cross(b3.n_dot) + b2.n.cross(b3.n_ddot);
  R_ddot.col(1) = b2.n_ddot;
  R_ddot.col(2) = b3.n_ddot;
  // Ṙ = R [Ω]×, and d/dt [Ω]× = Rᵀ R̈ − [Ω]×², whose skew part is Rᵀ R̈'s ([Ω]×² is symmetric).
  const Matrix3d W = f.R_IB.transpose() * R_dot;
  f.w_B = 0.5 * Vee(W - W.transpose());
  const Matrix3d W_dot = f.R_IB.transpose() * R_ddot;
  f.w_dot_B = 0.5 * Vee(W_dot - W_dot.transpose());
  return f;
}

Vector3d AttitudeError(const Matrix3d& R_d, const Matrix3d& R) {
  return 0.5 * Vee(R_d.transpose() * R - R.transpose() * R_d);
}

Vector3d Vee(const Matrix3d& S) { return Vector3d(S(2, 1), S(0, 2), S(1, 0)); }

}  // namespace mambosim
