#pragma once
/// Minimum-snap waypoint trajectories (docs/design.md §6): per-axis piecewise 9th-order polynomials
/// minimising ∫ snap² dt, continuous through snap at interior waypoints, solved exactly with the
/// closed-form unconstrained QP of Richter, Bry & Roy 2013 ("Polynomial Trajectory Planning for
/// Aggressive Quadrotor Flight in Dense Indoor Environments", ISRR); the cost is Mellinger &
/// Kumar 2011's ∫ ‖snap‖² dt ("Minimum Snap Trajectory Generation and Control for Quadrotors").
/// Yaw is planned separately with minimum jerk (7th order, continuous through ψ⃛).
///
/// Method, one axis, N segments, derivative order r (r = 4 snap, r = 3 jerk), degree 2r + 1:
///  * Each segment is a polynomial in scaled time τ = (t − t_i)/T_i ∈ [0, 1] (conditioning), so
///    d^k p/dt^k = T_i^−k d^k p/dτ^k and ∫ (d^r p/dt^r)² dt = T_i^(1−2r) cᵀ Q c.
///  * Its 2r + 2 coefficients are an invertible linear map of the derivatives 0..r at its two
///    ends (Richter et al.'s A c = d), so sharing one derivative vector per knot makes derivatives
///    0..r continuous by construction.
///  * Knot derivatives are fixed (waypoint positions; the end derivatives 1..r−1, and the end
///    snap if asked) or free (all the rest, including the end snap by default). The cost is a
///    quadratic form in them; the free ones solve R_PP d_P = −R_PF d_F (Richter et al.'s d_P*)
///    by a Cholesky (LDLᵀ) factorisation: exact, not iterative. The Hessian is banded (a segment
///    couples only the derivatives at its two ends: half-bandwidth 2(r + 1) − 1), so beyond
///    kDenseSolveSegments segments it is factorised as a band, in O(N) time and memory (a dense
///    factorisation is O(N³): 27 s and 450 MB at 1000 waypoints); up to there densely, as always.
///  * The per-segment constants A⁻¹ and A⁻ᵀ Q A⁻¹ are formed in long double (in double the
///    cancellation in A⁻ᵀ Q A⁻¹, Q being Hilbert-like, costs ~6 digits of the free derivatives).
///  * Times are divided by their mean before the solve, so the plan does not depend on the time
///    unit (all times × α gives the same τ-coefficients); mixed durations (1000:1) still solve,
///    continuous to ~1e-9 of the polynomials' scale.
/// Note: the true optimum is piecewise 7th order and C⁶ (Euler–Lagrange: p⁽⁸⁾ = 0 in each
/// segment); the 9th-order space contains it, so the two top coefficients come out ~0.
///
/// Time allocation (when no arrival times are given), per segment of length L = ‖w_{i+1} − w_i‖:
///   T_trap = 2 √(L / a_max)            if L < v_max² / a_max   (triangle profile)
///          = L / v_max + v_max / a_max  otherwise               (trapezoid profile)
/// the rest-to-rest bang–coast–bang time with speed ≤ v_max and |acc| ≤ a_max. Then
///   * default (time_factor empty), fit to the limits: T_i⁰ = max(T_trap,i, T_min); plan once;
///     α = max(peak ‖v‖ / v_max, √(peak ‖a‖ / a_max)); T_i = max(α T_i⁰, T_min). Under t → α t
///     the rest-to-rest optimum scales exactly (v by 1/α, a by 1/α²), so the binding limit is met
///     exactly: peak speed = v_max, or peak acceleration = a_max, the other one below its limit
///     (peaks sampled 200× per segment, ≈ 3e-5 low; a T_min floor that binds only slows it).
///   * time_factor = f given: T_i = max(f T_trap,i, T_min), no planning involved.
/// Why not one constant factor: no f makes the peak speed close to v_max. A lone rest-to-rest
/// segment peaks at 35/16 ≈ 2.19 × its mean speed L/T (p'(τ) = 140 τ³(1−τ)³ L/T) and its
/// acceleration at ≈ 1.88 a_max for short hops at f = 1, but a multi-waypoint path does not stop
/// at its knots: measured at f = 1 over 50 random 5-waypoint paths each (altitude 0.6–1.6 m,
/// v_max = a_max = 1), peak speed / v_max ranged
/// 0.58–1.09 in a 0.5 m box, 0.78–1.68 in a 2 m box and 1.25–2.56 in a 5 m box. f = 35/16 bounds
/// a lone hop's speed by v_max (equality as L → ∞). Yaw does not enter the allocation.
///
/// Example: a realistic indoor Mambo mission (NED, z down: altitude = −z), about 2.2 × 1.5 m,
/// waypoint altitudes 0.75–1.5 m, allocated with the defaults (fit, v_max = 1 m/s,
/// a_max = 1 m/s², T_min = 0.2 s):
///   i   waypoint_I (m)          yaw (deg)   arrival time (s)
///   0   ( 0.0,  0.0, −1.0 )        0           0.000
///   1   ( 1.0,  0.0, −1.2 )        0           2.092
///   2   ( 1.6,  0.8, −1.5 )       90           4.209
///   3   ( 0.8,  1.5, −1.4 )      180           6.350
///   4   ( 0.0,  1.2, −0.75)     −135           8.498
///   5   (−0.3,  0.4, −0.85)      −45          10.419
///   6   ( 0.0,  0.0, −1.0 )        0          11.916
/// The yaws unwrap to 0, 0, 90, 180, 225, 315, 360 deg (each turn the short way). It needs
/// (sampled every 1 ms): peak speed 1.000 m/s (the binding limit), peak acceleration 0.957 m/s²,
/// ‖g e3 − a‖ = thrust/mass between 9.59 and 10.18 m/s², i.e. at m = 0.063 kg a total thrust of
/// 0.604–0.642 N, at most 49% of the Mambo's 1.3066 N; peak tilt 5.6°; peak yaw rate
/// 1.03 rad/s; the flown altitude stays within 0.66–1.52 m. Pinned by the test
/// ExampleIndoorMissionIsFeasible.

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include <mambosim/trajectory/reference.h>

