#include <mambosim/control/tgelqr.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include <mambosim/control/care.h>
#include <mambosim/math/check.h>
#include <mambosim/math/so3.h>

namespace mambosim {
namespace {

constexpr int kIntegral = kErrorStateDim;  // offset of ξ in the augmented error state

void RequirePositive(const Vector3d& v, const char* name) {
  if (!v.allFinite() || !(v.minCoeff() > 0.0)) {
    throw std::invalid_argument(fmt::format("tgelqr: {} must be finite and positive, got ({}, {}, {})",
                                            name, v.x(), v.y(), v.z()));
  }
}

// Returns v after checking the parameters (used in the constructor's initialiser list, so that
// nothing is built from invalid input).
const VehicleParams& Validated(const TgElqrParams& p, const VehicleParams& v) {
  RequirePositive(p.max_position_error, "max_position_error");
  RequirePositive(p.max_velocity_error, "max_velocity_error");
  RequirePositive(p.max_attitude_error, "max_attitude_error");
  RequirePositive(p.max_rate, "max_rate");
  if (!std::isfinite(p.max_thrust) || !(p.max_thrust > 0.0)) {
    throw std::invalid_argument(
        fmt::format("tgelqr: max_thrust must be finite and positive, got {}", p.max_thrust));
  }
  if (p.relinearise_every < 1) {
    throw std::invalid_argument(
        fmt::format("tgelqr: relinearise_every must be ≥ 1, got {}", p.relinearise_every));
  }
  if (p.integral_action) {
    RequirePositive(p.max_position_integral, "max_position_integral");
    if (!p.integral_limit.allFinite() || !(p.integral_limit.minCoeff() >= 0.0)) {
      throw std::invalid_argument("tgelqr: integral_limit must be finite and non-negative");
    }
  }
  if (!std::isfinite(v.mass) || !(v.mass > 0.0) || !std::isfinite(v.gravity) ||
      !(v.gravity > 0.0) || !v.inertia.allFinite() || !(v.inertia.diagonal().minCoeff() > 0.0)) {
    throw std::invalid_argument("tgelqr: the controller's vehicle model needs mass > 0, "
                                "gravity > 0 and a positive inertia diagonal");
  }
  return v;
}

// Equal shapes and equal doubles, bit for bit.
bool SameBits(const MatrixXd& a, const MatrixXd& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0;
}

/// R_z(ψ)ᵀ, entry by entry as Eigen's AngleAxisd(ψ, e_z).toRotationMatrix() computes R_z(ψ) for
/// the axis (0, 0, 1) (Eigen/src/Geometry/AngleAxis.h), so the bits are the same: the off-axis
/// terms are (1 − c)·0·0 = +0 plus or minus sin ψ·0, and R_zz = (1 − c) + c, which need not be 1.
Matrix3d YawRotationTransposed(double yaw) {
  const double s = std::sin(yaw), c = std::cos(yaw);
  const double cos1 = 1.0 - c;
  const double s0 = s * 0.0;           // sin_axis.x(), .y(): ±0 with the sign of s
  const double t = (cos1 * 0.0) * 0.0; // the cross terms (1 − c) a_i a_j, +0
  const double t_z = (cos1 * 0.0) * 1.0;
  Matrix3d R;                          // R = R_z(ψ), then transposed below
  R(0, 1) = t - s;
  R(1, 0) = t + s;
  R(0, 2) = t_z + s0;
  R(2, 0) = t_z - s0;
  R(1, 2) = t_z - s0;
  R(2, 1) = t_z + s0;
  R(0, 0) = (cos1 * 0.0) * 0.0 + c;
  R(1, 1) = (cos1 * 0.0) * 0.0 + c;
  R(2, 2) = (cos1 * 1.0) * 1.0 + c;
  return R.transpose();
}

}  // namespace

LqrWeights BrysonWeights(const TgElqrParams& p) {
  // Bryson's rule (paper §IV.D): weight = 1 / (largest acceptable value)².
  const int n = p.integral_action ? kErrorStateDim + 3 : kErrorStateDim;
  VectorXd q(n);
  q.segment<3>(kErrorPosition) = p.max_position_error.cwiseAbs2().cwiseInverse();
  q.segment<3>(kErrorVelocity) = p.max_velocity_error.cwiseAbs2().cwiseInverse();
  q.segment<3>(kErrorAttitude) = p.max_attitude_error.cwiseAbs2().cwiseInverse();
  if (p.integral_action) q.segment<3>(kIntegral) = p.max_position_integral.cwiseAbs2().cwiseInverse();
  InputVector r;
  r[kInputThrust] = 1.0 / (p.max_thrust * p.max_thrust);
  r.segment<3>(kInputRate) = p.max_rate.cwiseAbs2().cwiseInverse();
  LqrWeights w;
  w.Q = q.asDiagonal();
  w.R = r.asDiagonal();
  return w;
}

DesignModel TgElqrDesignModel(const TgElqrParams& params, const VehicleParams& vehicle,
                              const Quaterniond& q_IB_ref, const Vector3d& v_B_ref,
                              const Vector3d& w_B_ref) {
  const ErrorStateModel lin =
      LinearizeErrorDynamics(q_IB_ref, v_B_ref, w_B_ref, vehicle.mass, vehicle.gravity);
  const int n = params.integral_action ? kErrorStateDim + 3 : kErrorStateDim;
  DesignModel m;
  m.A = MatrixXd::Zero(n, n);
  m.B = MatrixXd::Zero(n, kErrorInputDim);
  m.A.topLeftCorner<kErrorStateDim, kErrorStateDim>() = lin.A;
  m.B.topRows<kErrorStateDim>() = lin.B;
  // ξ̇ = δp_I: the integrator of the position error.
  if (params.integral_action) m.A.block<3, 3>(kIntegral, kErrorPosition).setIdentity();
  return m;
}

TgElqrController::TgElqrController(const TgElqrParams& params, const VehicleParams& vehicle,
                                   std::shared_ptr<const TgElqrHoverDesign> design)
    : params_(params),
      vehicle_(Validated(params, vehicle)),
      attitude_(params.attitude, vehicle.inertia),
      n_(params.integral_action ? kErrorStateDim + 3 : kErrorStateDim),
      weights_(BrysonWeights(params)) {
  // The paper's design: one LQR about hover (q = 1, v = 0, w = 0).
  const DesignModel m =
      TgElqrDesignModel(params_, vehicle_, Quaterniond::Identity(), Vector3d::Zero(),
                        Vector3d::Zero());
  if (design && SameBits(design->A, m.A) && SameBits(design->B, m.B) && SameBits(design->Q, weights_.Q) &&
      SameBits(design->R, weights_.R)) {
    design_ = std::move(design);  // what Lqr would return for these inputs (it is deterministic)
  } else {
    const LqrResult lqr = Lqr(m.A, m.B, weights_.Q, weights_.R);
    if (!lqr.care.success || !lqr.stable) {
      throw std::invalid_argument("tgelqr: the hover LQR design failed: " + lqr.care.message);
    }
    auto made = std::make_shared<TgElqrHoverDesign>();
    made->A = m.A;
    made->B = m.B;
    made->Q = weights_.Q;
    made->R = weights_.R;
    made->gains.K = lqr.K;
    made->gains.closed_loop_poles = lqr.closed_loop_poles;
    made->gains.stable = lqr.stable;
    made->gains.care_residual = lqr.care.residual;
    design_ = std::move(made);
  }
  hover_ = design_->gains;
  K0_.leftCols(n_) = hover_.K;
  Reset();
}

void TgElqrController::Reset() {
  K_ = K0_;
  K_yaw_ = std::numeric_limits<double>::quiet_NaN();
  integral_I_.setZero();
  q_IB_cmd_ = Quaterniond::Identity();
  w_B_cmd_prev_.setZero();
  t_prev_ = 0.0;
  steps_ = 0;
  saturated_prev_ = false;
  info_ = TgElqrStepInfo{};
}

void TgElqrController::RotateHoverGain(double yaw, GainMatrix* K) const {
  // At a hover with heading ψ, δp' = R_z(ψ)ᵀ δp obeys the ψ = 0 error dynamics (δṗ = R_z(ψ) δv,
  // R_z(ψ)ᵀ e3 = e3), and Q is invariant under it when max_x = max_y; so K_ψ = K_0 T(ψ),
  // T = blockdiag(R_z(ψ)ᵀ, I, I [, R_z(ψ)ᵀ]) (docs/design.md §5.2).
  // Only the δp_I (and ξ) columns change: the others of *K are K0's already (Reset, HoverGainAtYaw).
  // Each product column is summed k = 0, 1, 2 in turn, as Eigen's lazy 4×3·3×3 product does
  // (test_tgelqr compares the bits with the Eigen expression K0 · R_z(ψ)ᵀ).
  const Matrix3d Rz_T = YawRotationTransposed(yaw);
  const auto rotate = [&](int col) {
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < kErrorInputDim; ++i)
        (*K)(i, col + j) = (K0_(i, col) * Rz_T(0, j) + K0_(i, col + 1) * Rz_T(1, j)) + K0_(i, col + 2) * Rz_T(2, j);
  };
  rotate(kErrorPosition);
  if (params_.integral_action) rotate(kIntegral);
}

