#include <mambosim/trajectory/takeoff.h>

#include <cmath>
#include <stdexcept>

namespace mambosim {

namespace {

// Coefficients c_0..c_7 of p(τ), τ ∈ [0, 1], with derivatives d0 (at τ = 0) and d1 (at τ = 1) of
// orders 0..3 given in time units over a segment of length T (d/dt = (1/T) d/dτ).
Eigen::Matrix<double, 1, 8> Hermite7(const Eigen::Vector4d& d0, const Eigen::Vector4d& d1, double T) {
  Eigen::Matrix<double, 1, 8> c;
  const double scale[4] = {1.0, T, T * T, T * T * T};
  const double fact[4] = {1.0, 1.0, 2.0, 6.0};
  for (int k = 0; k < 4; ++k) c[k] = d0[k] * scale[k] / fact[k];
  // The end conditions Σ_k k!/(k−r)! c_k = d1_r T^r, r = 0..3, solved for c_4..c_7.
  Eigen::Matrix4d M;
  Eigen::Vector4d rhs;
  for (int r = 0; r < 4; ++r) {
    auto falling = [r](int k) {
      double f = 1.0;
      for (int i = 0; i < r; ++i) f *= (k - i);
      return f;
    };
    double known = 0.0;
    for (int k = 0; k < 4; ++k) known += falling(k) * c[k];
    for (int k = 4; k < 8; ++k) M(r, k - 4) = falling(k);
    rhs[r] = d1[r] * scale[r] - known;
  }
  c.tail<4>() = M.fullPivLu().solve(rhs).transpose();
  return c;
}

}  // namespace

TakeoffReference::TakeoffReference(std::shared_ptr<const Reference> flight, const Vector3d& start_I, double duration)
    : flight_(std::move(flight)), duration_(duration) {
  if (!flight_) throw std::invalid_argument("take-off needs the flight reference it rises to");
  if (!(duration > 0.0)) throw std::invalid_argument("take-off duration must be > 0");
  const FlatOutput end = flight_->Evaluate(0.0);
  for (int axis = 0; axis < 3; ++axis) {
    coeffs_.row(axis) = Hermite7(Eigen::Vector4d(start_I[axis], 0.0, 0.0, 0.0),
                                 Eigen::Vector4d(end.p_I[axis], end.v_I[axis], end.a_I[axis], end.j_I[axis]), duration);
  }
  // Yaw: hold the flight's initial heading, then meet its rate and acceleration at the joint.
  coeffs_.row(3) = Hermite7(Eigen::Vector4d(end.yaw, 0.0, 0.0, 0.0), Eigen::Vector4d(end.yaw, end.yaw_rate, end.yaw_accel, 0.0),
                            duration);
}

std::optional<SpecificThrustExtremes> TakeoffReference::PieceThrustExtremes(double gravity, double duration) const {
  if (duration <= duration_) return std::nullopt;
  std::optional<SpecificThrustExtremes> e = flight_->PieceThrustExtremes(gravity, duration - duration_);
  if (e) {
    e->t_min += duration_;
    e->t_max += duration_;
  }
  return e;
}

FlatOutput TakeoffReference::Evaluate(double t) const {
  if (t >= duration_) return flight_->Evaluate(t - duration_);
  const double T = duration_;
  const double tau = t <= 0.0 ? 0.0 : t / T;
  // Derivatives of Σ c_k τ^k up to order 4, then d/dt = (1/T) d/dτ.
  Eigen::Matrix<double, 4, 5> d = Eigen::Matrix<double, 4, 5>::Zero();
  for (int row = 0; row < 4; ++row) {
    for (int k = 7; k >= 0; --k) {
      for (int r = 4; r >= 0; --r) {
        if (k < r) continue;
        double f = 1.0;
        for (int i = 0; i < r; ++i) f *= (k - i);
        d(row, r) += f * coeffs_(row, k) * std::pow(tau, k - r);
      }
    }
  }
  FlatOutput out;
  const double inv[5] = {1.0, 1.0 / T, 1.0 / (T * T), 1.0 / (T * T * T), 1.0 / (T * T * T * T)};
  for (int axis = 0; axis < 3; ++axis) {
    out.p_I[axis] = d(axis, 0);
    out.v_I[axis] = d(axis, 1) * inv[1];
    out.a_I[axis] = d(axis, 2) * inv[2];
    out.j_I[axis] = d(axis, 3) * inv[3];
    out.s_I[axis] = d(axis, 4) * inv[4];
  }
  out.yaw = d(3, 0);
  out.yaw_rate = d(3, 1) * inv[1];
  out.yaw_accel = d(3, 2) * inv[2];
  return out;
}

}  // namespace mambosim