namespace mambosim {

/// A 1-D piecewise polynomial p(t), segment i on [t_i, t_{i+1}] stored in scaled time
/// τ = (t − t_i)/T_i ∈ [0, 1], T_i = t_{i+1} − t_i, with coefficients in ascending powers of τ.
class PiecewisePolynomial {
 public:
  /// breaks t_0 < ... < t_N and N coefficient vectors of one common length (degree + 1).
  PiecewisePolynomial(std::vector<double> breaks, std::vector<Eigen::VectorXd> coefficients);

  /// d^k p/dt^k at t (k ≥ 0); t is clamped to [t_0, t_N] (the polynomial's end values).
  double Evaluate(double t, int derivative = 0) const;

  /// Derivatives 0..max_derivative at t into out[0..max_derivative] (Horner, one segment look-up).
  void EvaluateDerivatives(double t, int max_derivative, double* out) const;

  /// d^k p/dt^k of segment i at scaled time τ ∈ [0, 1] (no look-up: e.g. each side of a knot).
  double EvaluateSegment(int segment, double tau, int derivative) const;

  /// ∫ (d^k p/dt^k)² dt over [t_0, t_N], exactly from the coefficients: Σ T_i^(1−2k) cᵢᵀ Q_k cᵢ.
  double IntegratedSquaredDerivative(int k) const;

  int NumSegments() const { return static_cast<int>(coefficients_.size()); }
  int Degree() const { return static_cast<int>(coefficients_.front().size()) - 1; }
  /// The knot times t_0..t_N (s).
  const std::vector<double>& Breaks() const { return breaks_; }
  /// Coefficients of segment i in τ, ascending powers.
  const Eigen::VectorXd& Coefficients(int segment) const { return coefficients_.at(segment); }

 private:
  int SegmentIndex(double t) const;