MatrixXd TgElqrController::HoverGainAtYaw(double yaw) const {
  GainMatrix K = K0_;
  RotateHoverGain(yaw, &K);
  return K.leftCols(n_);
}

MatrixXd TgElqrController::current_gain() const { return K_.leftCols(n_); }

bool TgElqrController::ResolveGain(const FlatState& ref) {
  const DesignModel m = TgElqrDesignModel(params_, vehicle_, ref.q_IB, ref.v_B, ref.w_B);
  // The sign-function solver from scratch goes first (cheaper here than Newton–Kleinman, which
  // needs several Lyapunov solves even warm-started: docs/design.md §14); NK from the gain in use
  // (designed about a nearby reference) is the fallback.
  CareResult care = SolveCare(m.A, m.B, weights_.Q, weights_.R);
  if (!care.success) {
    care = SolveCareNewtonKleinman(m.A, m.B, weights_.Q, weights_.R, MatrixXd(K_.leftCols(n_)));
  }
  if (!care.success) return false;
  // K = R⁻¹ Bᵀ X (R diagonal).
  K_.leftCols(n_) = weights_.R.diagonal().cwiseInverse().asDiagonal() * (m.B.transpose() * care.X);
  return true;
}

Wrench TgElqrController::Step(double t, const State& x, const FlatOutput& ref) {
  // Trajectory generator (paper Eqs 1–7 corrected). A FlatnessError leaves the state untouched.
  return StepFrom(t, x, FlatToState(ref, vehicle_.mass, vehicle_.gravity, params_.attitude_mode));
}

