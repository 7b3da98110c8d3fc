// Minimum-snap planner (docs/design.md §6): closed forms, continuity, optimality against an
// independent KKT solve and null-space perturbations, allocation, errors, yaw, feasibility.

#include <mambosim/trajectory/min_snap.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

namespace mambosim {
namespace {

// Round-off of a well-conditioned dense solve on O(1) data (ε ≈ 2.2e-16 times a modest
// condition number and the ~10³ size of the endpoint-derivative map's entries).
constexpr double kSolveTol = 1e-9;
// Pure polynomial evaluation of O(1) coefficients: a few ulps times the degree.
constexpr double kEvalTol = 1e-12;

double FallingFactorial(int j, int k) {
  if (k > j) return 0.0;
  double f = 1.0;
  for (int i = 0; i < k; ++i) f *= j - i;
  return f;
}

std::vector<double> Breaks(const std::vector<double>& durations) {
  std::vector<double> b{0.0};
  for (double d : durations) b.push_back(b.back() + d);
  return b;
}

// ----- an independent formulation: the equality-constrained QP on stacked τ-coefficients -----

// Stacked coefficients x = [c_0; …; c_{N−1}] of a spline.
Eigen::VectorXd Stack(const PiecewisePolynomial& pp) {
  const int n = pp.Degree() + 1;
  Eigen::VectorXd x(n * pp.NumSegments());
  for (int i = 0; i < pp.NumSegments(); ++i) x.segment(i * n, n) = pp.Coefficients(i);
  return x;
}

// Cost Hessian of ∫ snap² dt in x, from ∫₀¹ τ^a τ^b = 1/(a+b+1) written out here again.
template <typename S = double>
Eigen::Matrix<S, -1, -1> TestHessian(const std::vector<double>& durations, int degree) {
  const int n = degree + 1, ns = static_cast<int>(durations.size());
  Eigen::Matrix<S, -1, -1> h = Eigen::Matrix<S, -1, -1>::Zero(n * ns, n * ns);
  for (int s = 0; s < ns; ++s) {
    for (int i = 4; i < n; ++i) {
      for (int j = 4; j < n; ++j) {
        h(s * n + i, s * n + j) = S(FallingFactorial(i, 4) * FallingFactorial(j, 4)) /
                                  S(i + j - 7) / std::pow(S(durations[s]), 7);
      }
    }
  }
  return h;
}

// A x = b: knots at both ends of each segment, derivatives 1–4 continuous at interior knots,
// v = a = j = 0 at both ends (snap free).
template <typename S = double>
void TestConstraints(const std::vector<double>& knots, const std::vector<double>& durations,
                     int degree, Eigen::Matrix<S, -1, -1>* a, Eigen::Matrix<S, -1, 1>* b) {
  const int n = degree + 1, ns = static_cast<int>(durations.size());
  const int rows = 2 * ns + 4 * (ns - 1) + 6;
  *a = Eigen::Matrix<S, -1, -1>::Zero(rows, n * ns);
  *b = Eigen::Matrix<S, -1, 1>::Zero(rows);
  // d^k/dt^k of segment s at τ ∈ {0, 1} as a row over its coefficients.
  const auto deriv_row = [&](int s, int tau, int k) {
    Eigen::Matrix<S, 1, -1> r = Eigen::Matrix<S, 1, -1>::Zero(n * ns);
    for (int j = k; j < n; ++j) {
      if (tau == 1 || j == k)
        r(s * n + j) = S(FallingFactorial(j, k)) / std::pow(S(durations[s]), k);
    }
    return r;
  };
  int row = 0;
  for (int s = 0; s < ns; ++s) {
    a->row(row) = deriv_row(s, 0, 0);
    (*b)(row++) = knots[s];
    a->row(row) = deriv_row(s, 1, 0);
    (*b)(row++) = knots[s + 1];
  }
  for (int s = 0; s + 1 < ns; ++s) {
    for (int k = 1; k <= 4; ++k) a->row(row++) = deriv_row(s, 1, k) - deriv_row(s + 1, 0, k);
  }
  for (int k = 1; k <= 3; ++k) {
    a->row(row++) = deriv_row(0, 0, k);
    a->row(row++) = deriv_row(ns - 1, 1, k);
  }
}

// Orthonormal basis of the null space of A (right singular vectors of zero singular values).
template <typename S = double>
Eigen::Matrix<S, -1, -1> NullSpace(const Eigen::Matrix<S, -1, -1>& a) {
  Eigen::JacobiSVD<Eigen::Matrix<S, -1, -1>> svd(a, Eigen::ComputeFullV);
  const auto& sv = svd.singularValues();
  int rank = 0;
  while (rank < sv.size() && sv(rank) > S(1e-10) * sv(0)) ++rank;
  return svd.matrixV().rightCols(a.cols() - rank);
}

struct Problem {
  std::vector<double> knots, durations;
};

// Random knots in [−2, 2] m and durations in [0.5, 2] s, fixed seed per segment count.
Problem RandomProblem(int segments, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> pos(-2.0, 2.0), dur(0.5, 2.0);
  Problem p;
  for (int i = 0; i <= segments; ++i) p.knots.push_back(pos(rng));
  for (int i = 0; i < segments; ++i) p.durations.push_back(dur(rng));
  return p;
}

// Gauss–Legendre nodes and weights on [0, 1] (Golub–Welsch), n points: exact to degree 2n − 1.
void GaussLegendre01(int n, Eigen::VectorXd* nodes, Eigen::VectorXd* weights) {
  Eigen::MatrixXd jac = Eigen::MatrixXd::Zero(n, n);
  for (int k = 1; k < n; ++k) jac(k, k - 1) = jac(k - 1, k) = k / std::sqrt(4.0 * k * k - 1.0);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(jac);
  *nodes = (es.eigenvalues().array() + 1.0) / 2.0;
  *weights = es.eigenvectors().row(0).transpose().array().square();  // sums to 1 on [0, 1]
}

// ∫ snap² dt by quadrature of the library's own evaluation.
double QuadratureSnapCost(const PiecewisePolynomial& pp) {
  Eigen::VectorXd x, w;
  GaussLegendre01(8, &x, &w);  // snap² has degree 10 ≤ 15
  double cost = 0.0;
  for (int s = 0; s < pp.NumSegments(); ++s) {
    const double dur = pp.Breaks()[s + 1] - pp.Breaks()[s];
    for (int q = 0; q < x.size(); ++q)
      cost += w(q) * dur * std::pow(pp.EvaluateSegment(s, x(q), 4), 2);
  }
  return cost;
}

// ============================================ closed forms ======================================

TEST(MinSnap, SingleRestToRestSegmentIsTheSeventhOrderClosedForm) {
  // GIVEN one segment p0 → p1 in T, v = a = j = 0 at both ends, snap free (docs/design.md §6).
  // THEN p(τ) = p0 + (p1 − p0)(35τ⁴ − 84τ⁵ + 70τ⁶ − 20τ⁷): Euler–Lagrange gives p⁽⁸⁾ = 0, and
  // the 8 end conditions fix the septic; the 9th-order space contains it, so c8 = c9 = 0.
  const double p0 = 0.3, p1 = -1.7, t = 2.5;
  const PiecewisePolynomial pp = PlanMinimumSnap({p0, p1}, {t});
  ASSERT_EQ(pp.Degree(), 9);
  Eigen::VectorXd expected = Eigen::VectorXd::Zero(10);
  expected << p0, 0, 0, 0, 35 * (p1 - p0), -84 * (p1 - p0), 70 * (p1 - p0), -20 * (p1 - p0), 0, 0;
  for (int j = 0; j < 10; ++j) EXPECT_NEAR(pp.Coefficients(0)(j), expected(j), kSolveTol) << j;
  // Peak speed 35/16 of the mean speed at τ = ½ (the allocation rule's number).
  EXPECT_NEAR(pp.Evaluate(0.5 * t, 1), 35.0 / 16.0 * (p1 - p0) / t, kSolveTol);
}

TEST(MinSnap, PinnedEndSnapGivesTheNinthOrderClosedForm) {
  // GIVEN snap also fixed to 0 at both ends. THEN the unique 9th-order polynomial with
  // derivatives 1–4 zero at both ends: p0 + Δ(126τ⁵ − 420τ⁶ + 540τ⁷ − 315τ⁸ + 70τ⁹),
  // and it costs more than the free-snap optimum (the extra constraint is active).
  const double p0 = 1.0, p1 = 3.0, t = 1.5, delta = p1 - p0;
  EndDerivatives rest_pinned;
  rest_pinned.snap = 0.0;
  const PiecewisePolynomial pinned = PlanMinimumSnap({p0, p1}, {t}, rest_pinned, rest_pinned);
  Eigen::VectorXd expected(10);
  expected << p0, 0, 0, 0, 0, 126 * delta, -420 * delta, 540 * delta, -315 * delta, 70 * delta;
  for (int j = 0; j < 10; ++j) EXPECT_NEAR(pinned.Coefficients(0)(j), expected(j), kSolveTol) << j;

  // ∫ snap² dt = Δ²/T⁷ ∫₀¹ (d⁴p/dτ⁴)² dτ: 1814400/11 for this polynomial, 100800 for the septic
  // (exact rational integrals of the closed forms), a ratio of 1.64.
  const double scale = delta * delta / std::pow(t, 7);
  const double pinned_cost = pinned.IntegratedSquaredDerivative(4);
  EXPECT_NEAR(pinned_cost, 1814400.0 / 11.0 * scale, kSolveTol * pinned_cost);
  const double free_cost = PlanMinimumSnap({p0, p1}, {t}).IntegratedSquaredDerivative(4);
  EXPECT_NEAR(free_cost, 100800.0 * scale, kSolveTol * free_cost);
}

TEST(MinSnap, MinimumJerkSegmentIsTheQuinticClosedForm) {
  // The yaw planner: ψ̇ = ψ̈ = 0 at both ends, ψ⃛ free; Euler–Lagrange gives ψ⁽⁶⁾ = 0, so the
  // 7th-order space returns the quintic ψ0 + Δ(10τ³ − 15τ⁴ + 6τ⁵).
  const double y0 = 0.5, y1 = 2.0, t = 3.0, delta = y1 - y0;
  const PiecewisePolynomial pp = PlanMinimumJerk({y0, y1}, {t});
  ASSERT_EQ(pp.Degree(), 7);
  Eigen::VectorXd expected(8);
  expected << y0, 0, 0, 10 * delta, -15 * delta, 6 * delta, 0, 0;
  for (int j = 0; j < 8; ++j) EXPECT_NEAR(pp.Coefficients(0)(j), expected(j), kSolveTol) << j;
  // ∫ jerk² dt = 720 Δ²/T⁵ (exact integral of (60 − 360τ + 360τ²)²).
  const double cost = pp.IntegratedSquaredDerivative(3);
  EXPECT_NEAR(cost, 720.0 * delta * delta / std::pow(t, 5), kSolveTol * cost);
  // Evaluation clamps t to [t_0, t_N].
  EXPECT_EQ(pp.Evaluate(-1.0), pp.Evaluate(0.0));
  EXPECT_EQ(pp.Evaluate(t + 1.0, 1), pp.Evaluate(t, 1));
}

TEST(MinSnap, CostFromHessianMatchesQuadrature) {
  // The library's exact Hessian cost, this file's own Hessian, and 8-point Gauss–Legendre
  // quadrature of the evaluated snap (exact for snap², degree 10) agree to round-off.
  for (int segments : {1, 2, 10}) {
    const Problem p = RandomProblem(segments, 11u + static_cast<unsigned>(segments));
    const PiecewisePolynomial pp = PlanMinimumSnap(p.knots, p.durations);
    const double hessian_cost = pp.IntegratedSquaredDerivative(4);
    EXPECT_NEAR(hessian_cost, QuadratureSnapCost(pp), kSolveTol * hessian_cost) << segments;
    EXPECT_NEAR(hessian_cost, Stack(pp).dot(TestHessian(p.durations, 9) * Stack(pp)),
                kSolveTol * hessian_cost);
  }
}

// ===================================== constraints and optimality ===============================

class MinSnapSegments : public ::testing::TestWithParam<int> {};

TEST_P(MinSnapSegments, HitsKnotsContinuousThroughSnapAndAtRest) {
  const int segments = GetParam();
  const Problem p = RandomProblem(segments, 100u + static_cast<unsigned>(segments));
  const PiecewisePolynomial pp = PlanMinimumSnap(p.knots, p.durations);
  ASSERT_EQ(pp.NumSegments(), segments);
  const std::vector<double> b = Breaks(p.durations);
  for (int i = 0; i <= segments; ++i) EXPECT_NEAR(pp.Evaluate(b[i]), p.knots[i], kSolveTol) << i;
  // Interior knots: the two neighbouring polynomials agree in derivatives 0–4. Scale per order:
  // |d^k p| ~ 4 m / T^k with T ≥ 0.5 s, so compare relative to that size.
  for (int i = 1; i < segments; ++i) {
    for (int k = 0; k <= 4; ++k) {
      const double left = pp.EvaluateSegment(i - 1, 1.0, k);
      const double right = pp.EvaluateSegment(i, 0.0, k);
      EXPECT_NEAR(left, right, kSolveTol * std::pow(2.0, k) * 4.0) << "knot " << i << " d" << k;
    }
  }
  // Ends at rest: v = a = j = 0.
  for (int k = 1; k <= 3; ++k) {
    EXPECT_NEAR(pp.EvaluateSegment(0, 0.0, k), 0.0, kSolveTol * std::pow(2.0, k) * 4.0);
    EXPECT_NEAR(pp.EvaluateSegment(segments - 1, 1.0, k), 0.0, kSolveTol * std::pow(2.0, k) * 4.0);
  }
  // The optimum is C⁶ and piecewise septic (Euler–Lagrange), so derivatives 5, 6 are continuous
  // too and c8, c9 vanish — a property the solver is never told.
  for (int i = 1; i < segments; ++i) {
    for (int k = 5; k <= 6; ++k) {
      EXPECT_NEAR(pp.EvaluateSegment(i - 1, 1.0, k), pp.EvaluateSegment(i, 0.0, k),
                  1e-7 * std::pow(2.0, k) * 4.0)
          << "knot " << i << " d" << k;
    }
  }
  for (int i = 0; i < segments; ++i) {
    EXPECT_NEAR(pp.Coefficients(i)(8), 0.0, 1e-7 * pp.Coefficients(i).norm());
    EXPECT_NEAR(pp.Coefficients(i)(9), 0.0, 1e-7 * pp.Coefficients(i).norm());
  }
}

TEST_P(MinSnapSegments, EqualsIndependentKktSolution) {
  // GIVEN the same problem written as the equality-constrained QP min xᵀHx s.t. Ax = b on the
  // stacked τ-coefficients, solved by the null-space method x = x_p + Z y*,
  // y* = −(ZᵀHZ)⁻¹ZᵀH x_p, in long double (64-bit mantissa) as the oracle: in double this
  // formulation itself loses ~8 digits (the coefficient-space Hessian is Hilbert-like).
  // THEN the planner (Richter closed form in endpoint-derivative space, double) agrees.
  using MatrixXld = Eigen::Matrix<long double, -1, -1>;
  using VectorXld = Eigen::Matrix<long double, -1, 1>;
  const int segments = GetParam();
  const Problem p = RandomProblem(segments, 200u + static_cast<unsigned>(segments));
  MatrixXld a;
  VectorXld b;
  TestConstraints<long double>(p.knots, p.durations, 9, &a, &b);
  const MatrixXld h = TestHessian<long double>(p.durations, 9);
  const MatrixXld z = NullSpace<long double>(a);
  ASSERT_EQ(z.cols(), 4 * segments - 2);  // 10N unknowns − (2N + 4(N−1) + 6) constraints
  const VectorXld xp = a.completeOrthogonalDecomposition().solve(b);
  const VectorXld y = (z.transpose() * h * z).ldlt().solve(-z.transpose() * h * xp);
  const Eigen::VectorXd x_kkt = (xp + z * y).cast<double>();

  // ε_double times the condition of the planner's free-derivative system (≲ 1e4 here), with
  // margin: observed 1e-14 (1 segment) to 4e-12 (10 segments).
  constexpr double kKktTol = 1e-10;
  const PiecewisePolynomial pp = PlanMinimumSnap(p.knots, p.durations);
  const Eigen::VectorXd x = Stack(pp);
  EXPECT_LT((x - x_kkt).norm(), kKktTol * x_kkt.norm()) << "segments " << segments;
  const double cost_kkt = x_kkt.dot(TestHessian(p.durations, 9) * x_kkt);
  EXPECT_NEAR(pp.IntegratedSquaredDerivative(4), cost_kkt, kKktTol * cost_kkt);
}

TEST_P(MinSnapSegments, NullSpacePerturbationsNeverLowerTheCost) {
  // GIVEN the planner's x and random feasible perturbations δ = Z ξ (A δ = 0) of sizes from
  // 1e-4 to 1 relative to ‖x‖. THEN J(x + δ) ≥ J(x), and the projected gradient ZᵀHx
  // (first-order optimality on the feasible set) vanishes to round-off.
  const int segments = GetParam();
  const Problem p = RandomProblem(segments, 300u + static_cast<unsigned>(segments));
  Eigen::MatrixXd a;
  Eigen::VectorXd b;
  TestConstraints(p.knots, p.durations, 9, &a, &b);
  const Eigen::MatrixXd h = TestHessian(p.durations, 9);
  const Eigen::MatrixXd z = NullSpace(a);
  const Eigen::VectorXd x = Stack(PlanMinimumSnap(p.knots, p.durations));
  const double cost = x.dot(h * x);
  ASSERT_GT(cost, 0.0);

  // Round-off of ZᵀHx relative to ‖Hx‖ (Hx itself is the constraint force, not small).
  constexpr double kGradientTol = 1e-9;
  EXPECT_LT((z.transpose() * h * x).norm(), kGradientTol * (h * x).norm());

  // J is evaluated directly (not as 2xᵀHδ + δᵀHδ), so allow round-off of one evaluation.
  constexpr double kCostRoundOff = 1e-12;
  std::mt19937 rng(400u + static_cast<unsigned>(segments));
  std::normal_distribution<double> normal;
  int trials = 0;
  for (double scale : {1e-4, 1e-3, 1e-2, 1e-1, 1.0}) {
    for (int trial = 0; trial < 40; ++trial, ++trials) {
      Eigen::VectorXd xi(z.cols());
      for (int i = 0; i < xi.size(); ++i) xi(i) = normal(rng);
      const Eigen::VectorXd delta = z * xi * (scale * x.norm() / xi.norm());
      ASSERT_LT((a * delta).norm(), 1e-9 * delta.norm());  // stays feasible
      const Eigen::VectorXd xd = x + delta;
      EXPECT_GE(xd.dot(h * xd), cost * (1.0 - kCostRoundOff)) << "scale " << scale;
    }
  }
  EXPECT_EQ(trials, 200);

  // Negative control, so the checks above have teeth: a feasible but non-optimal x' = x + Z ξ
  // has a projected gradient far above kGradientTol, and a small step along −Z ZᵀH x' lowers J.
  Eigen::VectorXd xi = Eigen::VectorXd::Ones(z.cols());
  const Eigen::VectorXd x_bad = x + z * xi * (0.1 * x.norm() / xi.norm());
  const Eigen::VectorXd g_bad = z * (z.transpose() * h * x_bad);
  EXPECT_GT(g_bad.norm(), 1e3 * kGradientTol * (h * x_bad).norm());
  const Eigen::VectorXd x_step = x_bad - 1e-3 * x_bad.norm() / g_bad.norm() * g_bad;
  EXPECT_LT(x_step.dot(h * x_step), x_bad.dot(h * x_bad));
}

INSTANTIATE_TEST_SUITE_P(Segments, MinSnapSegments, ::testing::Values(1, 2, 10));

TEST(MinSnap, GivenEndDerivativesAreHonoured) {
  EndDerivatives start, end;
  start.velocity = 0.5;
  start.acceleration = -0.2;
  start.jerk = 0.1;
  end.velocity = -1.0;
  end.acceleration = 0.3;
  end.jerk = -0.4;
  end.snap = 2.0;
  const PiecewisePolynomial pp = PlanMinimumSnap({0.0, 1.0, 0.5}, {1.0, 2.0}, start, end);
  EXPECT_NEAR(pp.EvaluateSegment(0, 0.0, 1), 0.5, kSolveTol);
  EXPECT_NEAR(pp.EvaluateSegment(0, 0.0, 2), -0.2, kSolveTol);
  EXPECT_NEAR(pp.EvaluateSegment(0, 0.0, 3), 0.1, kSolveTol);
  EXPECT_NEAR(pp.EvaluateSegment(1, 1.0, 1), -1.0, kSolveTol);
  EXPECT_NEAR(pp.EvaluateSegment(1, 1.0, 2), 0.3, kSolveTol);
  EXPECT_NEAR(pp.EvaluateSegment(1, 1.0, 3), -0.4, kSolveTol);
  EXPECT_NEAR(pp.EvaluateSegment(1, 1.0, 4), 2.0, kSolveTol);
}

TEST(MinSnap, TimeScalingCovarianceAndWideDurations) {
  // Scaling every duration by α gives p_α(t) = p(t/α): the solver's time normalisation must make
  // the solution independent of the time unit, from 10 ms to 1000 s segments.
  const std::vector<double> knots{0.0, 1.0, -0.5, 2.0, 2.5};
  const std::vector<double> base{1.0, 0.3, 2.0, 0.7};
  const PiecewisePolynomial ref = PlanMinimumSnap(knots, base);
  for (double alpha : {1e-2, 1e3}) {
    std::vector<double> scaled;
    for (double d : base) scaled.push_back(alpha * d);
    const PiecewisePolynomial pp = PlanMinimumSnap(knots, scaled);
    for (int i = 0; i < pp.NumSegments(); ++i) {
      // τ-coefficients are dimensionless in time: identical.
      EXPECT_LT((pp.Coefficients(i) - ref.Coefficients(i)).norm(),
                kSolveTol * ref.Coefficients(i).norm())
          << "alpha " << alpha << " segment " << i;
    }
  }
  // Durations spanning three decades in one plan (0.02 s next to 20 s): still continuous through
  // snap. The short segments force derivatives of 10²–10⁶ in the long ones, whose τ-coefficients
  // then cancel heavily, so the round-off scale is ε Σⱼ |c_j| j!/(j−k)! / T^k (the evaluation's
  // own error bound), not |p⁽ᵏ⁾|; the free-derivative system's condition grows with the 1000:1
  // duration ratio, so allow 1e-9 of that scale (observed ≤ 4e-11; 6e-8 m in position).
  const std::vector<double> wide{0.02, 5.0, 0.1, 20.0};
  const PiecewisePolynomial pp = PlanMinimumSnap(knots, wide);
  const auto eval_scale = [&](int seg, int k) {
    double sum = 0.0;
    for (int j = k; j <= pp.Degree(); ++j) {
      sum += std::abs(pp.Coefficients(seg)(j)) * FallingFactorial(j, k);
    }
    return sum / std::pow(wide[seg], k);
  };
  constexpr double kWideTol = 1e-9;
  for (int i = 1; i < pp.NumSegments(); ++i) {
    for (int k = 0; k <= 4; ++k) {
      const double scale = std::max(eval_scale(i - 1, k), eval_scale(i, k));
      EXPECT_NEAR(pp.EvaluateSegment(i - 1, 1.0, k), pp.EvaluateSegment(i, 0.0, k),
                  kWideTol * scale)
          << "knot " << i << " d" << k;
    }
  }
}

// ============================================ allocation ========================================

TEST(MinSnap, AllocationRuleGivesTheDocumentedTimes) {
  // Triangle branch (L < v²/a): 2√(L/a); trapezoid branch: L/v + v/a; both 2v/a at L = v²/a.
  EXPECT_NEAR(RestToRestTime(0.25, 1.0, 1.0), 1.0, kEvalTol);
  EXPECT_NEAR(RestToRestTime(3.0, 1.0, 1.0), 4.0, kEvalTol);
  EXPECT_NEAR(RestToRestTime(2.0, 0.5, 2.0), 4.25, kEvalTol);
  EXPECT_NEAR(RestToRestTime(1.0 - 1e-12, 1.0, 1.0), 2.0, 1e-9);
  EXPECT_NEAR(RestToRestTime(1.0, 1.0, 1.0), 2.0, kEvalTol);

  WaypointParams params;
  params.waypoints_I = {{0, 0, -1}, {3, 0, -1}, {3, 0.25, -1}, {3, 0.25, -1.001}};
  params.max_speed = 1.0;
  params.max_acceleration = 1.0;
  params.time_factor = 1.75;
  params.min_segment_time = 0.2;
  const std::vector<double> times = AllocateArrivalTimes(params);
  ASSERT_EQ(times.size(), 4u);
  EXPECT_EQ(times[0], 0.0);
  EXPECT_NEAR(times[1] - times[0], 1.75 * 4.0, kEvalTol);  // trapezoid
  EXPECT_NEAR(times[2] - times[1], 1.75 * 1.0, kEvalTol);  // triangle
  EXPECT_NEAR(times[3] - times[2], 0.2, kEvalTol);         // floor: 1.75·0.063 s
  const WaypointReference ref(params);
  EXPECT_EQ(ref.ArrivalTimes(), times);
  EXPECT_EQ(ref.Waypoints(), params.waypoints_I);
}

TEST(MinSnap, FixedFactor35Over16BoundsALoneHop) {
  // A lone rest-to-rest hop peaks at 35/16 · L/T (τ = ½). With f = 35/16 and T = f (L/v + v/a)
  // that is v · L/(L + v²/a): 1000/1001 v_max for L = 1000 m, exactly.
  WaypointParams params;
  params.waypoints_I = {{0, 0, -1}, {1000, 0, -1}};
  params.time_factor = 35.0 / 16.0;
  const WaypointReference ref(params);
  EXPECT_NEAR(ref.Evaluate(0.5 * ref.Duration()).v_I.x(), 1000.0 / 1001.0, kSolveTol);
}

// Peak ‖v‖ and ‖a‖ of a reference sampled every 1 ms (finer than the planner's own 200 samples per
// segment, so it also sees the fit's sampling error).
std::pair<double, double> SampledPeaks(const WaypointReference& ref) {
  double peak_v = 0.0, peak_a = 0.0;
  const int n = static_cast<int>(ref.Duration() / 1e-3);
  for (int k = 0; k <= n; ++k) {
    const FlatOutput f = ref.Evaluate(ref.Duration() * k / n);
    peak_v = std::max(peak_v, f.v_I.norm());
    peak_a = std::max(peak_a, f.a_I.norm());
  }
  return {peak_v, peak_a};
}

TEST(MinSnap, FitToLimitsMeetsTheBindingLimit) {
  // The fit's peaks come from 200 samples per segment: low by ≲ (π/200)²/8 ≈ 3e-5 relative
  // (observed 4e-5 in acceleration), so the true binding peak is within kFitTol above its limit.
  constexpr double kFitTol = 2e-4;
  // A lone 3 m hop: speed binds (at f = 1, T = 4 s: speed 35/16 · 3/4 = 1.64 v_max, acceleration
  // 7.51 · 3/16 = 1.41 a_max, so α = max(1.64, √1.41)); the speed peak is at τ = ½, one of the
  // samples, so T = 35 L / (16 v_max) to round-off.
  WaypointParams hop;
  hop.waypoints_I = {{0, 0, -1}, {3, 0, -1}};
  const WaypointReference long_hop(hop);
  EXPECT_NEAR(long_hop.Duration(), 35.0 * 3.0 / 16.0, kSolveTol);
  EXPECT_NEAR(SampledPeaks(long_hop).first, 1.0, kSolveTol);
  // A lone 0.1 m hop: acceleration binds.
  hop.waypoints_I = {{0, 0, -1}, {0.1, 0, -1}};
  const auto [hop_v, hop_a] = SampledPeaks(WaypointReference(hop));
  EXPECT_LT(hop_v, 1.0);
  EXPECT_GE(hop_a, 1.0 - 1e-9);
  EXPECT_LE(hop_a, 1.0 + kFitTol);

  // Random 5- and 8-waypoint paths in a 2 m box, altitudes 0.6–1.6 m, v_max 1.2, a_max 0.8:
  // the binding ratio max(v/v_max, a/a_max) is 1, and the segment times keep the trapezoid shape.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int n : {5, 8}) {
    for (int trial = 0; trial < 5; ++trial) {
      WaypointParams p;
      p.max_speed = 1.2;
      p.max_acceleration = 0.8;
      for (int i = 0; i < n; ++i) {
        p.waypoints_I.push_back(Vector3d(2 * u(rng), 2 * u(rng), -0.6 - u(rng)));
      }
      const WaypointReference ref(p);
      const auto [peak_v, peak_a] = SampledPeaks(ref);
      const double binding = std::max(peak_v / p.max_speed, peak_a / p.max_acceleration);
      EXPECT_LE(binding, 1.0 + kFitTol) << n << " " << trial;
      const std::vector<double>& t = ref.ArrivalTimes();
      bool floor_binds = false;
      for (size_t i = 0; i + 1 < t.size(); ++i)
        floor_binds |= t[i + 1] - t[i] <= p.min_segment_time;
      if (floor_binds) continue;
      // The 1 ms grid misses the planner's sample points by ≤ 0.5 ms: low by ≲ 1e-6 relative.
      EXPECT_GE(binding, 1.0 - 1e-6) << n << " " << trial;
      const auto trap = [&](size_t i) {
        return RestToRestTime((p.waypoints_I[i + 1] - p.waypoints_I[i]).norm(), p.max_speed,
                              p.max_acceleration);
      };
      const double alpha = t[1] / trap(0);
      for (size_t i = 1; i + 1 < t.size(); ++i) {
        EXPECT_NEAR((t[i + 1] - t[i]) / trap(i), alpha, kSolveTol * alpha) << i;
      }
    }
  }
}

// ============================================== errors ==========================================

// Expects std::invalid_argument whose message contains `needle`.
template <typename F>
void ExpectInvalid(F&& f, const std::string& needle) {
  try {
    f();
    ADD_FAILURE() << "no exception; expected one mentioning '" << needle << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos)
        << "message '" << e.what() << "' lacks '" << needle << "'";
  }
}