  std::vector<double> breaks_;
  std::vector<Eigen::VectorXd> coefficients_;
};

/// How the free knot derivatives are solved for: kAuto is dense up to kDenseSolveSegments segments
/// (every plan before the banded solve existed, bit for bit) and banded beyond; the two agree to
/// round-off (test_min_snap).
enum class KnotSolve { kAuto, kDense, kBanded };
inline constexpr int kDenseSolveSegments = 32;

/// At most this many waypoints in a plan (a scenario's `reference.waypoints`): with the banded
/// solve a plan of 10⁴ waypoints takes well under a second; the bound keeps every size of the plan
/// (its polynomials, the peak sampling of the allocation, reference.json) bounded.
inline constexpr std::size_t kMaxWaypoints = 10000;

/// Derivatives 1–3 (and optionally 4) of a 1-D minimum-snap spline at one end; default: at rest.
struct EndDerivatives {
  double velocity = 0.0;       // unit/s
  double acceleration = 0.0;   // unit/s²
  double jerk = 0.0;           // unit/s³
  std::optional<double> snap;  // unit/s⁴; empty = free (optimised), as docs/design.md §6 asks
};

/// ∫ (d^k τ^i/dτ^k)(d^k τ^j/dτ^k) dτ over [0, 1], i, j = 0..degree: the cost Hessian of one
/// scaled-time segment (Richter, Bry & Roy 2013's Q with T = 1).
Eigen::MatrixXd ScaledSquaredDerivativeHessian(int degree, int k);

/// Minimum-snap 1-D spline through knots[0..N] with segment durations[0..N−1] (s, > 0):
/// 9th order, derivatives 0–4 continuous at interior knots, start/end derivatives as given
/// (default: v = a = j = 0, snap free). Throws std::invalid_argument on bad sizes or values.
PiecewisePolynomial PlanMinimumSnap(const std::vector<double>& knots,
                                    const std::vector<double>& durations,
                                    const EndDerivatives& start = {},
                                    const EndDerivatives& end = {}, KnotSolve solve = KnotSolve::kAuto);

/// Minimum-jerk 1-D spline (7th order, derivatives 0–3 continuous, rest to rest: first and
/// second derivatives 0 at both ends, third free). Used for yaw.
PiecewisePolynomial PlanMinimumJerk(const std::vector<double>& knots,
                                    const std::vector<double>& durations, KnotSolve solve = KnotSolve::kAuto);

/// Rest-to-rest time (s) of the bang–coast–bang profile over length L (m) with |v| ≤ max_speed,
/// |a| ≤ max_acceleration: 2√(L/a) if L < v²/a, else L/v + v/a.
double RestToRestTime(double length, double max_speed, double max_acceleration);

/// Configuration of a WaypointReference.
struct WaypointParams {
  std::vector<Vector3d> waypoints_I;  // m, NED (z down); at least 2, no consecutive duplicates
  std::vector<double> yaw;            // rad, one per waypoint; empty = 0 throughout
  std::vector<double> times;          // s, arrival times, times[0] = 0, strictly increasing;
                                      // empty = allocate with the rule above
  double max_speed = 1.0;             // m/s, v_max of the allocation rule
  double max_acceleration = 1.0;      // m/s², a_max of the allocation rule
  std::optional<double> time_factor;  // empty: fit to the limits; else a fixed stretch (above)
  double min_segment_time = 0.2;      // s, floor on an allocated segment time
  bool free_end_snap = true;          // false: snap 0 at both ends, so s_I is continuous with
                                      // the hover before and after (∫ snap² × 1.64 for 1 segment)
};

/// WaypointParams' keys: name, bounds, unit and doc line, once (schema/archive.h). Its invariants
/// (at least 2 waypoints, no consecutive duplicates, one yaw per waypoint, increasing times from 0,
/// finite positive limits) are WaypointReference's, checked when it is made.
void VisitWaypointParams(Archive& a, WaypointParams& p);

/// Arrival times (s) from the allocation rule above; throws std::invalid_argument as
/// WaypointReference does.
std::vector<double> AllocateArrivalTimes(const WaypointParams& params);

/// Minimum-snap trajectory through waypoints with minimum-jerk yaw (docs/design.md §4, §6).
/// Before t = 0 it holds the first waypoint and after the last arrival time the last one, at rest.
/// Yaw is continuous: waypoint yaws are unwrapped so each turn takes the shorter way (a turn of
/// exactly π goes negative), and the output is not wrapped to [−π, π).
class WaypointReference final : public Reference {
 public:
  /// Validates params (std::invalid_argument naming the offending index) and solves the plan.
  explicit WaypointReference(const WaypointParams& params);

