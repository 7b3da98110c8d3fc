#include <mambosim/control/indi.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace mambosim {

void VisitIndiParams(Archive& a, IndiParams& p) {
  a.Section("params", [&p](Archive& s) {
    VisitTrackingGains(s, p.gains);
    s.Number("filter_frequency", p.filter_frequency, Range(0.1, 10000.0), false,
             {"rad/s", "natural frequency of the low-pass on the angular acceleration and the torque estimate"});
    s.Number("filter_damping", p.filter_damping, Range(0.01, 10.0), false, {"", "damping ratio of that low-pass"});
  }, false, {"", "the loop gains and the filter"});
}

LowPass2::LowPass2(double frequency, double damping, double ts) {
  if (!(std::isfinite(frequency) && frequency > 0.0 && std::isfinite(damping) && damping > 0.0 && ts > 0.0))
    throw std::invalid_argument("INDI filter: frequency, damping and period must be positive and finite");
  const double K = 2.0 / ts, w2 = frequency * frequency;
  const double a0 = K * K + 2.0 * damping * frequency * K + w2;
  b0 = w2 / a0;
  b1 = 2.0 * w2 / a0;
  b2 = w2 / a0;
  a1 = (2.0 * w2 - 2.0 * K * K) / a0;
  a2 = (K * K - 2.0 * damping * frequency * K + w2) / a0;
}

void LowPass2::Reset(const Vector3d& x) { x1_ = x2_ = y1_ = y2_ = x; }

Vector3d LowPass2::Step(const Vector3d& x) {
  const Vector3d y = b0 * x + b1 * x1_ + b2 * x2_ - a1 * y1_ - a2 * y2_;
  x2_ = x1_;
  x1_ = x;
  y2_ = y1_;
  y1_ = y;
  return y;
}

IndiController::IndiController(const IndiParams& params, const VehicleParams& model)
    : TrackingController(params.gains, model), params_(params) {
  LowPass2(params.filter_frequency, params.filter_damping, 0.005);  // checks the filter's parameters
}

void IndiController::Reset() {
  alpha_filter_.reset();
  tau_filter_.reset();
  have_command_ = false;
  t_prev_ = 0.0;
  w_prev_.setZero();
  w_cmd_.setZero();
  w_rotor_.setZero();
  tau_mean_.setZero();
  alpha_des_.setZero();
}

void IndiController::PropagateMotors(double dt) {
  // Over the period the held command gives ω(t) = c + (ω0 − c) e^{−t/τ}: the exact mean of ω²
  // (thrust and torque are linear in it) and the speed at its end.
  Vector4d mean_sq, next;
  const double tau = model_.motor_time_constant;
  for (int i = 0; i < 4; ++i) {
    const double c = w_cmd_[i], d = w_rotor_[i] - w_cmd_[i];
    if (tau > 0.0) {
      const double e1 = std::exp(-dt / tau);
      mean_sq[i] = c * c + 2.0 * c * d * (tau / dt) * (1.0 - e1) + d * d * (tau / (2.0 * dt)) * (1.0 - e1 * e1);
      next[i] = c + d * e1;
    } else {
      mean_sq[i] = c * c;
      next[i] = c;
    }
  }
  tau_mean_ = RotorWrench(model_, mean_sq.cwiseSqrt()).tau_B;
  w_rotor_ = next;
}

Wrench IndiController::Step(double t, const State& x, const FlatOutput& ref) {
  const double m = model_.mass;
  const Vector3d e3 = Vector3d::UnitZ();
  const Matrix3d R = x.q_IB.normalized().toRotationMatrix();
  // Outer loop (differential flatness): the desired force with the reference's acceleration, the
  // desired frame's rate and angular acceleration from the reference's jerk and snap.
  const Vector3d A = -k_.k_x.cwiseProduct(x.p_I - ref.p_I) - k_.k_v.cwiseProduct(x.v_I - ref.v_I) -
                     m * model_.gravity * e3 + m * ref.a_I;
  const double f = -A.dot(R * e3);
  desired_ = DesiredFrameFromForce(A, m * ref.j_I, m * ref.s_I, ref.yaw, ref.yaw_rate, ref.yaw_accel, m);
  const Matrix3d RtRd = R.transpose() * desired_.R_IB;
  const Vector3d w_d_B = RtRd * desired_.w_B;
  const Vector3d J = model_.inertia.diagonal();
  // α_des: the attitude loop as an angular acceleration (k_R/J = ω², k_Ω/J = 2ζω per axis) with
  // the desired frame's feed-forward, as Lee et al.'s moment divided by J.
  alpha_des_ = -k_.k_R.cwiseQuotient(J).cwiseProduct(AttitudeError(desired_.R_IB, R)) -
               k_.k_W.cwiseQuotient(J).cwiseProduct(x.w_B - w_d_B) - x.w_B.cross(w_d_B) +
               RtRd * desired_.w_dot_B;
  Wrench out;
  out.thrust = std::max(0.0, f);
  if (!have_command_) {
    // First step: no angular acceleration measured yet; the model's inversion.
    out.tau_B = model_.inertia * alpha_des_ + x.w_B.cross(model_.inertia * x.w_B);
  } else {
    const double dt = t - t_prev_;
    PropagateMotors(dt);
    const Vector3d alpha = (x.w_B - w_prev_) / dt;  // the mean over the period just ended
    if (!alpha_filter_) {
      alpha_filter_.emplace(params_.filter_frequency, params_.filter_damping, dt);
      tau_filter_.emplace(params_.filter_frequency, params_.filter_damping, dt);
      alpha_filter_->Reset(alpha);
      tau_filter_->Reset(tau_mean_);
    }
    const Vector3d alpha_f = alpha_filter_->Step(alpha);
    const Vector3d tau_f = tau_filter_->Step(tau_mean_);
    out.tau_B = tau_f + model_.inertia * (alpha_des_ - alpha_f);  // the incremental law
  }
  t_prev_ = t;
  w_prev_ = x.w_B;
  return out;
}

void IndiController::Allocated(const Allocation& allocation) {
  for (int i = 0; i < 4; ++i) w_cmd_[i] = std::sqrt(model_.command_to_speed_sq * allocation.motor_cmd[i]);
  if (!have_command_) {
    w_rotor_ = w_cmd_;  // the motors are assumed to run at the first command (an on-reference start)
    have_command_ = true;
  }
}

}  // namespace mambosim