WaypointParams FourWaypoints() {
  WaypointParams p;
  p.waypoints_I = {{0, 0, -1}, {1, 0, -1}, {1, 1, -1.2}, {0, 1, -1}};
  return p;
}

TEST(MinSnap, ErrorsNameTheOffendingIndex) {
  const auto build = [](const WaypointParams& p) { return [p] { WaypointReference r(p); }; };
  WaypointParams p = FourWaypoints();
  p.waypoints_I.resize(1);
  ExpectInvalid(build(p), "at least 2 waypoints, got 1");

  p = FourWaypoints();
  p.times = {0.0, 1.0, 2.0};
  ExpectInvalid(build(p), "times has 3 entries for 4 waypoints");

  p = FourWaypoints();
  p.times = {0.0, 1.0, 2.0, 2.0};
  ExpectInvalid(build(p), "times[3] = 2 s is not after times[2]");

  p = FourWaypoints();
  p.times = {0.0, 1.5, 1.0, 3.0};
  ExpectInvalid(build(p), "times[2]");

  p = FourWaypoints();
  p.times = {0.5, 1.0, 2.0, 3.0};
  ExpectInvalid(build(p), "times[0] = 0.5 s, must be 0");

  p = FourWaypoints();
  p.waypoints_I[3] = p.waypoints_I[2];
  ExpectInvalid(build(p), "waypoints_I[2] and [3] coincide");

  p = FourWaypoints();
  p.yaw = {0.0, 1.0};
  ExpectInvalid(build(p), "yaw has 2 entries for 4 waypoints");

  p = FourWaypoints();
  p.waypoints_I[1].y() = std::nan("");
  ExpectInvalid(build(p), "waypoints_I[1]");

  p = FourWaypoints();
  p.yaw = {0.0, 1.0, INFINITY, 0.0};
  ExpectInvalid(build(p), "yaw[2] is not finite");

  p = FourWaypoints();
  p.times = {0.0, 1.0, std::nan(""), 3.0};
  ExpectInvalid(build(p), "times[2] is not finite");

  p = FourWaypoints();
  p.max_speed = 0.0;
  ExpectInvalid(build(p), "max_speed");

  p = FourWaypoints();
  p.max_acceleration = INFINITY;
  ExpectInvalid(build(p), "max_acceleration");

  // The 1-D planner's own checks.
  ExpectInvalid([] { PlanMinimumSnap({1.0}, {}); }, "at least 1 segment");
  ExpectInvalid([] { PlanMinimumSnap({1.0, 2.0, 3.0}, {1.0}); }, "durations.size() + 1 = 2");
  ExpectInvalid([] { PlanMinimumSnap({1.0, 2.0, 3.0}, {1.0, -1.0}); }, "duration 1");
  ExpectInvalid([] { PlanMinimumSnap({1.0, std::nan("")}, {1.0}); }, "knot 1");
}

