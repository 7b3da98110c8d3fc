// CARE solver and LQR design (docs/design.md §5.2): closed forms first, then properties over random
// stabilisable systems with a fixed seed, then the quadrotor error-state model, then failures.

#include <mambosim/control/care.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <iomanip>
#include <iostream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>

#include <mambosim/math/so3.h>

namespace mambosim {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using Eigen::VectorXd;

// Closed-form comparisons on O(1) data: the solver ends at backward error ~1e-16, and X enters
// the closed forms through a square root, so a few hundred ulps is the honest bound (measured
// ≤ 4e-16 relative).
constexpr double kClosedFormTol = 1e-12;
// Backward error ‖Res‖_F / (2‖A‖‖X‖ + ‖X‖²‖G‖ + ‖Q‖) (Frobenius norms, G = B R⁻¹ Bᵀ): merely
// forming Res in floating point costs ~n ε relative to those terms, ≈ 3e-15 for n = 12;
// measured ≤ 2e-16 on every problem here.
constexpr double kBackwardErrorTol = 1e-14;
// Header residual ‖Res‖_F / max(1, ‖Q‖_F) on random O(1) systems up to n = 12. It is not scale
// invariant: its round-off floor is ε ‖X‖² ‖G‖ / ‖Q‖, and single-input n = 12 plants reach
// ‖X‖ ≈ 2e3 (measured up to 5e-11 there).
constexpr double kRandomResidualTol = 1e-9;
// Well-scaled problems (closed forms, the quadrotor, ‖X‖ ≲ 1e2): the same floor is ≲ 1e-12
// (measured ~1e-15 for the quadrotor).
constexpr double kWellScaledResidualTol = 1e-12;
// Symmetry is exact: the solver symmetrises X as (X + Xᵀ)/2, whose rounding is symmetric.
constexpr double kSymmetryTol = 0.0;
// λ_min(X) ≥ −kPsdTol ‖X‖₂: round-off in a symmetric eigensolve of an exactly PSD matrix.
constexpr double kPsdTol = 1e-12;
// Two solvers converging to the one stabilising solution agree to its condition number times ε;
// relative Frobenius difference measured ≤ 1e-13 on these problems.
constexpr double kSolverAgreementTol = 1e-10;
// Butterworth poles: eigenvalues of the non-normal closed-loop chain carry round-off amplified by
// the eigenvector condition number (≲ 1e3 for n ≤ 8); measured ≤ 2e-14.
constexpr double kButterworthTol = 1e-9;
// docs/design.md §5.2 quotes the quadrotor's closed-loop poles as "between about −1 and −2.6 rad/s";
// the documented bounds are rounded to two significant figures.
constexpr double kPoleRangeSlack = 0.05;  // rad/s

constexpr double kPi = 3.14159265358979323846;
constexpr double kGravity = 9.81;  // m/s²
constexpr double kMass = 0.063;    // kg (Parrot Mambo)

MatrixXd Residual(const MatrixXd& A, const MatrixXd& B, const MatrixXd& Q, const MatrixXd& R,
                  const MatrixXd& X) {
  return A.transpose() * X + X * A - X * B * R.llt().solve(B.transpose()) * X + Q;
}

double NormalisedResidual(const MatrixXd& A, const MatrixXd& B, const MatrixXd& Q,
                          const MatrixXd& R, const MatrixXd& X) {
  return Residual(A, B, Q, R, X).norm() / std::max(1.0, Q.norm());
}

double BackwardError(const MatrixXd& A, const MatrixXd& B, const MatrixXd& Q, const MatrixXd& R,
                     const MatrixXd& X) {
  const double g = (B * R.llt().solve(B.transpose())).norm();
  const double x = X.norm();
  return Residual(A, B, Q, R, X).norm() / (2.0 * A.norm() * x + x * x * g + Q.norm());
}

double MaxRealPart(const MatrixXd& F) {
  return Eigen::EigenSolver<MatrixXd>(F, false).eigenvalues().real().maxCoeff();
}

double MinEigenvalue(const MatrixXd& S) {
  return Eigen::SelfAdjointEigenSolver<MatrixXd>(S, Eigen::EigenvaluesOnly).eigenvalues()(0);
}

MatrixXd RandomMatrix(Eigen::Index rows, Eigen::Index cols, std::mt19937* rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  MatrixXd M(rows, cols);
  for (Eigen::Index j = 0; j < cols; ++j) {
    for (Eigen::Index i = 0; i < rows; ++i) M(i, j) = normal(*rng);
  }
  return M;
}

// Error-state model of docs/design.md §5.2 linearised at a reference with attitude R = R_IBᵀ(q_ref),
// body velocity v_r and body rate w_r; x̃ = (δp, δv, δθ), u = (δF, δw):
//   A = [[0, Rᵀ, −Rᵀ[v_r]×], [0, −[w_r]×, g[R e3]×], [0, 0, −[w_r]×]],
//   B = [[0, 0], [−e3/m, [v_r]×], [0, I]].
struct LinearModel {
  MatrixXd A;
  MatrixXd B;
};

LinearModel QuadrotorErrorModel(const Matrix3d& R, const Vector3d& v_r, const Vector3d& w_r) {
  const Vector3d e3 = Vector3d::UnitZ();
  LinearModel model{MatrixXd::Zero(9, 9), MatrixXd::Zero(9, 4)};
  model.A.block<3, 3>(0, 3) = R.transpose();
  model.A.block<3, 3>(0, 6) = -R.transpose() * Skew(v_r);
  model.A.block<3, 3>(3, 3) = -Skew(w_r);
  model.A.block<3, 3>(3, 6) = kGravity * Skew(R * e3);
  model.A.block<3, 3>(6, 6) = -Skew(w_r);
  model.B.block<3, 1>(3, 0) = -e3 / kMass;
  model.B.block<3, 3>(3, 1) = Skew(v_r);
  model.B.block<3, 3>(6, 1) = Matrix3d::Identity();
  return model;
}

LinearModel QuadrotorHoverModel() {
  return QuadrotorErrorModel(Matrix3d::Identity(), Vector3d::Zero(), Vector3d::Zero());
}

// Bryson's rule with the paper's maximum errors (docs/design.md §5.2).
MatrixXd QuadrotorQ() {
  VectorXd max_error(9);
  max_error << 2.0, 2.0, 1.0,  // m
      100.0, 100.0, 2.4,       // m/s
      2.0, 2.0, 2.0;           // rad
  return max_error.cwiseInverse().cwiseAbs2().asDiagonal();
}

MatrixXd QuadrotorR() {
  VectorXd max_input(4);
  max_input << 0.5,   // N
      2.0, 2.0, 2.0;  // rad/s
  return max_input.cwiseInverse().cwiseAbs2().asDiagonal();
}

// A non-hover reference: tilted (roll 0.2, pitch −0.15, yaw 0.7 rad), moving at 1.7 m/s,
// turning at 0.62 rad/s.
LinearModel QuadrotorManoeuvreModel() {
  const Matrix3d R_IB = QuaternionFromEulerZyx(0.2, -0.15, 0.7).toRotationMatrix();
  return QuadrotorErrorModel(R_IB.transpose(), Vector3d(1.5, -0.8, 0.2), Vector3d(0.3, -0.2, 0.5));
}

void ExpectValidSolution(const MatrixXd& A, const MatrixXd& B, const MatrixXd& Q, const MatrixXd& R,
                         const CareResult& care, double residual_tol) {
  ASSERT_TRUE(care.success) << care.message;
  ASSERT_EQ(care.X.rows(), A.rows());
  ASSERT_EQ(care.X.cols(), A.rows());
  const double residual = NormalisedResidual(A, B, Q, R, care.X);
  EXPECT_LE(residual, residual_tol);
  EXPECT_LE(BackwardError(A, B, Q, R, care.X), kBackwardErrorTol);
  EXPECT_LE(care.residual, residual_tol);
  EXPECT_LE((care.X - care.X.transpose()).norm(), kSymmetryTol);
  EXPECT_GE(MinEigenvalue(care.X), -kPsdTol * care.X.norm());
  const MatrixXd K = R.llt().solve(B.transpose() * care.X);
  EXPECT_LT(MaxRealPart(A - B * K), 0.0);
}

// ---------------------------------------------------------------------------------------------
// Closed forms.

TEST(Care, ScalarMatchesClosedForm) {
  // GIVEN ẋ = a x + b u, cost ∫ q x² + r u²; 2 a x − b² x²/r + q = 0 has the stabilising root
  //   x = (a + √(a² + b² q / r)) r / b²,  closed-loop pole a − b² x / r = −√(a² + b² q / r).
  struct Case {
    double a, b, q, r;
  };
  const std::vector<Case> cases = {{0.0, 1.0, 1.0, 1.0},  {1.0, 1.0, 1.0, 1.0},
                                   {-2.0, 0.5, 3.0, 0.1}, {5.0, 2.0, 0.0, 1.0},
                                   {-1.0, 3.0, 0.0, 2.0}, {0.3, -1.5, 10.0, 0.01}};
  for (const Case& c : cases) {
    const MatrixXd A = MatrixXd::Constant(1, 1, c.a);
    const MatrixXd B = MatrixXd::Constant(1, 1, c.b);
    const MatrixXd Q = MatrixXd::Constant(1, 1, c.q);
    const MatrixXd R = MatrixXd::Constant(1, 1, c.r);
    const double root = std::sqrt(c.a * c.a + c.b * c.b * c.q / c.r);
    const double x_exact = (c.a + root) * c.r / (c.b * c.b);

    // WHEN solved
    const LqrResult lqr = Lqr(A, B, Q, R);

    // THEN X, K and the pole match the closed form
    ASSERT_TRUE(lqr.care.success) << lqr.care.message;
    EXPECT_NEAR(lqr.X(0, 0), x_exact, kClosedFormTol * std::max(1.0, x_exact))
        << "a=" << c.a << " b=" << c.b << " q=" << c.q << " r=" << c.r;
    EXPECT_NEAR(lqr.K(0, 0), c.b * x_exact / c.r,
                kClosedFormTol * std::max(1.0, std::abs(lqr.K(0, 0))));
    EXPECT_NEAR(lqr.closed_loop_poles(0).real(), -root, kClosedFormTol * std::max(1.0, root));
    EXPECT_TRUE(lqr.stable);
  }
}

TEST(Care, DoubleIntegratorMatchesClosedForm) {
  // GIVEN ṗ = v, v̇ = u, Q = diag(q1, q2), R = r. Entry by entry the CARE gives
  //   x12 = √(q1 r),  x22 = √(r (q2 + 2 √(q1 r))),  x11 = x12 x22 / r,
  //   K = [√(q1/r), √((q2 + 2√(q1 r))/r)].
  struct Case {
    double q1, q2, r;
  };
  const std::vector<Case> cases = {
      {1.0, 1.0, 1.0}, {4.0, 0.0, 0.25}, {0.01, 3.0, 10.0}, {100.0, 0.5, 1e-3}};
  MatrixXd A(2, 2);
  A << 0.0, 1.0, 0.0, 0.0;
  MatrixXd B(2, 1);
  B << 0.0, 1.0;
  for (const Case& c : cases) {
    MatrixXd Q = MatrixXd::Zero(2, 2);
    Q.diagonal() << c.q1, c.q2;
    const MatrixXd R = MatrixXd::Constant(1, 1, c.r);
    const double x12 = std::sqrt(c.q1 * c.r);
    const double x22 = std::sqrt(c.r * (c.q2 + 2.0 * x12));
    MatrixXd X_exact(2, 2);
    X_exact << x12 * x22 / c.r, x12, x12, x22;
    MatrixXd K_exact(1, 2);
    K_exact << std::sqrt(c.q1 / c.r), std::sqrt((c.q2 + 2.0 * x12) / c.r);

    // WHEN solved
    const LqrResult lqr = Lqr(A, B, Q, R);

    // THEN X and K match the closed form
    ASSERT_TRUE(lqr.care.success) << lqr.care.message;
    EXPECT_LE((lqr.X - X_exact).norm(), kClosedFormTol * X_exact.norm())
        << "q1=" << c.q1 << " q2=" << c.q2 << " r=" << c.r << "\nX=\n"
        << lqr.X;
    EXPECT_LE((lqr.K - K_exact).norm(), kClosedFormTol * K_exact.norm());
    EXPECT_TRUE(lqr.stable);
  }
}

TEST(Care, IntegratorChainGivesButterworthPoles) {
  // GIVEN n integrators in series, output y = x1, Q = CᵀC, R = 1. The symmetric root locus
  // 1 + G(s) G(−s) = 0 with G = 1/sⁿ puts the optimal poles on the unit circle (Butterworth):
  // the left-half-plane roots of s²ⁿ = (−1)ⁿ⁺¹.
  for (Eigen::Index n = 1; n <= 8; ++n) {
    MatrixXd A = MatrixXd::Zero(n, n);
    A.topRightCorner(n - 1, n - 1) = MatrixXd::Identity(n - 1, n - 1);
    MatrixXd B = MatrixXd::Zero(n, 1);
    B(n - 1, 0) = 1.0;
    MatrixXd Q = MatrixXd::Zero(n, n);
    Q(0, 0) = 1.0;
    const MatrixXd R = MatrixXd::Identity(1, 1);

    // WHEN solved
    const LqrResult lqr = Lqr(A, B, Q, R);

    // THEN every pole has unit magnitude and the poles are spaced π/n apart in angle
    ASSERT_TRUE(lqr.care.success) << "n=" << n << ": " << lqr.care.message;
    ExpectValidSolution(A, B, Q, R, lqr.care, kWellScaledResidualTol);
    // The LHP roots sit at angles π/2 + π(2k − 1)/(2n), k = 1..n: the pair nearest the
    // imaginary axis at ±(π/2 + π/(2n)).
    double min_abs_angle = kPi;
    for (Eigen::Index i = 0; i < n; ++i) {
      EXPECT_NEAR(std::abs(lqr.closed_loop_poles(i)), 1.0, kButterworthTol) << "n=" << n;
      min_abs_angle = std::min(min_abs_angle, std::abs(std::arg(lqr.closed_loop_poles(i))));
    }
    EXPECT_NEAR(min_abs_angle, kPi / 2.0 + kPi / (2.0 * static_cast<double>(n)), kButterworthTol)
        << "n=" << n;
  }
}

TEST(Care, ZeroInputReducesToLyapunov) {
  // GIVEN a Hurwitz A and an input matrix of zeros: the CARE is the Lyapunov equation
  // Aᵀ X + X A + Q = 0, whose solution is the cost-to-go ∫ e^{Aᵀt} Q e^{At} dt.
  MatrixXd A(2, 2);
  A << -1.0, 2.0, 0.0, -3.0;
  const MatrixXd B = MatrixXd::Zero(2, 1);
  const MatrixXd Q = MatrixXd::Identity(2, 2);
  const MatrixXd R = MatrixXd::Identity(1, 1);
  // By hand: x11 = 1/2, x12 = x11 · 2 / 4 = 1/4, x22 = (1 + 4 x12) / 6 = 1/3.
  MatrixXd X_exact(2, 2);
  X_exact << 0.5, 0.25, 0.25, 1.0 / 3.0;

  const CareResult care = SolveCare(A, B, Q, R);

  ExpectValidSolution(A, B, Q, R, care, kWellScaledResidualTol);
  EXPECT_LE((care.X - X_exact).norm(), kClosedFormTol);
}

// ---------------------------------------------------------------------------------------------
// Properties over random stabilisable systems.

TEST(Care, RandomSystemsResidualSymmetryPsdStability) {
  // GIVEN random (A, B, Q = CᵀC rank-deficient, R PD), fixed seed. Gaussian A has about half of
  // its eigenvalues in the right half-plane; generic (A, B) is controllable, (C, A) observable.
  std::mt19937 rng(20240611);
  int unstable_open_loop = 0;
  double worst_residual = 0.0;
  int max_iterations = 0;
  for (const Eigen::Index n : {1, 2, 3, 5, 8, 12}) {
    for (int trial = 0; trial < 4; ++trial) {
      const Eigen::Index m = 1 + (trial * n) / 4;
      const Eigen::Index p = std::max<Eigen::Index>(1, n / 2);
      const MatrixXd A = RandomMatrix(n, n, &rng);
      const MatrixXd B = RandomMatrix(n, m, &rng);
      const MatrixXd C = RandomMatrix(p, n, &rng);
      const MatrixXd D = RandomMatrix(m, m, &rng);
      const MatrixXd Q = C.transpose() * C;
      const MatrixXd R = D.transpose() * D + 0.1 * MatrixXd::Identity(m, m);
      if (MaxRealPart(A) > 0.0) ++unstable_open_loop;

      // WHEN solved
      const LqrResult lqr = Lqr(A, B, Q, R);

      // THEN the residual is at round-off, X is symmetric PSD, and A − B K is Hurwitz
      SCOPED_TRACE("n=" + std::to_string(n) + " m=" + std::to_string(m) +
                   " trial=" + std::to_string(trial));
      ExpectValidSolution(A, B, Q, R, lqr.care, kRandomResidualTol);
      ASSERT_TRUE(lqr.stable);
      EXPECT_LT(lqr.closed_loop_poles.real().maxCoeff(), 0.0);
      worst_residual = std::max(worst_residual, lqr.care.residual);
      max_iterations = std::max(max_iterations, lqr.care.iterations);
    }
  }
  // The sample really exercises open-loop unstable plants.
  EXPECT_GE(unstable_open_loop, 15);
  std::cout << "random systems: " << unstable_open_loop << "/24 open-loop unstable, worst residual "
            << worst_residual << ", max iterations " << max_iterations << "\n";
}

TEST(Care, NewtonKleinmanAgreesWithSignFunction) {
  // GIVEN random unstable systems and a stabilising start: the LQR gain for other weights
  // (Q = I, R = I). The stabilising CARE solution is unique, so both methods must meet.
  std::mt19937 rng(7);
  for (const Eigen::Index n : {2, 4, 7, 10}) {
    const Eigen::Index m = std::max<Eigen::Index>(1, n / 3);
    const MatrixXd A = RandomMatrix(n, n, &rng);
    const MatrixXd B = RandomMatrix(n, m, &rng);
    const MatrixXd C = RandomMatrix(n, n, &rng);
    const MatrixXd Q = C.transpose() * C;
    const MatrixXd R = MatrixXd::Identity(m, m) * 0.5;
    const LqrResult start = Lqr(A, B, MatrixXd::Identity(n, n), MatrixXd::Identity(m, m));
    ASSERT_TRUE(start.stable) << start.care.message;

    // WHEN solved both ways
    const CareResult sign = SolveCare(A, B, Q, R);
    const CareResult newton = SolveCareNewtonKleinman(A, B, Q, R, start.K);

    // THEN both are valid and agree
    SCOPED_TRACE("n=" + std::to_string(n));
    ExpectValidSolution(A, B, Q, R, sign, kRandomResidualTol);
    ExpectValidSolution(A, B, Q, R, newton, kRandomResidualTol);
    EXPECT_LE((sign.X - newton.X).norm(), kSolverAgreementTol * sign.X.norm());
  }
}

TEST(Care, NewtonKleinmanFromZeroGainOnHurwitzPlant) {
  // GIVEN a Hurwitz plant, where K0 = 0 is stabilising
  std::mt19937 rng(11);
  const Eigen::Index n = 6;
  MatrixXd A = RandomMatrix(n, n, &rng);
  A -= (MaxRealPart(A) + 0.5) * MatrixXd::Identity(n, n);
  const MatrixXd B = RandomMatrix(n, 2, &rng);
  const MatrixXd Q = MatrixXd::Identity(n, n);
  const MatrixXd R = MatrixXd::Identity(2, 2);

  const CareResult newton = SolveCareNewtonKleinman(A, B, Q, R, MatrixXd::Zero(2, n));
  const CareResult sign = SolveCare(A, B, Q, R);

  ExpectValidSolution(A, B, Q, R, newton, kRandomResidualTol);
  EXPECT_LE((sign.X - newton.X).norm(), kSolverAgreementTol * sign.X.norm());
}

// ---------------------------------------------------------------------------------------------
// The quadrotor error-state LQR (docs/design.md §5.2).

TEST(Care, QuadrotorHoverLqr) {
  // GIVEN the 9-state hover model and Bryson weights
  const LinearModel model = QuadrotorHoverModel();
  const MatrixXd Q = QuadrotorQ();
  const MatrixXd R = QuadrotorR();

  // WHEN the LQR is designed
  const LqrResult lqr = Lqr(model.A, model.B, Q, R);

  // THEN the residual is at round-off, the loop is stable, and the poles lie in the documented
  // band between about −1 and −2.6 rad/s
  ExpectValidSolution(model.A, model.B, Q, R, lqr.care, kWellScaledResidualTol);
  ASSERT_TRUE(lqr.stable);
  const Eigen::IOFormat fmt(4, 0, ", ", "\n", "  [", "]");
  // Printed with round-off-level entries (structurally zero couplings) shown as 0.
  const MatrixXd K_shown = lqr.K.unaryExpr([](double k) { return std::abs(k) < 1e-12 ? 0.0 : k; });
  std::cout << lqr.care.message << "\nK (4×9) =\n" << K_shown.format(fmt) << "\nclosed-loop poles:";
  for (Eigen::Index i = 0; i < lqr.closed_loop_poles.size(); ++i) {
    std::cout << " " << std::setprecision(4) << lqr.closed_loop_poles(i);
    EXPECT_LE(lqr.closed_loop_poles(i).real(), -1.0 + kPoleRangeSlack);
    EXPECT_GE(lqr.closed_loop_poles(i).real(), -2.6 - kPoleRangeSlack);
  }
  std::cout << "\n";

  // AND the decoupled channels match their closed forms. Yaw: θ̇_z = r, q = r_w = 1/4, a scalar
  // CARE with K = √(q/r) = 1. Altitude: ż = v_z, v̇_z = −δF/m, a double integrator with input
  // gain −1/m: with u' = −δF/m (weight r' = r m²) the double-integrator gains give K_F = −m K'.
  EXPECT_NEAR(lqr.K(3, 8), 1.0, kClosedFormTol);
  const double q1 = Q(2, 2), q2 = Q(5, 5), r_scaled = R(0, 0) * kMass * kMass;
  EXPECT_NEAR(lqr.K(0, 2), -kMass * std::sqrt(q1 / r_scaled), kClosedFormTol);
  EXPECT_NEAR(lqr.K(0, 5), -kMass * std::sqrt((q2 + 2.0 * std::sqrt(q1 * r_scaled)) / r_scaled),
              kClosedFormTol);
}

TEST(Care, QuadrotorManoeuvreLqr) {
  // GIVEN the model linearised at a tilted, moving, turning reference (extra skew terms)
  const LinearModel model = QuadrotorManoeuvreModel();
  const MatrixXd Q = QuadrotorQ();
  const MatrixXd R = QuadrotorR();

  // WHEN the LQR is designed
  const LqrResult lqr = Lqr(model.A, model.B, Q, R);

  // THEN it is a valid stabilising solution
  ExpectValidSolution(model.A, model.B, Q, R, lqr.care, kWellScaledResidualTol);
  EXPECT_TRUE(lqr.stable);
}

TEST(Care, QuadrotorWarmStartFromHoverGain) {
  // GIVEN the hover gain as the stabilising start at a manoeuvre reference (gain scheduling)
  const LinearModel hover = QuadrotorHoverModel();
  const LinearModel manoeuvre = QuadrotorManoeuvreModel();
  const MatrixXd Q = QuadrotorQ();
  const MatrixXd R = QuadrotorR();
  const LqrResult hover_lqr = Lqr(hover.A, hover.B, Q, R);
  ASSERT_TRUE(hover_lqr.stable);
  ASSERT_LT(MaxRealPart(manoeuvre.A - manoeuvre.B * hover_lqr.K), 0.0);

  // WHEN solved by Newton–Kleinman from it and by the sign function from scratch
  const CareResult newton = SolveCareNewtonKleinman(manoeuvre.A, manoeuvre.B, Q, R, hover_lqr.K);
  const CareResult sign = SolveCare(manoeuvre.A, manoeuvre.B, Q, R);

  // THEN the two agree
  ExpectValidSolution(manoeuvre.A, manoeuvre.B, Q, R, newton, kWellScaledResidualTol);
  ExpectValidSolution(manoeuvre.A, manoeuvre.B, Q, R, sign, kWellScaledResidualTol);
  EXPECT_LE((sign.X - newton.X).norm(), kSolverAgreementTol * sign.X.norm());
  std::cout << "warm start: " << newton.message << "\n";
}

// ---------------------------------------------------------------------------------------------
// Failures are reported, not thrown.

TEST(Care, ReportsUnstableUncontrollableMode) {
  // GIVEN ẋ1 = x1 (unstable, no input reaches it), ẋ2 = −2 x2 + u
  MatrixXd A(2, 2);
  A << 1.0, 0.0, 0.0, -2.0;
  MatrixXd B(2, 1);
  B << 0.0, 1.0;
  const MatrixXd Q = MatrixXd::Identity(2, 2);
  const MatrixXd R = MatrixXd::Identity(1, 1);

  LqrResult lqr;
  EXPECT_NO_THROW(lqr = Lqr(A, B, Q, R));

  EXPECT_FALSE(lqr.care.success);
  EXPECT_NE(lqr.care.message.find("stabilisable"), std::string::npos) << lqr.care.message;
  EXPECT_FALSE(lqr.stable);
  EXPECT_EQ(lqr.K.size(), 0);
}

TEST(Care, ReportsUncontrollableModeOnImaginaryAxis) {
  // GIVEN an unactuated integrator (ẋ1 = 0) or an unactuated undamped oscillator next to an
  // actuated mode: H keeps that eigenvalue on the imaginary axis, no stabilising X exists
  MatrixXd A_integrator(2, 2);
  A_integrator << 0.0, 0.0, 0.0, -1.0;
  MatrixXd B_integrator(2, 1);
  B_integrator << 0.0, 1.0;
  MatrixXd A_oscillator = MatrixXd::Zero(4, 4);
  A_oscillator(0, 1) = 1.0;
  A_oscillator(1, 0) = -1.0;
  A_oscillator(2, 3) = 1.0;
  MatrixXd B_oscillator = MatrixXd::Zero(4, 1);
  B_oscillator(3, 0) = 1.0;
  const MatrixXd R = MatrixXd::Identity(1, 1);

  for (const CareResult& care :
       {SolveCare(A_integrator, B_integrator, MatrixXd::Identity(2, 2), R),
        SolveCare(A_oscillator, B_oscillator, MatrixXd::Identity(4, 4), R)}) {
    EXPECT_FALSE(care.success);
    EXPECT_NE(care.message.find("imaginary axis"), std::string::npos) << care.message;
  }
}

TEST(Care, ReportsRNotPositiveDefinite) {
  MatrixXd A(2, 2);
  A << 0.0, 1.0, 0.0, 0.0;
  const MatrixXd B = MatrixXd::Identity(2, 2);
  const MatrixXd Q = MatrixXd::Identity(2, 2);
  const std::vector<VectorXd> bad_diagonals = {(VectorXd(2) << 1.0, -1.0).finished(),
                                               (VectorXd(2) << 1.0, 0.0).finished(),
                                               (VectorXd(2) << 0.0, 0.0).finished()};
  for (const VectorXd& d : bad_diagonals) {
    const CareResult care = SolveCare(A, B, Q, d.asDiagonal().toDenseMatrix());
    EXPECT_FALSE(care.success);
    EXPECT_NE(care.message.find("R is not positive definite"), std::string::npos) << care.message;
  }
}

TEST(Care, ReportsBadQ) {
  const MatrixXd A = -MatrixXd::Identity(2, 2);
  const MatrixXd B = MatrixXd::Identity(2, 1);
  const MatrixXd R = MatrixXd::Identity(1, 1);
  MatrixXd Q_indefinite(2, 2);
  Q_indefinite << 1.0, 0.0, 0.0, -1.0;
  MatrixXd Q_asymmetric(2, 2);
  Q_asymmetric << 1.0, 0.5, 0.0, 1.0;
  EXPECT_NE(SolveCare(A, B, Q_indefinite, R).message.find("positive semi-definite"),
            std::string::npos);
  EXPECT_NE(SolveCare(A, B, Q_asymmetric, R).message.find("not symmetric"), std::string::npos);
}

TEST(Care, ReportsDimensionMismatchAndNonFiniteInput) {
  const MatrixXd A = MatrixXd::Identity(3, 3);
  const MatrixXd B = MatrixXd::Ones(3, 2);
  const MatrixXd Q = MatrixXd::Identity(3, 3);
  const MatrixXd R = MatrixXd::Identity(2, 2);
  const std::vector<CareResult> failures = {
      SolveCare(MatrixXd::Identity(3, 2), B, Q, R),  // A not square
      SolveCare(MatrixXd(0, 0), MatrixXd(0, 1), MatrixXd(0, 0), R),
      SolveCare(A, MatrixXd::Ones(2, 2), Q, R),                   // B rows ≠ n
      SolveCare(A, B, MatrixXd::Identity(2, 2), R),               // Q wrong size
      SolveCare(A, B, Q, MatrixXd::Identity(3, 3)),               // R wrong size
      SolveCareNewtonKleinman(A, B, Q, R, MatrixXd::Zero(3, 2)),  // K0 transposed
  };
  for (const CareResult& care : failures) {
    EXPECT_FALSE(care.success);
    EXPECT_NE(care.message.find("must"), std::string::npos) << care.message;
  }

  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  MatrixXd A_nan = A;
  A_nan(1, 2) = nan;
  MatrixXd B_inf = B;
  B_inf(0, 1) = inf;
  MatrixXd R_nan = R;
  R_nan(0, 0) = nan;
  for (const CareResult& care :
       {SolveCare(A_nan, B, Q, R), SolveCare(A, B_inf, Q, R), SolveCare(A, B, Q, R_nan)}) {
    EXPECT_FALSE(care.success);
    EXPECT_NE(care.message.find("non-finite"), std::string::npos) << care.message;
  }
}

TEST(Care, NewtonKleinmanRejectsNonStabilisingStart) {
  // GIVEN an unstable plant and K0 = 0, which leaves it unstable
  MatrixXd A(2, 2);
  A << 0.0, 1.0, 2.0, 0.0;
  MatrixXd B(2, 1);
  B << 0.0, 1.0;
  const CareResult care = SolveCareNewtonKleinman(A, B, MatrixXd::Identity(2, 2),
                                                  MatrixXd::Identity(1, 1), MatrixXd::Zero(1, 2));
  EXPECT_FALSE(care.success);
  EXPECT_NE(care.message.find("does not stabilise"), std::string::npos) << care.message;
}

}  // namespace
}  // namespace mambosim