Wrench TgElqrController::StepWithFlatState(double t, const State& x, const FlatReference& ref) {
  if (ref.unit_state && ref.gravity == vehicle_.gravity && ref.mode == params_.attitude_mode)
    return StepFrom(t, x, ref.ForMass(vehicle_.mass));
  return Step(t, x, ref.flat);
}

Wrench TgElqrController::StepFrom(double t, const State& x, const FlatState& fs) {
  const double dt = steps_ == 0 ? 0.0 : t - t_prev_;
  MAMBOSIM_CHECK(std::isfinite(dt) && dt >= 0.0, "tgelqr: control steps must go forward in time");

  // The diagnostics are written in place, every field each step (no copy of the whole record).
  TgElqrStepInfo& info = info_;
  info.reference = fs;
  info.gain_updated = false;
  info.gain_update_failed = false;

  // x̃ = x ⊖ x_ref (docs/design.md §5.2).
  const ReducedState x_r = ReducedFromState(x);
  const ErrorVector dx = Minus(x_r, ReducedFromFlat(fs));

  // ξ = ∫δp_I dt with clamping and conditional integration (anti-windup).
  if (params_.integral_action) {
    for (int i = 0; i < 3; ++i) {
      const double increment = dt * dx[kErrorPosition + i];
      const bool winds_up = saturated_prev_ && increment * integral_I_[i] >= 0.0;
      if (params_.conditional_integration && winds_up) continue;
      integral_I_[i] = std::clamp(integral_I_[i] + increment, -params_.integral_limit[i],
                                  params_.integral_limit[i]);
    }
  }

  if (params_.linearisation == Linearisation::kHover) {
    // The rotation depends on the reference heading only: redone when it changes.
    const double yaw = YawFromQuaternion(fs.q_IB);
    if (yaw != K_yaw_) {
      RotateHoverGain(yaw, &K_);
      K_yaw_ = yaw;
    }
  } else if (steps_ % params_.relinearise_every == 0) {
    info.gain_updated = ResolveGain(fs);
    info.gain_update_failed = !info.gain_updated;
  }

  // u = u_ref − K x̃ (paper §IV.D), u = (F, p, q, r).
  AugmentedError e = AugmentedError::Zero();
  e.head<kErrorStateDim>() = dx;
  e.tail<3>() = integral_I_;
  info.u_ref[kInputThrust] = fs.thrust;
  info.u_ref.segment<3>(kInputRate) = fs.w_B;
  info.u = info.u_ref - K_ * e;
  info.error_state = e.head(n_);
  const double thrust = std::max(info.u[kInputThrust], 0.0);  // a magnitude along −z_B
  const Vector3d w_B_cmd = info.u.segment<3>(kInputRate);

  if (params_.attitude_target == AttitudeTarget::kTrajectory) {
    info.q_IB_target = fs.q_IB;
  } else {
    if (steps_ == 0) {
      q_IB_cmd_ = params_.integrated_target_start == IntegratedTargetStart::kReference ? fs.q_IB
                                                                                       : x_r.q_IB;
    } else {
      // The rate command held over the last period, integrated exactly for constant w.
      q_IB_cmd_ = Plus(q_IB_cmd_, Vector3d(w_B_cmd_prev_ * dt)).normalized();
    }
    info.q_IB_target = q_IB_cmd_;
  }
  info.w_B_cmd = w_B_cmd;

  // Attitude PD (paper Eqs 31–32 corrected); the engine's allocator mixes the wrench.
  Wrench out;
  out.thrust = thrust;
  out.tau_B = attitude_.Torque(x_r.q_IB, x.w_B, info.q_IB_target, w_B_cmd);

  w_B_cmd_prev_ = w_B_cmd;
  t_prev_ = t;
  ++steps_;
  return out;
}

}  // namespace mambosim