// ======================================== the reference =========================================

TEST(MinSnap, ReferenceHoldsEndpointsAndMatchesAxisSplines) {
  WaypointParams p = FourWaypoints();
  p.times = {0.0, 1.5, 3.0, 4.0};
  const WaypointReference ref(p);
  EXPECT_EQ(ref.Name(), "waypoints");
  EXPECT_DOUBLE_EQ(ref.Duration(), 4.0);
  // Waypoints are hit at their arrival times.
  for (size_t i = 0; i < p.times.size(); ++i) {
    EXPECT_LT((ref.Evaluate(p.times[i]).p_I - p.waypoints_I[i]).norm(), kSolveTol) << i;
  }
  // Before 0 and after the end: the boundary waypoint, at rest.
  for (double t : {-1.0, 4.0 + 1e-9, 100.0}) {
    const FlatOutput f = ref.Evaluate(t);
    EXPECT_EQ(f.p_I, t < 0 ? p.waypoints_I.front() : p.waypoints_I.back()) << t;
    EXPECT_EQ(f.v_I.norm() + f.a_I.norm() + f.j_I.norm() + f.s_I.norm(), 0.0);
    EXPECT_EQ(f.yaw_rate, 0.0);
  }
  // Continuous into the hold: v = a = j = 0 at the last arrival time.
  const FlatOutput at_end = ref.Evaluate(4.0);
  EXPECT_LT(at_end.v_I.norm() + at_end.a_I.norm() + at_end.j_I.norm(), kSolveTol * 10);
  // Analytic derivatives agree with central differences of the level below (h = 1e-4 s:
  // truncation h²/6 · |next derivative| ≲ 1e-7 for these O(10–100) derivatives; round-off
  // ε|f|/h ≈ 1e-11), and the per-axis splines are the ones evaluated.
  constexpr double kH = 1e-4, kFdTol = 2e-6;
  for (double t : {0.3, 1.2, 2.2, 3.7}) {
    const FlatOutput f = ref.Evaluate(t), fp = ref.Evaluate(t + kH), fm = ref.Evaluate(t - kH);
    EXPECT_LT(((fp.p_I - fm.p_I) / (2 * kH) - f.v_I).norm(), kFdTol) << t;
    EXPECT_LT(((fp.v_I - fm.v_I) / (2 * kH) - f.a_I).norm(), kFdTol) << t;
    EXPECT_LT(((fp.a_I - fm.a_I) / (2 * kH) - f.j_I).norm(), kFdTol * 10) << t;
    EXPECT_LT(((fp.j_I - fm.j_I) / (2 * kH) - f.s_I).norm(), kFdTol * 100) << t;
    EXPECT_NEAR(f.p_I.y(), ref.Axis(1).Evaluate(t), kEvalTol);
    EXPECT_NEAR(f.s_I.z(), ref.Axis(2).Evaluate(t, 4), kEvalTol);
  }
}