  FlatOutput Evaluate(double t) const override;
  std::string Name() const override { return "waypoints"; }
  /// The least and largest ‖g e3 − a_I‖ over the planned segments within [0, duration], each to
  /// within 1e-9 relative, by bounding each segment's polynomial (Bernstein form, subdivided):
  /// a segment shorter than the control period is checked as well as a long one.
  std::optional<SpecificThrustExtremes> PieceThrustExtremes(double gravity, double duration) const override;

  /// Arrival time at each waypoint (s), given or allocated; front() = 0.
  const std::vector<double>& ArrivalTimes() const { return times_; }
  /// The waypoints (m, NED).
  const std::vector<Vector3d>& Waypoints() const { return waypoints_I_; }
  /// The waypoint yaws after unwrapping (rad).
  const std::vector<double>& UnwrappedYaws() const { return yaws_; }
  /// Last arrival time (s).
  double Duration() const { return times_.back(); }
  /// The spline of axis 0 (x, north), 1 (y, east) or 2 (z, down).
  const PiecewisePolynomial& Axis(int axis) const { return axes_.at(axis); }
  /// The yaw spline (rad).
  const PiecewisePolynomial& YawSpline() const { return yaw_spline_; }

 private:
  std::vector<Vector3d> waypoints_I_;
  std::vector<double> yaws_;
  std::vector<double> times_;
  std::vector<PiecewisePolynomial> axes_;
  PiecewisePolynomial yaw_spline_;
};

/// Outcome of a thrust-feasibility check of a reference.
struct ThrustCheck {
  bool ok = true;                    // no sample outside [min_total_thrust, max_total_thrust]
  double max_required_thrust = 0.0;  // N, over all samples
  double min_required_thrust = 0.0;  // N, over all samples
  // The worst violation (largest excess in N beyond either limit), when !ok:
  double t = 0.0;                   // s
  Vector3d p_I = Vector3d::Zero();  // m, reference position at t
  double required_thrust = 0.0;     // N
  double limit = 0.0;               // N, the limit it breaks
  double excess = 0.0;              // N, |required − limit|
  double excess_percent = 0.0;      // % of the limit
  std::string message;              // one line, for a user
};

/// The thrust per unit mass ‖g e3 − a_I‖ (m/s²) a reference needs, sampled at t = 0, dt, ..., and
/// at duration: what CheckThrustLimits tests, independent of the vehicle's mass and rotors, so one
/// sampling serves every run of a sweep that flies the same reference.
struct ThrustSamples {
  std::vector<double> t;                 // s
  std::vector<double> specific_thrust;   // m/s², ‖g e3 − a_I(t)‖
  // m/s², the least and the largest specific_thrust; NaN when a sample is NaN (then the check
  // goes through every sample, as it must to skip the NaN ones as it always did).
  double min_specific_thrust = std::numeric_limits<double>::quiet_NaN();
  double max_specific_thrust = std::numeric_limits<double>::quiet_NaN();
  // The extremes between the samples, from the reference's polynomial pieces
  // (Reference::PieceThrustExtremes), when it has them: what CheckThrustLimits also holds to the limits.
  std::optional<SpecificThrustExtremes> pieces;
};

/// Samples the reference as described above. Throws std::invalid_argument on bad arguments.
ThrustSamples SampleSpecificThrust(const Reference& ref, double duration, double gravity, double dt);

/// Samples F = m ‖g e3 − a_I‖ (the thrust magnitude of docs/design.md §5.2 and Mellinger & Kumar 2011)
/// at t = 0, dt, ..., and at duration, and reports the worst excursion outside [min, max] (N).
/// Peaks between samples are missed by O(dt²). Throws std::invalid_argument on bad arguments.
ThrustCheck CheckThrustLimits(const Reference& ref, double duration, double mass, double gravity,
                              double min_total_thrust, double max_total_thrust, double dt);

/// The same check from samples of `ref` taken by SampleSpecificThrust (identical result: F is
/// computed as m times the same ‖g e3 − a_I‖). `ref` is evaluated again only at a violation.
/// Within the limits it costs O(1): m > 0 and rounding is monotonic, so the largest (least) of
/// the products m·s_k is m times the largest (least) s_k, bit for bit; the samples are gone
/// through only to find a violation.
ThrustCheck CheckThrustLimits(const ThrustSamples& samples, const Reference& ref, double mass,
                              double min_total_thrust, double max_total_thrust);

}  // namespace mambosim