namespace mambosim {

namespace {
// Bryson's-rule maxima (TG-ELQR weights 1/max²): 10⁻⁶ … 10⁶ in their units. Their weights then
// span 24 decades, and the hover CARE is still solved to its residual tolerance with any one of
// them at either end; a few decades further (10⁸ … 10²⁰, depending on the key) it is numerically
// singular, and at 10^±154 the weight itself over- or underflows. Combinations inside the bounds
// that still defeat the design are caught by the design check at load.
const Bounds kBrysonMax = Range(1e-6, 1e6);
}  // namespace

void VisitTgElqrParams(Archive& a, TgElqrParams& c) {
  a.Section("lqr", [&c](Archive& s) {
    // Bryson's rule maxima (paper §IV.D): Q = diag(1/max²), R = diag(1/max²).
    s.Section("max_error", [&c](Archive& m) {
      m.Number("x", c.max_position_error.x(), kBrysonMax, true, {"m", "Bryson maximum of δx (in I)"});
      m.Number("y", c.max_position_error.y(), kBrysonMax, true, {"m", "Bryson maximum of δy (in I)"});
      m.Number("z", c.max_position_error.z(), kBrysonMax, true, {"m", "Bryson maximum of δz (in I)"});
      m.Number("u", c.max_velocity_error.x(), kBrysonMax, true, {"m/s", "Bryson maximum of δu (in B)"});
      m.Number("v", c.max_velocity_error.y(), kBrysonMax, true, {"m/s", "Bryson maximum of δv (in B)"});
      m.Number("w", c.max_velocity_error.z(), kBrysonMax, true, {"m/s", "Bryson maximum of δw (in B)"});
      m.Vec3("angle", c.max_attitude_error, kBrysonMax, true, {"rad", "Bryson maxima of δθ (in B)"});
    }, true, {"", "Bryson's rule: Q = diag(1/max²) of the error state"});
    s.Section("max_input", [&c](Archive& m) {
      m.Number("thrust", c.max_thrust, kBrysonMax, true, {"N", "Bryson maximum of δF"});
      m.Vec3("rate", c.max_rate, kBrysonMax, true, {"rad/s", "Bryson maxima of δp, δq, δr"});
    }, true, {"", "Bryson's rule: R = diag(1/max²) of the input"});
    s.Enum("linearisation", c.linearisation,
           {{"hover", Linearisation::kHover}, {"reference", Linearisation::kReference}}, true,
           {"", "one gain at hover rotated with the heading, or the CARE re-solved about the reference"});
    s.Integer("relinearise_every", c.relinearise_every, 1, 1000000, false,
              {"", "control steps between CARE re-solves (linearisation: reference)"});
  }, true, {"", "the error-state LQR (paper §IV.D)"});
  a.Section("integral", [&c](Archive& s) {
    s.Bool("enabled", c.integral_action, true, {"", "integral action on δp (the LQR augmented with ∫δp)"});
    s.Vec3("max_error", c.max_position_integral, kBrysonMax, false, {"m·s", "Bryson maxima of ∫δp"});
    s.Vec3("limit", c.integral_limit, kPositive, false, {"m·s", "clamp of each |∫δp| component"});
    s.Bool("conditional", c.conditional_integration, false,
           {"", "stop integrating outward while the motors saturate"});
  }, false, {"", "integral action on the position error"});
  a.Section("attitude", [&c](Archive& s) {
    s.Enum("reference", c.attitude_mode, {{"heading", AttitudeMode::kHeading}, {"minimum_tilt", AttitudeMode::kMinimumTilt}},
           true, {"", "reference attitude from the thrust direction: following ψ, or the least tilt (paper)"});
    s.Enum("target", c.attitude_target,
           {{"trajectory", AttitudeTarget::kTrajectory}, {"integrated", AttitudeTarget::kIntegrated}}, true,
           {"", "the attitude PD tracks q_ref, or the integrated rate command"});
    s.Enum("integrated_start", c.integrated_target_start,
           {{"reference", IntegratedTargetStart::kReference}, {"measured", IntegratedTargetStart::kMeasured}}, false,
           {"", "where the integrated target starts"});
    s.Vec3("kp", c.attitude.k_p, kPositive, true, {"N·m", "attitude PD gains per body axis, per unit of quaternion vector error"});
    s.Vec3("kd", c.attitude.k_d, kPositive, true, {"N·m/(rad/s)", "attitude PD rate gains per body axis"});
    s.Bool("gyroscopic_feedforward", c.attitude.gyroscopic_feedforward, false, {"", "add w × J w"});
  }, true, {"", "the inner attitude PD"});
}

}  // namespace mambosim