TEST(MinSnap, YawIsSmoothUnwrappedAndHitsWaypointYaws) {
  WaypointParams p = FourWaypoints();
  // 3.0 → −3.0 is a +0.283 rad turn the short way (through ±π), not −6 rad.
  p.yaw = {0.0, 3.0, -3.0, 1.0};
  p.times = {0.0, 2.0, 3.0, 5.0};
  const WaypointReference ref(p);
  const std::vector<double>& uy = ref.UnwrappedYaws();
  ASSERT_EQ(uy.size(), 4u);
  EXPECT_NEAR(uy[2], 2 * M_PI - 3.0, kEvalTol);
  EXPECT_NEAR(uy[3], 1.0, kEvalTol);  // then 1 − (2π − 3) = −2.28 rad: shorter than +4.0 rad
  for (size_t i = 0; i < uy.size(); ++i) {
    EXPECT_NEAR(ref.Evaluate(p.times[i]).yaw, uy[i], kSolveTol) << i;
    EXPECT_NEAR(std::remainder(ref.Evaluate(p.times[i]).yaw - p.yaw[i], 2 * M_PI), 0.0, kSolveTol);
  }
  // ψ, ψ̇, ψ̈ (and ψ⃛) continuous at the knots; ψ̇ = ψ̈ = 0 at both ends.
  const PiecewisePolynomial& yaw = ref.YawSpline();
  EXPECT_EQ(yaw.Degree(), 7);
  for (int i = 1; i < yaw.NumSegments(); ++i) {
    for (int k = 0; k <= 3; ++k) {
      EXPECT_NEAR(yaw.EvaluateSegment(i - 1, 1.0, k), yaw.EvaluateSegment(i, 0.0, k),
                  kSolveTol * 100)
          << "knot " << i << " d" << k;
    }
  }
  const FlatOutput f0 = ref.Evaluate(0.0), f1 = ref.Evaluate(5.0);
  EXPECT_NEAR(f0.yaw_rate, 0.0, kSolveTol);
  EXPECT_NEAR(f0.yaw_accel, 0.0, kSolveTol);
  EXPECT_NEAR(f1.yaw_rate, 0.0, kSolveTol);
  EXPECT_NEAR(f1.yaw_accel, 0.0, kSolveTol);
  // The rates are the spline's derivatives.
  EXPECT_NEAR(ref.Evaluate(2.5).yaw_rate, yaw.Evaluate(2.5, 1), kEvalTol);

  // No yaw given: 0 throughout.
  const WaypointReference no_yaw(FourWaypoints());
  for (double t = -1.0; t < no_yaw.Duration() + 1.0; t += 0.25) {
    const FlatOutput f = no_yaw.Evaluate(t);
    EXPECT_EQ(f.yaw, 0.0);
    EXPECT_EQ(f.yaw_rate, 0.0);
    EXPECT_EQ(f.yaw_accel, 0.0);
  }
}

