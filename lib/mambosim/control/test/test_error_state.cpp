// Error state of TG-ELQR: ⊕/⊖ round trips, and the analytic A(x_ref), B(x_ref) of docs/design.md §5.2
// against central finite differences of the nonlinear error dynamics through ⊕/⊖ (manif style).

#include <random>

#include <gtest/gtest.h>

#include <mambosim/control/error_state.h>
#include <mambosim/math/so3.h>

namespace mambosim {
namespace {

constexpr double kMass = 0.063;    // kg, the Mambo (docs/design.md §2)
constexpr double kGravity = 9.81;  // m/s²
constexpr double kAlgebraTol = 1e-12;  // round-off of O(1) quantities

// Nested central differences: the time derivative of δθ = Log(q_ref* ⊗ q) is itself a central
// difference over ±kTimeStep along the flows, and the Jacobian a central difference over ±kFdStep
// in x̃ or ũ. Truncation: O(kFdStep²) and O(kTimeStep²) times third derivatives of size
// ≲ g·|w|² ≈ 40 ⇒ ~1e-7; round-off: ε/(kTimeStep·kFdStep) ≈ 1e-16/1e-8 = 1e-8. Entries of A, B
// are up to g = 9.81 and 1/m = 15.9, so an analytic error (a wrong sign, a missing transpose)
// shows up at O(1), seven orders above the tolerance.
constexpr double kTimeStep = 1e-4;  // s
constexpr double kFdStep = 1e-4;    // rad, m, m/s, N, rad/s
constexpr double kJacobianTol = 2e-6;

// x̃̇ = d/dt (x ⊖ x_ref) with ẋ = f(x, u), ẋ_ref = f(x_ref, u_ref), x = x_ref ⊕ x̃, u = u_ref + ũ.
// δp and δv live in vector spaces, so their rates are exact differences of f; δθ's rate is the
// central difference of Log(q_ref(±h)* ⊗ q(±h)) along the quaternion flows q(h) = q + h q̇ (unit
// normalised; first order is all a central difference needs).
ErrorVector ErrorRate(const ReducedState& x_ref, const ReducedInput& u_ref, const ErrorVector& dx,
                      const InputVector& du) {
  const ReducedState x = Plus(x_ref, dx);
  ReducedInput u;
  u.thrust = u_ref.thrust + du[kInputThrust];
  u.w_B = u_ref.w_B + du.segment<3>(kInputRate);
  const ReducedStateDerivative f = ReducedDynamics(x, u, kMass, kGravity);
  const ReducedStateDerivative f_ref = ReducedDynamics(x_ref, u_ref, kMass, kGravity);

  auto flow = [](const Quaterniond& q, const Vector4d& q_dot, double h) {
    return Quaterniond(q.w() + h * q_dot[0], q.x() + h * q_dot[1], q.y() + h * q_dot[2],
                       q.z() + h * q_dot[3])
        .normalized();
  };
  const double h = kTimeStep;
  const Vector3d theta_plus = Minus(flow(x.q_IB, f.q_IB_dot, h), flow(x_ref.q_IB, f_ref.q_IB_dot, h));
  const Vector3d theta_minus =
      Minus(flow(x.q_IB, f.q_IB_dot, -h), flow(x_ref.q_IB, f_ref.q_IB_dot, -h));

  ErrorVector rate;
  rate.segment<3>(kErrorPosition) = f.p_I_dot - f_ref.p_I_dot;
  rate.segment<3>(kErrorVelocity) = f.v_B_dot - f_ref.v_B_dot;
  rate.segment<3>(kErrorAttitude) = (theta_plus - theta_minus) / (2 * h);
  return rate;
}

ErrorStateModel FiniteDifferenceModel(const ReducedState& x_ref, const ReducedInput& u_ref) {
  ErrorStateModel m;
  for (int j = 0; j < kErrorStateDim; ++j) {
    const ErrorVector e = kFdStep * ErrorVector::Unit(j);
    m.A.col(j) = (ErrorRate(x_ref, u_ref, e, InputVector::Zero()) -
                  ErrorRate(x_ref, u_ref, -e, InputVector::Zero())) /
                 (2 * kFdStep);
  }
  for (int j = 0; j < kErrorInputDim; ++j) {
    const InputVector e = kFdStep * InputVector::Unit(j);
    m.B.col(j) = (ErrorRate(x_ref, u_ref, ErrorVector::Zero(), e) -
                  ErrorRate(x_ref, u_ref, ErrorVector::Zero(), -e)) /
                 (2 * kFdStep);
  }
  return m;
}

TEST(ErrorState, PlusMinusRoundTrip) {
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    ReducedState x_ref;
    x_ref.p_I = Vector3d(n(rng), n(rng), n(rng));
    x_ref.v_B = Vector3d(n(rng), n(rng), n(rng));
    x_ref.q_IB = Quaterniond(Vector4d(n(rng), n(rng), n(rng), n(rng)).normalized());
    ErrorVector dx;
    for (int i = 0; i < kErrorStateDim; ++i) dx[i] = n(rng);
    dx.segment<3>(kErrorAttitude) *= 0.9;  // keep |δθ| < π so Log is the inverse of Exp
    if (dx.segment<3>(kErrorAttitude).norm() >= M_PI) continue;
    EXPECT_LT((Minus(Plus(x_ref, dx), x_ref) - dx).norm(), kAlgebraTol);
  }
}

TEST(ErrorState, AttitudeErrorIsBodyFrameRotationFromReference) {
  // δθ = Log(q_ref* ⊗ q): a rotation about the reference's body x axis shows up in δθ_x only.
  ReducedState x_ref;
  x_ref.q_IB = QuaternionFromEulerZyx(0.3, -0.2, 1.1);
  ReducedState x = x_ref;
  x.q_IB = x_ref.q_IB * Exp(Vector3d(0.05, 0.0, 0.0));
  const ErrorVector dx = Minus(x, x_ref);
  EXPECT_LT((dx.segment<3>(kErrorAttitude) - Vector3d(0.05, 0.0, 0.0)).norm(), kAlgebraTol);
}

TEST(ErrorState, ReducedStateFromPlantStateUsesBodyVelocity) {
  State s;
  s.q_IB = QuaternionFromEulerZyx(0.1, 0.2, 0.3);
  s.v_I = Vector3d(1.0, -2.0, 0.5);
  const ReducedState r = ReducedFromState(s);
  EXPECT_LT((s.q_IB * r.v_B - s.v_I).norm(), kAlgebraTol);  // v_I = R_IB v_B
}

TEST(ErrorStateJacobians, MatchFiniteDifferencesAtHover) {
  // GIVEN the hover reference (q = 1, v = 0, w = 0, F = m g)
  ReducedState x_ref;
  x_ref.p_I = Vector3d(0.0, 0.0, -1.0);
  ReducedInput u_ref;
  u_ref.thrust = kMass * kGravity;
  // WHEN the analytic and finite-difference models are formed
  const ErrorStateModel analytic = HoverErrorDynamics(kMass, kGravity);
  const ErrorStateModel fd = FiniteDifferenceModel(x_ref, u_ref);
  // THEN they agree
  EXPECT_LT((analytic.A - fd.A).cwiseAbs().maxCoeff(), kJacobianTol) << "FD A:\n" << fd.A;
  EXPECT_LT((analytic.B - fd.B).cwiseAbs().maxCoeff(), kJacobianTol) << "FD B:\n" << fd.B;
  // AND the hover model is the paper's: δv̇ = g [e3]× δθ, δv̇_z = −δF/m
  EXPECT_NEAR(analytic.A(kErrorVelocity + 0, kErrorAttitude + 1), -kGravity, kAlgebraTol);
  EXPECT_NEAR(analytic.A(kErrorVelocity + 1, kErrorAttitude + 0), kGravity, kAlgebraTol);
  EXPECT_NEAR(analytic.B(kErrorVelocity + 2, kInputThrust), -1.0 / kMass, kAlgebraTol);
}

TEST(ErrorStateJacobians, MatchFiniteDifferencesAtRandomNonHoverReferences) {
  // GIVEN random tilted references with nonzero body velocity and rates (fixed seed)
  std::mt19937 rng(20240531);
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> speed(-3.0, 3.0);   // m/s
  std::uniform_real_distribution<double> rate(-2.0, 2.0);    // rad/s
  std::uniform_real_distribution<double> thrust(0.3, 1.7);   // × m g
  for (int trial = 0; trial < 20; ++trial) {
    ReducedState x_ref;
    x_ref.p_I = Vector3d(n(rng), n(rng), n(rng));
    x_ref.v_B = Vector3d(speed(rng), speed(rng), speed(rng));
    x_ref.q_IB = Quaterniond(Vector4d(n(rng), n(rng), n(rng), n(rng)).normalized());
    ReducedInput u_ref;
    u_ref.thrust = thrust(rng) * kMass * kGravity;
    u_ref.w_B = Vector3d(rate(rng), rate(rng), rate(rng));
    // WHEN the analytic and finite-difference models are formed
    const ErrorStateModel analytic =
        LinearizeErrorDynamics(x_ref.q_IB, x_ref.v_B, u_ref.w_B, kMass, kGravity);
    const ErrorStateModel fd = FiniteDifferenceModel(x_ref, u_ref);
    // THEN they agree entry by entry
    EXPECT_LT((analytic.A - fd.A).cwiseAbs().maxCoeff(), kJacobianTol)
        << "trial " << trial << "\nanalytic A:\n" << analytic.A << "\nFD A:\n" << fd.A;
    EXPECT_LT((analytic.B - fd.B).cwiseAbs().maxCoeff(), kJacobianTol)
        << "trial " << trial << "\nanalytic B:\n" << analytic.B << "\nFD B:\n" << fd.B;
  }
}

TEST(ErrorStateJacobians, ErrorDynamicsVanishOnTheReference) {
  // x̃ = 0, ũ = 0 is an equilibrium of the error dynamics about any reference, so the LQR's
  // feed-forward u_ref is exact.
  ReducedState x_ref;
  x_ref.q_IB = QuaternionFromEulerZyx(0.4, -0.3, 2.0);
  x_ref.v_B = Vector3d(1.0, -0.5, 0.2);
  ReducedInput u_ref{0.7, Vector3d(0.3, -1.0, 0.5)};
  const ErrorVector rate = ErrorRate(x_ref, u_ref, ErrorVector::Zero(), InputVector::Zero());
  EXPECT_LT(rate.norm(), kAlgebraTol);
}

}  // namespace
}  // namespace mambosim
