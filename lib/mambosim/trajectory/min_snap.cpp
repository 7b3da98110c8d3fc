#include <mambosim/trajectory/min_snap.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <tuple>
#include <utility>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <mambosim/math/check.h>
#include <mambosim/math/so3.h>

namespace mambosim {
namespace {

// Consecutive waypoints closer than this (m) are duplicates: a zero-length segment.
constexpr double kDuplicateWaypointDistance = 1e-9;
// Bounds on a plan's inputs that keep every number of it finite: coordinates (m; a Mambo flies
// rooms), the last arrival time (s) and the shortest segment (s: 1 µs, far below any control
// period; its accelerations already exceed any rotor by ~10¹⁰).
constexpr double kMaxWaypointCoordinate = 1e4;
constexpr double kMaxPlanDuration = 1e6;
constexpr double kMinSegmentDuration = 1e-6;

// j!/(j−k)!: the factor d^k τ^j/dτ^k = FallingFactorial(j, k) τ^(j−k); 0 when k > j.
double FallingFactorial(int j, int k) {
  if (k > j) return 0.0;
  double f = 1.0;
  for (int i = 0; i < k; ++i) f *= static_cast<double>(j - i);
  return f;
}

// d^k/dτ^k of Σ c_j τ^j at τ, by Horner on the differentiated coefficients.
double PolyDerivative(const Eigen::VectorXd& c, double tau, int k) {
  const int degree = static_cast<int>(c.size()) - 1;
  double acc = 0.0;
  for (int j = degree; j >= k; --j) acc = acc * tau + c[j] * FallingFactorial(j, k);
  return acc;
}

std::string Str(double x) {
  std::ostringstream os;
  os << std::setprecision(10) << x;
  return os.str();
}

std::string Str(const Vector3d& v) {
  std::ostringstream os;
  os << std::setprecision(4) << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return os.str();
}

// The scaled-time segment in endpoint-derivative coordinates e = (d^k p/dτ^k at τ = 0, k = 0..r;
// then at τ = 1): coefficients c = map_inv e (Richter, Bry & Roy 2013's A c = d, inverted)
// and cost ∫₀¹ (d^r p/dτ^r)² dτ = eᵀ cost e (their A⁻ᵀ Q A⁻¹ with T = 1). Both are constant for a
// given r. They are formed in long double because cost = A⁻ᵀ Q A⁻¹ cancels heavily (Q is
// Hilbert-like): in double its small entries, which steer the free derivatives, lose ~6 digits.
struct SegmentBasis {
  Eigen::MatrixXd map_inv;
  Eigen::MatrixXd cost;
};

SegmentBasis MakeSegmentBasis(int r) {
  using MatrixXld = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
  const int n = 2 * r + 2;
  // Row k (k = 0..r): d^k p/dτ^k at τ = 0; row r + 1 + k: at τ = 1.
  MatrixXld a = MatrixXld::Zero(n, n);
  MatrixXld q = MatrixXld::Zero(n, n);
  for (int k = 0; k <= r; ++k) {
    a(k, k) = static_cast<long double>(FallingFactorial(k, k));
    for (int j = k; j < n; ++j) a(r + 1 + k, j) = static_cast<long double>(FallingFactorial(j, k));
  }
  for (int i = r; i < n; ++i) {
    for (int j = r; j < n; ++j) {
      q(i, j) = static_cast<long double>(FallingFactorial(i, r) * FallingFactorial(j, r)) /
                static_cast<long double>(i + j - 2 * r + 1);
    }
  }
  const MatrixXld a_inv = a.fullPivLu().inverse();
  const MatrixXld cost = a_inv.transpose() * q * a_inv;
  return {a_inv.cast<double>(), (0.5L * (cost + cost.transpose())).cast<double>()};
}

// Minimises Σ_i ∫ (d^r p/dt^r)² dt over piecewise degree-(2r+1) polynomials through knots at
// breaks, derivatives 0..r continuous at interior knots; start[k−1] / end[k−1] fix derivative k
// (k = 1..r) at the ends, nullopt leaves it free. Richter, Bry & Roy 2013's closed form.
// The knot derivatives of SolveMinimumDerivative (scaled by t_ref^k) with the fixed ones set
// (Richter et al.'s reordering into d_F and d_P): waypoint positions, the given end derivatives.
struct KnotUnknowns {
  Eigen::VectorXd d;
  std::vector<bool> fixed;
  std::vector<Eigen::Index> free_idx, fixed_idx;
};

KnotUnknowns MakeKnotUnknowns(const std::vector<double>& knots, int n_seg, int r, double t_ref,
                              const std::vector<std::optional<double>>& start,
                              const std::vector<std::optional<double>>& end) {
  const int m = r + 1;
  const int n_d = (n_seg + 1) * m;
  KnotUnknowns u;
  u.d = Eigen::VectorXd::Zero(n_d);
  u.fixed.assign(static_cast<std::size_t>(n_d), false);
  for (int i = 0; i <= n_seg; ++i) {
    u.d[i * m] = knots[i];
    u.fixed[i * m] = true;
  }
  for (int k = 1; k <= r; ++k) {
    const double scale = std::pow(t_ref, k);
    if (start[k - 1]) {
      u.d[k] = *start[k - 1] * scale;
      u.fixed[k] = true;
    }
    if (end[k - 1]) {
      u.d[n_seg * m + k] = *end[k - 1] * scale;
      u.fixed[n_seg * m + k] = true;
    }
  }
  for (int i = 0; i < n_d; ++i) (u.fixed[i] ? u.fixed_idx : u.free_idx).push_back(i);
  return u;
}

// The free knot derivatives d_P from the segments' cost blocks by a banded LDLᵀ: segment i's
// Hessian fills rows and columns i·m .. i·m + 2m − 1 only, so in the natural order the factor stays
// within the band (half-bandwidth 2m − 1) and costs O(N m³) time and O(N m²) memory.
Eigen::VectorXd SolveFreeBanded(int m, const std::vector<Eigen::MatrixXd>& seg_cost, const KnotUnknowns& u) {
  std::vector<Eigen::Index> position(u.fixed.size(), -1);  // original index → free index
  for (std::size_t k = 0; k < u.free_idx.size(); ++k)
    position[static_cast<std::size_t>(u.free_idx[k])] = static_cast<Eigen::Index>(k);
  std::vector<Eigen::Triplet<double>> lower;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(u.free_idx.size()));
  for (std::size_t i = 0; i < seg_cost.size(); ++i) {
    const std::size_t base = i * static_cast<std::size_t>(m);
    for (int a = 0; a < 2 * m; ++a) {
      const Eigen::Index pa = position[base + static_cast<std::size_t>(a)];
      if (pa < 0) continue;
      for (int b = 0; b < 2 * m; ++b) {
        const std::size_t ob = base + static_cast<std::size_t>(b);
        const double hab = seg_cost[i](a, b);
        if (u.fixed[ob]) rhs[pa] -= hab * u.d[static_cast<Eigen::Index>(ob)];  // −R_PF d_F
        else if (position[ob] <= pa) lower.emplace_back(pa, position[ob], hab);
      }
    }
  }
  Eigen::SparseMatrix<double> h_pp(rhs.size(), rhs.size());
  h_pp.setFromTriplets(lower.begin(), lower.end());  // entries shared by two segments are summed
  const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::NaturalOrdering<int>> ldlt(h_pp);
  MAMBOSIM_CHECK(ldlt.info() == Eigen::Success && ldlt.vectorD().minCoeff() > 0.0,
                 "minimum-derivative Hessian is not positive definite");
  return ldlt.solve(rhs);
}

PiecewisePolynomial SolveMinimumDerivative(const std::vector<double>& knots,
                                           const std::vector<double>& breaks, int r,
                                           const std::vector<std::optional<double>>& start,
                                           const std::vector<std::optional<double>>& end, KnotSolve solve) {
  const int n_seg = static_cast<int>(breaks.size()) - 1;
  const int m = r + 1;  // derivatives per knot
  const int n_d = (n_seg + 1) * m;
  MAMBOSIM_CHECK(static_cast<int>(start.size()) == r && static_cast<int>(end.size()) == r,
                 "one optional end derivative per order 1..r");
  const bool banded = solve == KnotSolve::kBanded || (solve == KnotSolve::kAuto && n_seg > kDenseSolveSegments);

  // Normalise time by the mean segment time: unknown k at a knot is d^k p/dt^k · t_ref^k.
  const double t_ref = (breaks.back() - breaks.front()) / n_seg;
  const SegmentBasis basis = MakeSegmentBasis(r);

  // Per segment: c = M⁻¹ S e with S = diag(h^k) (real → τ derivatives, h = T/t_ref), and cost
  // h^(1−2r) cᵀ Q c (Richter et al.'s cᵀ Q c after the change of variable t = t_i + T τ).
  std::vector<Eigen::MatrixXd> seg_map(n_seg);
  std::vector<Eigen::MatrixXd> seg_cost(banded ? n_seg : 0);
  Eigen::MatrixXd hessian = Eigen::MatrixXd::Zero(banded ? 0 : n_d, banded ? 0 : n_d);
  bool finite = true;
  for (int i = 0; i < n_seg; ++i) {
    const double h = (breaks[i + 1] - breaks[i]) / t_ref;
    Eigen::VectorXd s(2 * m);
    for (int k = 0; k < m; ++k) s[k] = s[m + k] = std::pow(h, k);
    seg_map[i] = basis.map_inv * s.asDiagonal();
    if (banded) {
      seg_cost[i] = std::pow(h, 1 - 2 * r) * (s.asDiagonal() * basis.cost * s.asDiagonal());
      finite = finite && seg_cost[i].allFinite();
    } else {
      hessian.block(i * m, i * m, 2 * m, 2 * m) +=
          std::pow(h, 1 - 2 * r) * (s.asDiagonal() * basis.cost * s.asDiagonal());
    }
  }

  if (!finite || !hessian.allFinite()) {
    throw std::invalid_argument(
        "segment durations span too wide a range for a polynomial plan (the cost overflows)");
  }

  KnotUnknowns u = MakeKnotUnknowns(knots, n_seg, r, t_ref, start, end);
  Eigen::VectorXd& d = u.d;
  if (!u.free_idx.empty() && banded) {
    d(u.free_idx) = SolveFreeBanded(m, seg_cost, u);
  } else if (!u.free_idx.empty()) {
    // Richter et al.: d_P* = −R_PP⁻¹ R_FPᵀ d_F. R_PP is SPD (the cost is strictly convex on the
    // feasible set), so Cholesky applies; LDLᵀ keeps it robust to a near-singular pivot.
    const Eigen::MatrixXd h_pp = hessian(u.free_idx, u.free_idx);
    const Eigen::VectorXd rhs = -hessian(u.free_idx, u.fixed_idx) * d(u.fixed_idx);
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(h_pp);
    MAMBOSIM_CHECK(ldlt.info() == Eigen::Success && ldlt.isPositive(),
                   "minimum-derivative Hessian is not positive definite");
    const Eigen::VectorXd d_free = ldlt.solve(rhs);
    d(u.free_idx) = d_free;
  }

  std::vector<Eigen::VectorXd> coefficients(n_seg);
  for (int i = 0; i < n_seg; ++i) coefficients[i] = seg_map[i] * d.segment(i * m, 2 * m);
  return PiecewisePolynomial(breaks, std::move(coefficients));
}

void CheckKnotsAndDurations(const std::vector<double>& knots,
                            const std::vector<double>& durations) {
  if (durations.empty()) {
    throw std::invalid_argument("spline needs at least 1 segment (2 knots), got " +
                                std::to_string(knots.size()) + " knots");
  }
  if (knots.size() != durations.size() + 1) {
    throw std::invalid_argument(
        "spline needs durations.size() + 1 = " + std::to_string(durations.size() + 1) +
        " knots, got " + std::to_string(knots.size()));
  }
  for (size_t i = 0; i < knots.size(); ++i) {
    if (!std::isfinite(knots[i])) {
      throw std::invalid_argument("knot " + std::to_string(i) + " is not finite");
    }
  }
  for (size_t i = 0; i < durations.size(); ++i) {
    if (!std::isfinite(durations[i]) || !(durations[i] > 0.0)) {
      throw std::invalid_argument("duration " + std::to_string(i) + " = " + Str(durations[i]) +
                                  " s must be finite and > 0");
    }
  }
}

std::vector<double> BreaksFromDurations(const std::vector<double>& durations) {
  std::vector<double> breaks(durations.size() + 1, 0.0);
  std::partial_sum(durations.begin(), durations.end(), breaks.begin() + 1);
  return breaks;
}

void ValidateWaypointParams(const WaypointParams& p) {
  const std::string where = "WaypointParams: ";
  const size_t n = p.waypoints_I.size();
  if (n < 2) {
    throw std::invalid_argument(where + "need at least 2 waypoints, got " + std::to_string(n));
  }
  if (n > kMaxWaypoints) {
    throw std::invalid_argument(where + "at most " + std::to_string(kMaxWaypoints) + " waypoints, got " +
                                std::to_string(n) + " (split the mission into several scenarios)");
  }
  for (size_t i = 0; i < n; ++i) {
    if (!p.waypoints_I[i].allFinite()) {
      throw std::invalid_argument(where + "waypoints_I[" + std::to_string(i) +
                                  "] = " + Str(p.waypoints_I[i]) + " is not finite");
    }
    if (p.waypoints_I[i].cwiseAbs().maxCoeff() > kMaxWaypointCoordinate) {
      throw std::invalid_argument(where + "waypoints_I[" + std::to_string(i) + "] = " + Str(p.waypoints_I[i]) +
                                  " m is more than " + Str(kMaxWaypointCoordinate) + " m from the origin in a coordinate");
    }
  }
  for (size_t i = 0; i + 1 < n; ++i) {
    if ((p.waypoints_I[i + 1] - p.waypoints_I[i]).norm() <= kDuplicateWaypointDistance) {
      throw std::invalid_argument(where + "waypoints_I[" + std::to_string(i) + "] and [" +
                                  std::to_string(i + 1) + "] coincide at " + Str(p.waypoints_I[i]) +
                                  " (a zero-length segment)");
    }
  }
  if (!p.yaw.empty()) {
    if (p.yaw.size() != n) {
      throw std::invalid_argument(where + "yaw has " + std::to_string(p.yaw.size()) +
                                  " entries for " + std::to_string(n) +
                                  " waypoints (give one per waypoint, or none for yaw 0)");
    }
    for (size_t i = 0; i < n; ++i) {
      if (!std::isfinite(p.yaw[i])) {
        throw std::invalid_argument(where + "yaw[" + std::to_string(i) + "] is not finite");
      }
    }
  }
  if (!p.times.empty()) {
    if (p.times.size() != n) {
      throw std::invalid_argument(where + "times has " + std::to_string(p.times.size()) +
                                  " entries for " + std::to_string(n) +
                                  " waypoints (give one arrival time per waypoint, or none)");
    }
    for (size_t i = 0; i < n; ++i) {
      if (!std::isfinite(p.times[i])) {
        throw std::invalid_argument(where + "times[" + std::to_string(i) + "] is not finite");
      }
    }
    if (p.times[0] != 0.0) {
      throw std::invalid_argument(where + "times[0] = " + Str(p.times[0]) + " s, must be 0");
    }
    if (p.times.back() > kMaxPlanDuration) {
      throw std::invalid_argument(where + "times[" + std::to_string(n - 1) + "] = " + Str(p.times.back()) +
                                  " s is beyond " + Str(kMaxPlanDuration) + " s");
    }
    for (size_t i = 1; i < n; ++i) {
      if (p.times[i] > p.times[i - 1] && p.times[i] - p.times[i - 1] < kMinSegmentDuration) {
        throw std::invalid_argument(where + "times[" + std::to_string(i) + "] − times[" + std::to_string(i - 1) +
                                    "] = " + Str(p.times[i] - p.times[i - 1]) + " s is shorter than " +
                                    Str(kMinSegmentDuration) + " s (a segment must last at least that)");
      }
      if (!(p.times[i] > p.times[i - 1])) {
        throw std::invalid_argument(where + "times must be strictly increasing: times[" +
                                    std::to_string(i) + "] = " + Str(p.times[i]) +
                                    " s is not after times[" + std::to_string(i - 1) +
                                    "] = " + Str(p.times[i - 1]) + " s");
      }
    }
  }
  const std::pair<const char*, double> positive[] = {{"max_speed", p.max_speed},
                                                     {"max_acceleration", p.max_acceleration},
                                                     {"time_factor", p.time_factor.value_or(1.0)},
                                                     {"min_segment_time", p.min_segment_time}};
  for (const auto& [name, value] : positive) {
    if (!std::isfinite(value) || !(value > 0.0)) {
      throw std::invalid_argument(where + name + " = " + Str(value) + " must be finite and > 0");
    }
  }
  // Bounds that keep every planned number finite (times, their powers up to the 9th, the cost).
  const std::tuple<const char*, double, double, const char*> bounded[] = {
      {"max_speed", p.max_speed, 1e3, "m/s"},
      {"max_acceleration", p.max_acceleration, 1e4, "m/s²"},
      {"time_factor", p.time_factor.value_or(1.0), 1e3, ""},
      {"min_segment_time", p.min_segment_time, 3600.0, "s"}};
  for (const auto& [name, value, most, unit] : bounded) {
    if (value > most) {
      const std::string u = *unit ? std::string(" ") + unit : std::string();
      throw std::invalid_argument(where + name + " = " + Str(value) + u + " is above its bound " + Str(most) + u);
    }
  }
  if (p.min_segment_time < kMinSegmentDuration) {
    throw std::invalid_argument(where + "min_segment_time = " + Str(p.min_segment_time) + " s is below " +
                                Str(kMinSegmentDuration) + " s");
  }
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// PiecewisePolynomial

PiecewisePolynomial::PiecewisePolynomial(std::vector<double> breaks,
                                         std::vector<Eigen::VectorXd> coefficients)
    : breaks_(std::move(breaks)), coefficients_(std::move(coefficients)) {
  if (coefficients_.empty() || breaks_.size() != coefficients_.size() + 1) {
    throw std::invalid_argument("PiecewisePolynomial: need N ≥ 1 segments and N + 1 breaks");
  }
  for (size_t i = 0; i < coefficients_.size(); ++i) {
    if (!(breaks_[i + 1] > breaks_[i])) {
      throw std::invalid_argument("PiecewisePolynomial: breaks must increase (at index " +
                                  std::to_string(i + 1) + ")");
    }
    if (coefficients_[i].size() != coefficients_.front().size() || coefficients_[i].size() == 0) {
      throw std::invalid_argument("PiecewisePolynomial: segments need one common degree");
    }
  }
}

int PiecewisePolynomial::SegmentIndex(double t) const {
  // The segment i with t_i ≤ t < t_{i+1}; the last one also owns t_N.
  const auto it = std::upper_bound(breaks_.begin() + 1, breaks_.end() - 1, t);
  return static_cast<int>(it - (breaks_.begin() + 1));
}

double PiecewisePolynomial::EvaluateSegment(int segment, double tau, int derivative) const {
  const Eigen::VectorXd& c = coefficients_.at(segment);  // range-checks segment
  return PolyDerivative(c, tau, derivative) /
         std::pow(breaks_[segment + 1] - breaks_[segment], derivative);
}

double PiecewisePolynomial::Evaluate(double t, int derivative) const {
  const double tc = std::clamp(t, breaks_.front(), breaks_.back());
  const int i = SegmentIndex(tc);
  return EvaluateSegment(i, (tc - breaks_[i]) / (breaks_[i + 1] - breaks_[i]), derivative);
}

void PiecewisePolynomial::EvaluateDerivatives(double t, int max_derivative, double* out) const {
  const double tc = std::clamp(t, breaks_.front(), breaks_.back());
  const int i = SegmentIndex(tc);
  const double duration = breaks_[i + 1] - breaks_[i];
  const double tau = (tc - breaks_[i]) / duration;
  double inv_t_pow = 1.0;  // T^−k
  for (int k = 0; k <= max_derivative; ++k) {
    out[k] = PolyDerivative(coefficients_[i], tau, k) * inv_t_pow;
    inv_t_pow /= duration;
  }
}

double PiecewisePolynomial::IntegratedSquaredDerivative(int k) const {
  const Eigen::MatrixXd q = ScaledSquaredDerivativeHessian(Degree(), k);
  double cost = 0.0;
  for (int i = 0; i < NumSegments(); ++i) {
    const double duration = breaks_[i + 1] - breaks_[i];
    cost += std::pow(duration, 1 - 2 * k) * coefficients_[i].dot(q * coefficients_[i]);
  }
  return cost;
}

// ---------------------------------------------------------------------------------------------
// Planners

Eigen::MatrixXd ScaledSquaredDerivativeHessian(int degree, int k) {
  Eigen::MatrixXd q = Eigen::MatrixXd::Zero(degree + 1, degree + 1);
  for (int i = k; i <= degree; ++i) {
    for (int j = k; j <= degree; ++j) {
      q(i, j) = FallingFactorial(i, k) * FallingFactorial(j, k) / (i + j - 2 * k + 1);
    }
  }
  return q;
}

PiecewisePolynomial PlanMinimumSnap(const std::vector<double>& knots,
                                    const std::vector<double>& durations,
                                    const EndDerivatives& start, const EndDerivatives& end, KnotSolve solve) {
  CheckKnotsAndDurations(knots, durations);
  for (const auto* e : {&start, &end}) {
    if (!std::isfinite(e->velocity) || !std::isfinite(e->acceleration) || !std::isfinite(e->jerk) ||
        (e->snap && !std::isfinite(*e->snap))) {
      throw std::invalid_argument(std::string(e == &start ? "start" : "end") +
                                  " derivatives must be finite");
    }
  }
  const auto fixed = [](const EndDerivatives& e) {
    return std::vector<std::optional<double>>{e.velocity, e.acceleration, e.jerk, e.snap};
  };
  return SolveMinimumDerivative(knots, BreaksFromDurations(durations), 4, fixed(start), fixed(end), solve);
}

PiecewisePolynomial PlanMinimumJerk(const std::vector<double>& knots,
                                    const std::vector<double>& durations, KnotSolve solve) {
  CheckKnotsAndDurations(knots, durations);
  const std::vector<std::optional<double>> rest{0.0, 0.0, std::nullopt};
  return SolveMinimumDerivative(knots, BreaksFromDurations(durations), 3, rest, rest, solve);
}

double RestToRestTime(double length, double max_speed, double max_acceleration) {
  // Triangle profile if v_max is never reached (L < v²/a), else accelerate–coast–decelerate.
  if (length < max_speed * max_speed / max_acceleration) {
    return 2.0 * std::sqrt(length / max_acceleration);
  }
  return length / max_speed + max_speed / max_acceleration;
}

namespace {

// Runs after validation; the yaw and time vectors are complete.
std::vector<PiecewisePolynomial> PlanAxes(const std::vector<Vector3d>& waypoints_I,
                                          const std::vector<double>& times, bool free_snap) {
  const std::vector<std::optional<double>> rest =
      free_snap ? std::vector<std::optional<double>>{0.0, 0.0, 0.0, std::nullopt}
                : std::vector<std::optional<double>>{0.0, 0.0, 0.0, 0.0};
  std::vector<PiecewisePolynomial> axes;
  for (int axis = 0; axis < 3; ++axis) {
    std::vector<double> knots(waypoints_I.size());
    for (size_t i = 0; i < knots.size(); ++i) knots[i] = waypoints_I[i][axis];
    axes.push_back(SolveMinimumDerivative(knots, times, 4, rest, rest, KnotSolve::kAuto));
  }
  return axes;
}

// Samples per segment when measuring a plan's peak speed and acceleration: the sampled maximum
// of a smooth peak is low by ≲ (π/n)²/8 relative, ≈ 3e-5 for n = 200.
constexpr int kPeakSamplesPerSegment = 200;

// Peak ‖v_I‖ (m/s) and ‖a_I‖ (m/s²) of a plan, sampled.
std::pair<double, double> PeakSpeedAndAcceleration(const std::vector<PiecewisePolynomial>& axes) {
  double peak_v = 0.0, peak_a = 0.0;
  for (int i = 0; i < axes[0].NumSegments(); ++i) {
    for (int k = 0; k <= kPeakSamplesPerSegment; ++k) {
      const double tau = static_cast<double>(k) / kPeakSamplesPerSegment;
      Vector3d v, a;
      for (int axis = 0; axis < 3; ++axis) {
        v[axis] = axes[axis].EvaluateSegment(i, tau, 1);
        a[axis] = axes[axis].EvaluateSegment(i, tau, 2);
      }
      peak_v = std::max(peak_v, v.norm());
      peak_a = std::max(peak_a, a.norm());
    }
  }
  return {peak_v, peak_a};
}

}  // namespace

std::vector<double> AllocateArrivalTimes(const WaypointParams& params) {
  ValidateWaypointParams(params);
  const double factor = params.time_factor.value_or(1.0);
  std::vector<double> durations(params.waypoints_I.size() - 1);
  for (size_t i = 0; i < durations.size(); ++i) {
    const double length = (params.waypoints_I[i + 1] - params.waypoints_I[i]).norm();
    durations[i] =
        std::max(factor * RestToRestTime(length, params.max_speed, params.max_acceleration),
                 params.min_segment_time);
  }
  if (params.time_factor) return BreaksFromDurations(durations);

  // Fit to the limits: v scales as 1/α and a as 1/α² under t → α t (the rest-to-rest optimum is
  // covariant), so one α puts the binding peak exactly on its limit.
  const auto [peak_v, peak_a] = PeakSpeedAndAcceleration(
      PlanAxes(params.waypoints_I, BreaksFromDurations(durations), params.free_end_snap));
  const double alpha =
      std::max(peak_v / params.max_speed, std::sqrt(peak_a / params.max_acceleration));
  for (double& d : durations) d = std::max(alpha * d, params.min_segment_time);
  return BreaksFromDurations(durations);
}

// ---------------------------------------------------------------------------------------------
// WaypointReference

void VisitWaypointParams(Archive& a, WaypointParams& p) {
  a.Vec3List("waypoints", p.waypoints_I, true, {"m", "at least 2 points [x, y, z] in I, no two consecutive equal"});
  a.AngleList("yaw_deg", p.yaw, kAnyNumber, false, {"deg", "one heading per waypoint; [] = 0 throughout"});
  a.NumberList("times", p.times, kNonNegative, false,
               {"s", "arrival times, the first 0, increasing; [] = allocated from max_speed and max_acceleration"});
  a.Number("max_speed", p.max_speed, kPositive, false, {"m/s", "v_max of the time allocation"});
  a.Number("max_acceleration", p.max_acceleration, kPositive, false, {"m/s²", "a_max of the time allocation"});
  a.OptionalNumber("time_factor", p.time_factor, kPositive,
                   {"", "~: stretch the times to meet the binding limit exactly; else a fixed factor on the trapezoid times"});
  a.Number("min_segment_time", p.min_segment_time, kPositive, false, {"s", "floor on an allocated segment time"});
  a.Bool("free_end_snap", p.free_end_snap, false, {"", "false: snap 0 at both ends"});
}

namespace {

std::vector<double> UnwrapYaws(const WaypointParams& p) {
  std::vector<double> yaws(p.waypoints_I.size(), 0.0);
  if (p.yaw.empty()) return yaws;
  yaws[0] = p.yaw[0];
  // Each turn is the wrapped difference, in [−π, π): the shorter way round.
  for (size_t i = 1; i < yaws.size(); ++i)
    yaws[i] = yaws[i - 1] + WrapAngle(p.yaw[i] - yaws[i - 1]);
  return yaws;
}

const WaypointParams& Validated(const WaypointParams& p) {
  ValidateWaypointParams(p);
  return p;
}

std::vector<double> TimesOrAllocate(const WaypointParams& p) {
  return p.times.empty() ? AllocateArrivalTimes(p) : p.times;
}

}  // namespace

WaypointReference::WaypointReference(const WaypointParams& params)
    : waypoints_I_(Validated(params).waypoints_I),  // validate before anything reads params
      yaws_(UnwrapYaws(params)),
      times_(TimesOrAllocate(params)),
      axes_(PlanAxes(waypoints_I_, times_, params.free_end_snap)),
      yaw_spline_(SolveMinimumDerivative(yaws_, times_, 3, {0.0, 0.0, std::nullopt},
                                         {0.0, 0.0, std::nullopt}, KnotSolve::kAuto)) {}

namespace {

// Bernstein coefficients of Σ c_i τ^i (τ in [0, 1]), b_k = Σ_{i≤k} C(k,i)/C(n,i) c_i: the
// polynomial lies between their least and largest (convex hull), with b_0 = p(0), b_n = p(1).
std::vector<double> ToBernstein(const std::vector<double>& c) {
  const std::size_t n = c.size() - 1;
  std::vector<double> b(c.size(), 0.0);
  for (std::size_t k = 0; k <= n; ++k) {
    double ratio = 1.0;  // C(k, i) / C(n, i), from i = 0
    for (std::size_t i = 0; i <= k; ++i) {
      b[k] += ratio * c[i];
      ratio *= static_cast<double>(k - i) / static_cast<double>(n - i);
    }
  }
  return b;
}

// de Casteljau at τ: the Bernstein coefficients of the two halves [0, τ] and [τ, 1].
std::pair<std::vector<double>, std::vector<double>> SplitBernstein(std::vector<double> b, double tau) {
  const std::size_t n = b.size();
  std::vector<double> left(n), right(n);
  for (std::size_t level = 0; level < n; ++level) {
    left[level] = b[0];
    right[n - 1 - level] = b[n - 1 - level];
    for (std::size_t i = 0; i + 1 < n - level; ++i) b[i] = (1.0 - tau) * b[i] + tau * b[i + 1];
  }
  return {left, right};
}

// The extreme (largest if `largest`, else least) of the polynomial with Bernstein coefficients `b`
// on [0, 1]: branch and bound on the convex-hull bounds, to `tolerance`. Returns (τ, value) of a
// point where it is attained (an end or a subdivision point), which is within `tolerance` of it.
std::pair<double, double> BernsteinExtreme(const std::vector<double>& b, bool largest, double tolerance) {
  struct Piece {
    std::vector<double> b;
    double lo, hi;  // τ range
    double bound;   // the hull bound, sign-flipped for the least
  };
  const double sign = largest ? 1.0 : -1.0;
  auto bound = [sign](const std::vector<double>& c) {
    double m = -std::numeric_limits<double>::infinity();
    for (double v : c) m = std::max(m, sign * v);
    return m;
  };
  double best_tau = 0.0, best = sign * b.front();
  if (sign * b.back() > best) {
    best_tau = 1.0;
    best = sign * b.back();
  }
  std::vector<Piece> open{{b, 0.0, 1.0, bound(b)}};
  constexpr int kMaxSplits = 4096;  // far beyond what a degree-14 piece needs (~60)
  for (int splits = 0; !open.empty() && splits < kMaxSplits; ++splits) {
    const auto top = std::max_element(open.begin(), open.end(), [](const Piece& x, const Piece& y) { return x.bound < y.bound; });
    if (top->bound - best <= tolerance) break;
    Piece p = std::move(*top);
    open.erase(top);
    auto [l, r] = SplitBernstein(p.b, 0.5);
    const double mid = 0.5 * (p.lo + p.hi);
    if (sign * l.back() > best) {
      best = sign * l.back();
      best_tau = mid;
    }
    for (auto* half : {&l, &r}) {
      const double hb = bound(*half);
      if (hb - best > tolerance) open.push_back({std::move(*half), half == &l ? p.lo : mid, half == &l ? mid : p.hi, hb});
    }
  }
  return {best_tau, sign * best};
}

}  // namespace

std::optional<SpecificThrustExtremes> WaypointReference::PieceThrustExtremes(double gravity, double duration) const {
  const double g[3] = {0.0, 0.0, gravity};
  SpecificThrustExtremes e;
  e.min = std::numeric_limits<double>::infinity();
  e.max = -std::numeric_limits<double>::infinity();
  const std::size_t n_seg = times_.size() - 1;
  for (std::size_t i = 0; i < n_seg && times_[i] < duration; ++i) {
    const double T = times_[i + 1] - times_[i];
    // u(τ) = g e3 − a(τ) per axis, a = T⁻² d²p/dτ²; f = Σ u² (degree 2(deg − 2)).
    std::vector<double> f;
    for (int axis = 0; axis < 3; ++axis) {
      const Eigen::VectorXd& c = axes_[static_cast<std::size_t>(axis)].Coefficients(static_cast<int>(i));
      std::vector<double> u(static_cast<std::size_t>(std::max<Eigen::Index>(c.size() - 2, 1)), 0.0);
      for (Eigen::Index j = 2; j < c.size(); ++j)
        u[static_cast<std::size_t>(j - 2)] = -static_cast<double>(j * (j - 1)) * c[j] / (T * T);
      u[0] += g[axis];
      if (f.empty()) f.assign(2 * u.size() - 1, 0.0);
      for (std::size_t a = 0; a < u.size(); ++a)
        for (std::size_t b = 0; b < u.size(); ++b) f[a + b] += u[a] * u[b];
    }
    std::vector<double> bern = ToBernstein(f);
    double span = 1.0;  // the part of the segment within the duration
    if (times_[i + 1] > duration) {
      span = (duration - times_[i]) / T;
      bern = SplitBernstein(bern, span).first;
    }
    double scale = 0.0;
    for (double v : bern) scale = std::max(scale, std::abs(v));
    constexpr double kRelTolerance = 1e-9;  // of ‖g e3 − a‖², far below any thrust margin
    const auto [t_hi, hi] = BernsteinExtreme(bern, true, kRelTolerance * scale);
    const auto [t_lo, lo] = BernsteinExtreme(bern, false, kRelTolerance * scale);
    if (!std::isfinite(hi) || !std::isfinite(lo)) return SpecificThrustExtremes{times_[i], hi, times_[i], hi};
    if (hi > e.max * e.max || e.max < 0.0) {
      e.max = std::sqrt(std::max(hi, 0.0));
      e.t_max = times_[i] + t_hi * span * T;
    }
    if (lo < e.min * e.min) {
      e.min = std::sqrt(std::max(lo, 0.0));
      e.t_min = times_[i] + t_lo * span * T;
    }
  }
  if (e.max < 0.0) return std::nullopt;  // the duration ends before the first segment
  return e;
}

FlatOutput WaypointReference::Evaluate(double t) const {
  FlatOutput f;
  if (t < times_.front() || t > times_.back()) {
    // Hold the boundary waypoint at rest.
    const bool before = t < times_.front();
    f.p_I = before ? waypoints_I_.front() : waypoints_I_.back();
    f.yaw = before ? yaws_.front() : yaws_.back();
    return f;
  }
  Vector3d* out[5] = {&f.p_I, &f.v_I, &f.a_I, &f.j_I, &f.s_I};
  double d[5];
  for (int axis = 0; axis < 3; ++axis) {
    axes_[axis].EvaluateDerivatives(t, 4, d);
    for (int k = 0; k < 5; ++k) (*out[k])[axis] = d[k];
  }
  yaw_spline_.EvaluateDerivatives(t, 2, d);
  f.yaw = d[0];
  f.yaw_rate = d[1];
  f.yaw_accel = d[2];
  return f;
}

// ---------------------------------------------------------------------------------------------
// Feasibility

namespace {

// The argument checks of CheckThrustLimits, in its order.
void CheckThrustArguments(double mass, double dt, double max_total_thrust, double duration, double gravity,
                          double min_total_thrust) {
  const std::pair<const char*, double> positive[] = {{"mass", mass}, {"dt", dt}, {"max_total_thrust", max_total_thrust}};
  for (const auto& [name, value] : positive) {
    if (!std::isfinite(value) || !(value > 0.0)) {
      throw std::invalid_argument(std::string("CheckThrustLimits: ") + name + " = " + Str(value) +
                                  " must be finite and > 0");
    }
  }
  if (!std::isfinite(duration) || duration < 0.0 || !std::isfinite(gravity) ||
      !std::isfinite(min_total_thrust) || min_total_thrust < 0.0 || min_total_thrust > max_total_thrust) {
    throw std::invalid_argument(
        "CheckThrustLimits: need finite duration ≥ 0, finite gravity and "
        "0 ≤ min_total_thrust ≤ max_total_thrust");
  }
}

}  // namespace

ThrustSamples SampleSpecificThrust(const Reference& ref, double duration, double gravity, double dt) {
  CheckThrustArguments(1.0, dt, 1.0, duration, gravity, 0.0);  // mass and limits come later
  ThrustSamples s;
  const Vector3d g_I(0.0, 0.0, gravity);
  const auto n_steps = static_cast<long long>(std::floor(duration / dt));
  s.t.reserve(static_cast<std::size_t>(n_steps + 2));
  s.specific_thrust.reserve(static_cast<std::size_t>(n_steps + 2));
  for (long long k = 0; k <= n_steps + 1; ++k) {
    const double t = k <= n_steps ? static_cast<double>(k) * dt : duration;
    // Thrust per unit mass from a = g e3 − (F/m) z_B (docs/design.md §5.2: ā = g e3 − a).
    s.t.push_back(t);
    s.specific_thrust.push_back((g_I - ref.Evaluate(t).a_I).norm());
  }
  s.pieces = ref.PieceThrustExtremes(gravity, duration);
  const auto [lo, hi] = std::minmax_element(s.specific_thrust.begin(), s.specific_thrust.end());
  const bool has_nan = std::any_of(s.specific_thrust.begin(), s.specific_thrust.end(),
                                   [](double v) { return std::isnan(v); });
  if (!has_nan) {  // (there is always a sample: t = 0 and t = duration)
    s.min_specific_thrust = *lo;
    s.max_specific_thrust = *hi;
  }
  return s;
}

ThrustCheck CheckThrustLimits(const Reference& ref, double duration, double mass, double gravity,
                              double min_total_thrust, double max_total_thrust, double dt) {
  CheckThrustArguments(mass, dt, max_total_thrust, duration, gravity, min_total_thrust);
  return CheckThrustLimits(SampleSpecificThrust(ref, duration, gravity, dt), ref, mass, min_total_thrust,
                           max_total_thrust);
}

ThrustCheck CheckThrustLimits(const ThrustSamples& samples, const Reference& ref, double mass,
                              double min_total_thrust, double max_total_thrust) {
  CheckThrustArguments(mass, 1.0, max_total_thrust, 0.0, 0.0, min_total_thrust);  // dt etc.: checked when sampled
  ThrustCheck out;
  out.max_required_thrust = -1.0;
  out.min_required_thrust = std::numeric_limits<double>::infinity();
  // The extremes of m·s_k are m·(extremes of s_k) to the bit (see the header); a sample is over
  // (under) a limit exactly when the largest (least) is, since fl(a − b) > 0 ⇔ a > b.
  const bool extremes = !samples.t.empty() && !std::isnan(samples.min_specific_thrust) &&
                        !std::isnan(samples.max_specific_thrust);
  const double max_thrust = mass * samples.max_specific_thrust, min_thrust = mass * samples.min_specific_thrust;
  if (extremes && max_thrust <= max_total_thrust && min_thrust >= min_total_thrust) {
    out.max_required_thrust = std::max(out.max_required_thrust, max_thrust);
    out.min_required_thrust = std::min(out.min_required_thrust, min_thrust);
  } else {
    for (std::size_t k = 0; k < samples.t.size(); ++k) {
      const double thrust = mass * samples.specific_thrust[k];
      out.max_required_thrust = std::max(out.max_required_thrust, thrust);
      out.min_required_thrust = std::min(out.min_required_thrust, thrust);
      const double over = thrust - max_total_thrust, under = min_total_thrust - thrust;
      const double excess = std::max(over, under);
      if (excess > 0.0 && excess > out.excess) {
        out.ok = false;
        out.t = samples.t[k];
        out.required_thrust = thrust;
        out.limit = over > 0.0 ? max_total_thrust : min_total_thrust;
        out.excess = excess;
        out.excess_percent = 100.0 * excess / out.limit;
      }
    }
  }
  // Between the samples: a piece shorter than the sampling period can need any thrust there.
  if (samples.pieces && std::isfinite(samples.pieces->max) && std::isfinite(samples.pieces->min)) {
    const SpecificThrustExtremes& e = *samples.pieces;
    for (const auto& [t, thrust] : {std::pair{e.t_max, mass * e.max}, std::pair{e.t_min, mass * e.min}}) {
      const double over = thrust - max_total_thrust, under = min_total_thrust - thrust;
      const double excess = std::max(over, under);
      if (excess > 0.0 && excess > out.excess) {
        out.ok = false;
        out.t = t;
        out.required_thrust = thrust;
        out.limit = over > 0.0 ? max_total_thrust : min_total_thrust;
        out.excess = excess;
        out.excess_percent = 100.0 * excess / out.limit;
      }
    }
  }
  if (!out.ok) out.p_I = ref.Evaluate(out.t).p_I;

  std::ostringstream msg;
  msg << std::setprecision(5);
  if (out.ok) {
    msg << "thrust within limits: required " << out.min_required_thrust << " to "
        << out.max_required_thrust << " N, limits [" << min_total_thrust << ", " << max_total_thrust
        << "] N";
  } else {
    const bool over = out.required_thrust > out.limit;
    msg << "required thrust " << out.required_thrust << " N at t = " << out.t
        << " s (p_I = " << Str(out.p_I) << " m) "
        << (over ? "exceeds the maximum " : "is below the minimum ") << out.limit << " N by "
        << out.excess << " N (" << std::setprecision(3) << out.excess_percent << "%)";
  }
  out.message = msg.str();
  return out;
}

}  // namespace mambosim