TEST(MinSnap, PinnedEndSnapMakesSnapContinuousWithTheHold) {
  WaypointParams p = FourWaypoints();
  p.free_end_snap = false;
  const WaypointReference pinned(p);
  EXPECT_LT(pinned.Evaluate(0.0).s_I.norm(), kSolveTol);
  EXPECT_LT(pinned.Evaluate(pinned.Duration()).s_I.norm(), kSolveTol);
  const WaypointReference free_snap(FourWaypoints());
  EXPECT_GT(free_snap.Evaluate(0.0).s_I.norm(), 0.1);  // the default optimum starts with snap
}

// ========================================== feasibility =========================================

constexpr double kMass = 0.063;        // kg, docs/design.md §2
constexpr double kGravity = 9.81;      // m/s²
constexpr double kMaxThrust = 1.3066;  // N, four rotors at full command
constexpr double kHoverThrust = kMass * kGravity;

TEST(MinSnap, ThrustCheckReportsWhereAndByHowMuch) {
  // A hover needs exactly m g: below a minimum above it, and above a maximum below it.
  const HoverReference hover(Vector3d(1.0, 2.0, -1.0), 0.0);
  const ThrustCheck ok = CheckThrustLimits(hover, 1.0, kMass, kGravity, 0.0, kMaxThrust, 0.01);
  EXPECT_TRUE(ok.ok) << ok.message;
  EXPECT_NEAR(ok.max_required_thrust, kHoverThrust, kEvalTol);
  const ThrustCheck over = CheckThrustLimits(hover, 1.0, kMass, kGravity, 0.0, 0.5, 0.01);
  EXPECT_FALSE(over.ok);
  EXPECT_NEAR(over.excess, kHoverThrust - 0.5, kEvalTol);
  EXPECT_NEAR(over.excess_percent, 100.0 * (kHoverThrust - 0.5) / 0.5, 1e-9);
  EXPECT_EQ(over.p_I, Vector3d(1.0, 2.0, -1.0));
  EXPECT_NE(over.message.find("exceeds the maximum 0.5 N"), std::string::npos) << over.message;
  const ThrustCheck under = CheckThrustLimits(hover, 1.0, kMass, kGravity, 0.7, kMaxThrust, 0.01);
  EXPECT_FALSE(under.ok);
  EXPECT_NE(under.message.find("below the minimum 0.7 N"), std::string::npos) << under.message;

  // An aggressive 2 m climb in 1 s: the worst sample is where ‖g e3 − a‖ peaks (climbing in NED
  // is a < 0 in z), reported with the reference position there.
  WaypointParams p;
  p.waypoints_I = {{0, 0, -0.5}, {0, 0, -2.5}};
  p.times = {0.0, 1.0};
  const WaypointReference climb(p);
  const ThrustCheck c =
      CheckThrustLimits(climb, climb.Duration(), kMass, kGravity, 0.0, kMaxThrust, 1e-3);
  ASSERT_FALSE(c.ok);
  EXPECT_NEAR(c.limit, kMaxThrust, 0.0);
  EXPECT_GT(c.t, 0.0);
  EXPECT_LT(c.t, 0.5);  // the up-thrust peak is in the accelerating half
  EXPECT_LT((c.p_I - climb.Evaluate(c.t).p_I).norm(), kEvalTol);
  EXPECT_NEAR(c.required_thrust,
              kMass * (Vector3d(0, 0, kGravity) - climb.Evaluate(c.t).a_I).norm(), kEvalTol);
  EXPECT_NEAR(c.excess, c.required_thrust - kMaxThrust, kEvalTol);
  std::cout << "[ climb ] " << c.message << "\n";

  ExpectInvalid([&] { CheckThrustLimits(hover, 1.0, kMass, kGravity, 0.0, kMaxThrust, 0.0); },
                "dt");
}

// The mission documented in min_snap.h.
WaypointParams IndoorMission() {
  WaypointParams p;
  p.waypoints_I = {{0.0, 0.0, -1.0},  {1.0, 0.0, -1.2},   {1.6, 0.8, -1.5}, {0.8, 1.5, -1.4},
                   {0.0, 1.2, -0.75}, {-0.3, 0.4, -0.85}, {0.0, 0.0, -1.0}};
  const double deg = M_PI / 180.0;
  p.yaw = {0.0, 0.0, 90 * deg, 180 * deg, -135 * deg, -45 * deg, 0.0};
  return p;
}

TEST(MinSnap, ThrustSamplesTakenOnceGiveTheDirectCheckForEveryMassAndLimit) {
  // One sampling of ‖g e3 − a‖ serves every mass: the check from the samples equals the direct
  // check to the bit (F = m · the same norm), in the verdict, the worst sample and the message.
  WaypointParams p;
  p.waypoints_I = {{0, 0, -0.5}, {0, 0, -2.5}, {1, 0, -2.0}};
  p.times = {0.0, 1.0, 2.5};
  const WaypointReference ref(p);
  const double duration = ref.Duration(), dt = 1e-3;
  const ThrustSamples samples = SampleSpecificThrust(ref, duration, kGravity, dt);
  ASSERT_EQ(samples.t.size(), static_cast<std::size_t>(std::floor(duration / dt)) + 2);
  EXPECT_EQ(samples.t.back(), duration);
  for (const double mass : {0.04, kMass, 0.09, 0.2}) {
    for (const auto& [lo, hi] : {std::pair{0.0, kMaxThrust}, std::pair{0.55, kMaxThrust}, std::pair{0.0, 0.7}}) {
      const ThrustCheck direct = CheckThrustLimits(ref, duration, mass, kGravity, lo, hi, dt);
      const ThrustCheck cached = CheckThrustLimits(samples, ref, mass, lo, hi);
      EXPECT_EQ(cached.ok, direct.ok) << mass;
      EXPECT_EQ(cached.max_required_thrust, direct.max_required_thrust);
      EXPECT_EQ(cached.min_required_thrust, direct.min_required_thrust);
      EXPECT_EQ(cached.t, direct.t);
      EXPECT_EQ(cached.p_I, direct.p_I);
      EXPECT_EQ(cached.required_thrust, direct.required_thrust);
      EXPECT_EQ(cached.excess, direct.excess);
      EXPECT_EQ(cached.message, direct.message);
    }
  }
  // The check within the limits takes the extremes as m times the sampled extremes: against
  // every product m·s_k formed here, the verdict and the extremes are the same bits, at masses
  // one ulp either side of where the largest (least) product meets a limit, where a rounding
  // that is not monotonic would show.
  const auto [s_lo, s_hi] = std::minmax_element(samples.specific_thrust.begin(), samples.specific_thrust.end());
  EXPECT_EQ(samples.min_specific_thrust, *s_lo);
  EXPECT_EQ(samples.max_specific_thrust, *s_hi);
  // Each limit on its own: the upper one with no lower limit, the lower one under a far upper.
  // The polynomial's own extremes (between the samples) are held to the limits too, so the edge is
  // where the larger of the two extremes meets it.
  ASSERT_TRUE(samples.pieces.has_value());
  const double top = std::max(*s_hi, samples.pieces->max), bottom = std::min(*s_lo, samples.pieces->min);
  for (const auto& [min_limit, max_limit, edge] : {std::tuple{0.0, kMaxThrust, kMaxThrust / top},
                                                   std::tuple{0.55, 1e3, 0.55 / bottom}}) {
    int n_within = 0, n_masses = 0;
    double mass = edge;
    for (int k = 0; k < 3; ++k) mass = std::nextafter(mass, 0.0);
    for (; n_masses < 7; ++n_masses, mass = std::nextafter(mass, 1.0)) {
      double hi = -1.0, lo = std::numeric_limits<double>::infinity();
      bool within = true;
      for (const double s_k : samples.specific_thrust) {
        const double thrust = mass * s_k;
        hi = std::max(hi, thrust);
        lo = std::min(lo, thrust);
        within = within && thrust <= max_limit && thrust >= min_limit;
      }
      within = within && mass * samples.pieces->max <= max_limit && mass * samples.pieces->min >= min_limit;
      const ThrustCheck c = CheckThrustLimits(samples, ref, mass, min_limit, max_limit);
      EXPECT_EQ(c.ok, within) << mass;
      EXPECT_EQ(c.max_required_thrust, hi) << mass;
      EXPECT_EQ(c.min_required_thrust, lo) << mass;
      n_within += within ? 1 : 0;
    }
    EXPECT_GT(n_within, 0) << edge;  // both sides of the edge were checked
    EXPECT_LT(n_within, n_masses) << edge;
  }
  // A NaN sample (none occurs from a valid reference) leaves the extremes unset: every sample
  // is gone through, which skips the NaN as the check always did.
  ThrustSamples with_nan = samples;
  with_nan.specific_thrust[3] = std::nan("");
  with_nan.min_specific_thrust = with_nan.max_specific_thrust = std::nan("");
  double hi_without = -1.0;
  for (std::size_t k = 0; k < samples.specific_thrust.size(); ++k)
    if (k != 3) hi_without = std::max(hi_without, kMass * samples.specific_thrust[k]);
  const ThrustCheck nan_check = CheckThrustLimits(with_nan, ref, kMass, 0.0, kMaxThrust);
  EXPECT_TRUE(nan_check.ok);
  EXPECT_EQ(nan_check.max_required_thrust, hi_without);
  // And the direct check agrees with F = m ‖g e3 − a‖ computed here at its worst sample.
  const ThrustCheck heavy = CheckThrustLimits(samples, ref, 0.2, 0.0, kMaxThrust);
  ASSERT_FALSE(heavy.ok);
  // (its worst instant is the polynomial's peak, found in Bernstein form: the same norm to round-off)
  EXPECT_NEAR(heavy.required_thrust, 0.2 * (Vector3d(0, 0, kGravity) - ref.Evaluate(heavy.t).a_I).norm(),
              1e-12 * heavy.required_thrust);
  EXPECT_THROW(SampleSpecificThrust(ref, duration, kGravity, 0.0), std::invalid_argument);
  EXPECT_THROW(CheckThrustLimits(samples, ref, -1.0, 0.0, kMaxThrust), std::invalid_argument);
}

TEST(MinSnap, ExampleIndoorMissionIsFeasible) {
  const WaypointReference ref(IndoorMission());
  const std::vector<double> documented{0.0, 2.092, 4.209, 6.350, 8.498, 10.419, 11.916};
  ASSERT_EQ(ref.ArrivalTimes().size(), documented.size());
  for (size_t i = 0; i < documented.size(); ++i) {
    EXPECT_NEAR(ref.ArrivalTimes()[i], documented[i], 5e-4) << i;  // documented to 1 ms
  }
  const double deg = M_PI / 180.0;
  const std::vector<double> unwrapped{0, 0, 90 * deg, 180 * deg, 225 * deg, 315 * deg, 360 * deg};
  for (size_t i = 0; i < unwrapped.size(); ++i) {
    EXPECT_NEAR(ref.UnwrappedYaws()[i], unwrapped[i], kEvalTol) << i;
  }
  double peak_v = 0, peak_a = 0, peak_f = 0, min_f = 1e9, peak_r = 0, peak_tilt = 0;
  double min_alt = 1e9, max_alt = 0;
  for (double t = 0.0; t <= ref.Duration(); t += 1e-3) {
    const FlatOutput f = ref.Evaluate(t);
    const Vector3d thrust_dir = Vector3d(0, 0, kGravity) - f.a_I;  // = (F/m) z_B
    peak_v = std::max(peak_v, f.v_I.norm());
    peak_a = std::max(peak_a, f.a_I.norm());
    peak_f = std::max(peak_f, thrust_dir.norm());
    min_f = std::min(min_f, thrust_dir.norm());
    peak_tilt = std::max(peak_tilt, std::acos(thrust_dir.z() / thrust_dir.norm()));
    peak_r = std::max(peak_r, std::abs(f.yaw_rate));
    min_alt = std::min(min_alt, -f.p_I.z());
    max_alt = std::max(max_alt, -f.p_I.z());
  }
  std::cout << "[ mission ] T = " << ref.Duration() << " s, peak |v| = " << peak_v
            << " m/s, peak |a| = " << peak_a << " m/s², |g e3 − a| in [" << min_f << ", " << peak_f
            << "] m/s², peak tilt = " << peak_tilt / deg << " deg, peak |yaw rate| = " << peak_r
            << " rad/s, altitude in [" << min_alt << ", " << max_alt << "] m\n";
  // Documented numbers, to their printed digits (sampling at 1 ms is finer than that).
  EXPECT_NEAR(peak_v, 1.000, 5e-4);  // the binding limit
  EXPECT_NEAR(peak_a, 0.957, 5e-4);
  EXPECT_NEAR(min_f, 9.59, 5e-3);
  EXPECT_NEAR(peak_f, 10.18, 5e-3);
  EXPECT_NEAR(peak_r, 1.03, 5e-3);
  EXPECT_GE(min_alt, 0.6);  // the flown path, overshoot included, stays in the 0.6–1.6 m band
  EXPECT_LE(max_alt, 1.6);
  const ThrustCheck c =
      CheckThrustLimits(ref, ref.Duration(), kMass, kGravity, 0.0, kMaxThrust, 1e-3);
  EXPECT_TRUE(c.ok) << c.message;
  EXPECT_LT(c.max_required_thrust, 0.5 * kMaxThrust);
  std::cout << "[ mission ] " << c.message << "\n";
}


// ===================================== size: the banded solve ===================================

TEST(MinSnap, BandedSolveIsTheDenseSolveAndTheKktOptimum) {
  // GIVEN random problems past the dense limit. THEN the banded LDLᵀ of the free derivatives and the
  // dense one give the same plan to round-off, both ends and every knot derivative, and it is the
  // optimum: the same cost as the independent null-space KKT solve (long double) of this file.
  for (int segments : {kDenseSolveSegments + 1, 48}) {
    const Problem p = RandomProblem(segments, 500u + static_cast<unsigned>(segments));
    const PiecewisePolynomial dense = PlanMinimumSnap(p.knots, p.durations, {}, {}, KnotSolve::kDense);
    const PiecewisePolynomial banded = PlanMinimumSnap(p.knots, p.durations, {}, {}, KnotSolve::kBanded);
    const PiecewisePolynomial automatic = PlanMinimumSnap(p.knots, p.durations);
    const Eigen::VectorXd x_dense = Stack(dense), x_banded = Stack(banded);
    EXPECT_LT((x_banded - x_dense).norm(), kSolveTol * x_dense.norm()) << segments;
    EXPECT_EQ(Stack(automatic), x_banded) << "kAuto is banded beyond kDenseSolveSegments";
    EXPECT_NEAR(banded.IntegratedSquaredDerivative(4), dense.IntegratedSquaredDerivative(4),
                kSolveTol * dense.IntegratedSquaredDerivative(4));
    const PiecewisePolynomial jerk_dense = PlanMinimumJerk(p.knots, p.durations, KnotSolve::kDense);
    const PiecewisePolynomial jerk_banded = PlanMinimumJerk(p.knots, p.durations, KnotSolve::kBanded);
    EXPECT_LT((Stack(jerk_banded) - Stack(jerk_dense)).norm(), kSolveTol * Stack(jerk_dense).norm());
  }
  // Below the limit kAuto is the dense solve, bit for bit: every plan of before is unchanged.
  const Problem small = RandomProblem(10, 77u);
  EXPECT_EQ(Stack(PlanMinimumSnap(small.knots, small.durations)),
            Stack(PlanMinimumSnap(small.knots, small.durations, {}, {}, KnotSolve::kDense)));
}

TEST(MinSnap, WaypointCountIsBoundedAndLargePlansSolve) {
  // GIVEN a long zig-zag mission of the largest allowed size: it plans (the dense solve needed
  // O(N²) memory and O(N³) time: 450 MB and 27 s at 1000 waypoints, bad_alloc at 5000) and stays
  // through its waypoints; one more waypoint is refused, naming the bound.
  WaypointParams p;
  for (std::size_t i = 0; i < kMaxWaypoints; ++i)
    p.waypoints_I.emplace_back(0.5 * static_cast<double>(i % 7), 0.3 * static_cast<double>(i % 5), -1.0 - 0.01 * static_cast<double>(i % 3));
  const WaypointReference big(p);
  ASSERT_EQ(big.ArrivalTimes().size(), kMaxWaypoints);
  for (std::size_t i : {std::size_t{0}, kMaxWaypoints / 2, kMaxWaypoints - 1})
    EXPECT_LT((big.Evaluate(big.ArrivalTimes()[i]).p_I - p.waypoints_I[i]).norm(), kSolveTol) << i;
  p.waypoints_I.emplace_back(9.0, 9.0, -1.0);
  ExpectInvalid([&] { WaypointReference r(p); }, "at most 10000 waypoints, got 10001");
}

// ===================================== feasibility between samples ==============================

TEST(MinSnap, SegmentsShorterThanASamplePeriodAreCheckedOnTheirPolynomial) {
  // GIVEN two 1 ms segments (times [0, 0.001, 0.002]) sampled at the 5 ms control period: the
  // samples at t = 0 and 0.005 s see only the holds (m g), the segments need ~10⁶ m/s².
  WaypointParams p;
  p.waypoints_I = {{0, 0, -1}, {0.1, 0, -1}, {0.2, 0, -1}};
  p.times = {0.0, 0.001, 0.002};
  const WaypointReference fast(p);
  const ThrustSamples samples = SampleSpecificThrust(fast, 1.0, kGravity, 0.005);
  EXPECT_NEAR(samples.max_specific_thrust, kGravity, 1e-9);  // what the samples alone see
  // THEN the check fails, at an instant inside the segments, with the thrust needed there.
  const ThrustCheck c = CheckThrustLimits(fast, 1.0, kMass, kGravity, 0.0, kMaxThrust, 0.005);
  ASSERT_FALSE(c.ok) << c.message;
  EXPECT_GT(c.t, 0.0);
  EXPECT_LT(c.t, 0.002);
  EXPECT_NEAR(c.required_thrust, kMass * (Vector3d(0, 0, kGravity) - fast.Evaluate(c.t).a_I).norm(),
              1e-9 * c.required_thrust);
  EXPECT_GT(c.required_thrust, 1e3 * kMaxThrust);
}

TEST(MinSnap, PolynomialExtremesBoundEverySampleAndAreAttained) {
  // GIVEN the documented mission. THEN the extremes from the polynomials bracket 10⁵ samples of
  // ‖g e3 − a‖ and are reached by them to the sampling's O(dt²) (1e-6 relative at dt = 0.1 ms).
  const WaypointReference ref(IndoorMission());
  const std::optional<SpecificThrustExtremes> e = ref.PieceThrustExtremes(kGravity, ref.Duration());
  ASSERT_TRUE(e.has_value());
  double lo = std::numeric_limits<double>::infinity(), hi = 0.0;
  const int n = 100000;
  for (int k = 0; k <= n; ++k) {
    const double t = ref.Duration() * k / n;
    const double f = (Vector3d(0, 0, kGravity) - ref.Evaluate(t).a_I).norm();
    lo = std::min(lo, f);
    hi = std::max(hi, f);
  }
  constexpr double kBoundTol = 1e-8;  // the branch and bound's 1e-9 of f², as a relative tolerance of √f
  EXPECT_LE(hi, e->max * (1.0 + kBoundTol));
  EXPECT_GE(lo, e->min * (1.0 - kBoundTol));
  EXPECT_NEAR(hi, e->max, 1e-6 * e->max);
  EXPECT_NEAR(lo, e->min, 1e-6 * e->min);
  EXPECT_NEAR((Vector3d(0, 0, kGravity) - ref.Evaluate(e->t_max).a_I).norm(), e->max, 1e-9 * e->max);
  // Cut at a duration inside the plan: only what is flown counts.
  const std::optional<SpecificThrustExtremes> part = ref.PieceThrustExtremes(kGravity, 1.0);
  ASSERT_TRUE(part.has_value());
  EXPECT_LE(part->t_max, 1.0);
  EXPECT_LE(part->max, e->max);
}

}  // namespace
}  // namespace mambosim
