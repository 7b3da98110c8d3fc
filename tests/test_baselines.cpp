// The geometric baselines (docs/design.md §5.3): SE(3) (Lee, Leok & McClamroch 2010), Mellinger &
// Kumar (2011) and INDI (Smeur, Chu & de Croon 2016) with a flatness outer loop. The laws
// themselves: hover is an equilibrium, the closed-form cases of the papers, the desired frame's
// derivatives against finite differences, and the linearised closed loop's eigenvalues against
// the characteristic polynomials the gain rule sets.
#include <algorithm>
#include <cmath>
#include <complex>
#include <functional>
#include <vector>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include <mambosim/control/geometric.h>
#include <mambosim/control/indi.h>
#include <mambosim/control/mellinger.h>
#include <mambosim/control/se3.h>
#include <mambosim/math/so3.h>
#include <mambosim/model/allocator.h>
#include "test_helpers.h"

namespace mambosim {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using cd = std::complex<double>;

const VehicleParams& Mambo() {
  static const VehicleParams v = [] {
    VehicleParams m = testing::MamboParams();
    m.motor_time_constant = 0.0;  // the static map: the wrench commanded is the wrench delivered
    return m;
  }();
  return v;
}

FlatOutput HoverAt(const Vector3d& p, double yaw) {
  FlatOutput f;
  f.p_I = p;
  f.yaw = yaw;
  return f;
}

State StateAt(const Vector3d& p, const Quaterniond& q) {
  State x;
  x.p_I = p;
  x.q_IB = q;
  return x;
}

// ---- hover is an equilibrium ----

TEST(Baselines, ZeroErrorAtHoverCommandsExactlyTheHoverWrench) {
  const VehicleParams& v = Mambo();
  const double mg = v.mass * v.gravity;
  const FlatOutput ref = HoverAt(Vector3d(0.3, -0.2, -1.0), 0.0);
  const State x = StateAt(ref.p_I, Quaterniond::Identity());
  Se3Controller se3({}, v);
  MellingerController mk({}, v);
  for (Controller* c : std::vector<Controller*>{&se3, &mk}) {
    const Wrench u = c->Step(0.0, x, ref);
    EXPECT_EQ(u.thrust, mg) << c->Name();
    EXPECT_EQ(u.tau_B, Vector3d::Zero()) << c->Name();
  }
  // INDI over several periods, its motor model fed by the allocator: the thrust is m g to the bit
  // and the torque the mixer's round-off of a zero torque.
  IndiController indi({}, v);
  const Allocator alloc(v, v);
  for (int k = 0; k < 5; ++k) {
    const Wrench u = indi.Step(k * 0.005, x, ref);
    EXPECT_EQ(u.thrust, mg);
    EXPECT_LT(u.tau_B.norm(), 1e-18) << k;
    indi.Allocated(alloc.Allocate(u));
  }
  // At a heading the desired frame is the state's to round-off.
  const FlatOutput turned = HoverAt(ref.p_I, 0.7);
  const State xt = StateAt(ref.p_I, QuaternionFromEulerZyx(0.0, 0.0, 0.7));
  for (Controller* c : std::vector<Controller*>{&se3, &mk}) {
    const Wrench u = c->Step(0.0, xt, turned);
    EXPECT_NEAR(u.thrust, mg, 1e-15 * mg) << c->Name();
    EXPECT_LT(u.tau_B.norm(), 1e-18) << c->Name();
  }
}

// ---- the papers' closed forms at given states ----

TEST(Baselines, PositionOffsetGivesThePitchMomentOfTheClosedForm) {
  // GIVEN hover 0.1 m north of the reference, level and at rest. Then A = (−k_x 0.1, 0, −m g),
  // f = m g, b3_d = −A/‖A‖ = (s, 0, c) with s = 0.1 k_x/‖A‖: R_d is a pitch by asin(s), e_R =
  // (0, −s, 0), and Ȧ = Ä = 0 (e_v = 0 and the model's acceleration is 0), so Ω_d = Ω̇_d = 0 and
  // M = −k_R e_R = (0, k_Ry s, 0) for SE(3) and Mellinger–Kumar alike (Lee et al. Eqs 11–16,
  // Mellinger & Kumar Eqs 6–10).
  const VehicleParams& v = Mambo();
  const FlatOutput ref = HoverAt(Vector3d(0.0, 0.0, -1.0), 0.0);
  const State x = StateAt(Vector3d(0.1, 0.0, -1.0), Quaterniond::Identity());
  const TrackingGains g;
  const double kx = v.mass * g.position_frequency_xy * g.position_frequency_xy;
  const double kR = v.inertia(1, 1) * g.attitude_frequency_rp * g.attitude_frequency_rp;
  const double mg = v.mass * v.gravity;
  const double s = 0.1 * kx / std::hypot(0.1 * kx, mg);
  Se3Controller se3({}, v);
  MellingerController mk({}, v);
  for (Controller* c : std::vector<Controller*>{&se3, &mk}) {
    const Wrench u = c->Step(0.0, x, ref);
    EXPECT_NEAR(u.thrust, mg, 1e-16) << c->Name();
    EXPECT_NEAR(u.tau_B.x(), 0.0, 1e-18) << c->Name();
    EXPECT_NEAR(u.tau_B.y(), kR * s, 1e-15 * kR) << c->Name();
    EXPECT_NEAR(u.tau_B.z(), 0.0, 1e-18) << c->Name();
  }
  // The desired frame is that pitch: z_B tilted towards +x (thrust towards −x, back to the reference).
  EXPECT_NEAR(se3.desired().R_IB(0, 2), s, 1e-15);
  EXPECT_NEAR(se3.desired().R_IB(2, 0), -s, 1e-15);
  EXPECT_EQ(se3.desired().w_B, Vector3d::Zero());
}

TEST(Baselines, MellingerRateFeedForwardIsTheFlatnessMapOfTheJerk) {
  // GIVEN the vehicle exactly on the aggressive lemniscate's flat state at t = 1.3 s
  const ScenarioConfig c = testing::LoadShipped("lemniscate_aggressive");
  const std::unique_ptr<Reference> ref = MakeReference(c.reference);
  const FlatOutput f = ref->Evaluate(1.3);
  const VehicleParams& v = Mambo();
  const FlatState fs = FlatToState(f, v.mass, v.gravity);
  State x = StateAt(f.p_I, fs.q_IB);
  x.v_I = f.v_I;
  MellingerController mk({}, v);
  const Wrench u = mk.Step(1.3, x, f);
  // THEN u1 is the flat thrust m ‖g e3 − a‖ (z_B = z_B,des) and ω_des is Mellinger & Kumar's
  // h_ω = (m/u1)(j − (z_B·j) z_B) in NED: p = h·y_B, q = −h·x_B (their signs flip with z up), and
  // r makes the frame keep y_B ⟂ x_C: r = (p (z_B·x_C) + ψ̇ (y_B·y_C)) / (x_B·x_C).
  EXPECT_NEAR(u.thrust, fs.thrust, 1e-14);
  const Matrix3d& Rd = mk.desired().R_IB;
  const Vector3d zb = Rd.col(2);
  const Vector3d h = (v.mass / fs.thrust) * (f.j_I - zb.dot(f.j_I) * zb);
  const double p = h.dot(Rd.col(1)), q = -h.dot(Rd.col(0));
  const Vector3d xc(std::cos(f.yaw), std::sin(f.yaw), 0.0), yc(-std::sin(f.yaw), std::cos(f.yaw), 0.0);
  const double r = (p * zb.dot(xc) + f.yaw_rate * Rd.col(1).dot(yc)) / Rd.col(0).dot(xc);
  EXPECT_NEAR(mk.desired().w_B.x(), p, 1e-12);
  EXPECT_NEAR(mk.desired().w_B.y(), q, 1e-12);
  EXPECT_NEAR(mk.desired().w_B.z(), r, 1e-12);
  EXPECT_GT(std::abs(p) + std::abs(q), 0.05);  // a case that feeds something forward
  // and M = −K_R e_R − K_ω (ω − ω_des): here e_R is round-off (the two frames differ only in the
  // heading construction) and ω = 0.
  const Vector3d e_R = AttitudeError(Rd, x.q_IB.toRotationMatrix());
  const Vector3d expected = -mk.gains().k_R.cwiseProduct(e_R) + mk.gains().k_W.cwiseProduct(mk.desired().w_B);
  EXPECT_LT((u.tau_B - expected).norm(), 1e-15);
}

// ---- the desired frame's derivatives ----

TEST(Baselines, DesiredFrameRateAndAngularAccelerationMatchFiniteDifferences) {
  // A(t), ψ(t) smooth and far from the singular directions.
  auto A = [](double t) {
    return Vector3d(0.2 * std::sin(1.3 * t) + 0.05 * t, -0.15 * std::cos(0.7 * t), -0.6 + 0.1 * std::sin(2.1 * t));
  };
  auto Ad = [](double t) { return Vector3d(0.26 * std::cos(1.3 * t) + 0.05, 0.105 * std::sin(0.7 * t), 0.21 * std::cos(2.1 * t)); };
  auto Add = [](double t) {
    return Vector3d(-0.338 * std::sin(1.3 * t), 0.0735 * std::cos(0.7 * t), -0.441 * std::sin(2.1 * t));
  };
  auto yaw = [](double t) { return 0.4 + 0.3 * std::sin(0.9 * t); };
  auto yawd = [](double t) { return 0.27 * std::cos(0.9 * t); };
  auto yawdd = [](double t) { return -0.243 * std::sin(0.9 * t); };
  auto frame = [&](double t) { return DesiredFrameFromForce(A(t), Ad(t), Add(t), yaw(t), yawd(t), yawdd(t), 0.063); };
  const double h = 1e-5;
  for (double t : {0.0, 0.8, 2.5}) {
    const DesiredFrame f = frame(t);
    EXPECT_LT((f.R_IB.transpose() * f.R_IB - Matrix3d::Identity()).norm(), 1e-15);
    EXPECT_NEAR(f.R_IB.determinant(), 1.0, 1e-15);
    const Matrix3d R_dot = (frame(t + h).R_IB - frame(t - h).R_IB) / (2 * h);
    const Vector3d w_fd = Vee(f.R_IB.transpose() * R_dot);
    EXPECT_LT((f.w_B - w_fd).norm(), 1e-8) << t;
    const Vector3d wd_fd = (frame(t + h).w_B - frame(t - h).w_B) / (2 * h);
    EXPECT_LT((f.w_dot_B - wd_fd).norm(), 1e-7) << t;
    EXPECT_GT(f.w_dot_B.norm(), 0.05);
  }
}

// ---- the closed loop: continuous-time, the static motor map, controller model = plant ----

// x ↦ (ṗ, v̇, ω, ω̇) with the controller's wrench allocated and delivered.
using Law = std::function<Wrench(const State&)>;
VectorXd TangentRate(const Law& law, const State& x) {
  const VehicleParams& v = Mambo();
  const Allocation a = Allocator(v, v).Allocate(law(x));
  EXPECT_FALSE(a.saturated);
  const StateDerivative d = CalcTimeDerivatives(v, x, a.motor_cmd);
  VectorXd r(12);
  r << d.p_I_dot, d.v_I_dot, x.w_B, d.w_B_dot;
  return r;
}

State Perturbed(const State& x0, const VectorXd& d) {
  State x = x0;
  x.p_I += d.segment<3>(0);
  x.v_I += d.segment<3>(3);
  x.q_IB = Plus(x0.q_IB, d.segment<3>(6));
  x.w_B += d.segment<3>(9);
  return x;
}

// The Jacobian in the tangent coordinates (δp, δv, δθ, δω): at an equilibrium with ω = 0, δθ̇ = ω
// to first order, so these are the linearised error dynamics.
MatrixXd ClosedLoopJacobian(const Law& law, const State& x0) {
  MatrixXd Jm(12, 12);
  const double h = 1e-6;
  for (int i = 0; i < 12; ++i) {
    VectorXd d = VectorXd::Zero(12);
    d[i] = h;
    Jm.col(i) = (TangentRate(law, Perturbed(x0, d)) - TangentRate(law, Perturbed(x0, -d))) / (2 * h);
  }
  return Jm;
}

std::vector<cd> Roots(const std::vector<double>& coeffs) {  // highest power first
  const int n = static_cast<int>(coeffs.size()) - 1;
  MatrixXd C = MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i) C(0, i) = -coeffs[i + 1] / coeffs[0];
  for (int i = 1; i < n; ++i) C(i, i - 1) = 1.0;
  Eigen::EigenSolver<MatrixXd> es(C);
  std::vector<cd> r;
  for (int i = 0; i < n; ++i) r.push_back(es.eigenvalues()[i]);
  return r;
}

// Every expected eigenvalue matched by a distinct computed one within tol·max(1, |λ|).
void ExpectSameSpectrum(const MatrixXd& Jm, std::vector<cd> expected, double tol) {
  Eigen::EigenSolver<MatrixXd> es(Jm);
  std::vector<cd> got;
  for (int i = 0; i < es.eigenvalues().size(); ++i) got.push_back(es.eigenvalues()[i]);
  ASSERT_EQ(got.size(), expected.size());
  for (const cd& e : expected) {
    auto best = std::min_element(got.begin(), got.end(), [&](const cd& a, const cd& b) { return std::abs(a - e) < std::abs(b - e); });
    EXPECT_LT(std::abs(*best - e), tol * std::max(1.0, std::abs(e))) << "expected " << e << ", nearest " << *best;
    got.erase(best);
  }
}

std::vector<cd> SecondOrder(double a, double b, double c) { return Roots({a, b, c}); }

TEST(Baselines, Se3ClosedLoopEigenvaluesAreTheDesignedOnes) {
  // Lee et al.'s structure: with Ω_d, Ω̇_d the exact derivatives of R_d along the closed loop, the
  // attitude error obeys J ė_Ω = −k_R e_R − k_Ω e_Ω by itself and drives the position error, so the
  // linearisation is block triangular: its eigenvalues are the roots of m s² + k_v s + k_x per axis
  // of I and J s² + k_Ω s + k_R per axis of B — ω_n(−ζ ± i√(1 − ζ²)) of the gain rule.
  const VehicleParams& v = Mambo();
  const FlatOutput ref = HoverAt(Vector3d(0.0, 0.0, -1.0), 0.0);
  Se3Controller c({}, v);
  const MatrixXd Jm = ClosedLoopJacobian([&](const State& x) { return c.Step(0.0, x, ref); }, StateAt(ref.p_I, Quaterniond::Identity()));
  const GeometricGains& k = c.gains();
  std::vector<cd> expected;
  for (int i = 0; i < 3; ++i)
    for (const cd& r : SecondOrder(v.mass, k.k_v[i], k.k_x[i])) expected.push_back(r);
  for (int i = 0; i < 3; ++i)
    for (const cd& r : SecondOrder(v.inertia(i, i), k.k_W[i], k.k_R[i])) expected.push_back(r);
  // (2.5 rad/s, ζ 0.9): −2.25 ± 1.09i; roll/pitch −16 ± 12i, yaw −6.4 ± 4.8i.
  EXPECT_NEAR(expected[0].real(), -2.25, 1e-12);
  EXPECT_NEAR(expected[6].real(), -16.0, 1e-12);
  ExpectSameSpectrum(Jm, expected, 1e-6);
}

// Mellinger–Kumar (and INDI's ideal limit) at hover: the rate feed-forward is the reference's only,
// so the attitude follows R_d with lag. Per horizontal axis (x with pitch, J_y; y with roll, J_x)
// the characteristic polynomial is (J s² + k_Ω s + k_R) s² + k_R (k_v s + k_x)/m; down:
// m s² + k_v s + k_x; yaw: J_z s² + k_Ω s + k_R.
std::vector<cd> CoupledSpectrum(const GeometricGains& k, const VehicleParams& v) {
  std::vector<cd> e;
  for (int axis : {0, 1}) {
    const int b = axis == 0 ? 1 : 0;  // x couples to pitch, y to roll
    const double m = v.mass, J = v.inertia(b, b);
    for (const cd& r : Roots({J, k.k_W[b], k.k_R[b], k.k_R[b] * k.k_v[axis] / m, k.k_R[b] * k.k_x[axis] / m})) e.push_back(r);
  }
  for (const cd& r : SecondOrder(v.mass, k.k_v[2], k.k_x[2])) e.push_back(r);
  for (const cd& r : SecondOrder(v.inertia(2, 2), k.k_W[2], k.k_R[2])) e.push_back(r);
  return e;
}

TEST(Baselines, MellingerClosedLoopEigenvaluesAreTheCoupledPolynomialsRoots) {
  const VehicleParams& v = Mambo();
  const FlatOutput ref = HoverAt(Vector3d(0.0, 0.0, -1.0), 0.0);
  MellingerController c({}, v);
  const MatrixXd Jm = ClosedLoopJacobian([&](const State& x) { return c.Step(0.0, x, ref); }, StateAt(ref.p_I, Quaterniond::Identity()));
  const std::vector<cd> expected = CoupledSpectrum(c.gains(), v);
  ExpectSameSpectrum(Jm, expected, 1e-6);
  // The time-scale separation of the gain rule: the slow pair lies within 3 % of the position
  // loop's designed −2.25 ± 1.09i.
  double slowest = -1e300;
  for (const cd& e : expected) slowest = std::max(slowest, e.real());
  EXPECT_NEAR(slowest, -2.25, 0.03 * 2.25);
}

// One INDI step with a consistent history: the period before it flown under the first command,
// the gyro's backward difference equal to the plant's angular acceleration there.
Wrench IndiWithConsistentHistory(const IndiParams& p, const State& x, const FlatOutput& ref, Vector3d* tau_mean) {
  const VehicleParams& v = Mambo();
  const double ts = 0.005;
  IndiController c(p, v);
  const Allocator alloc(v, v);
  State prev = x;
  const Wrench u0 = c.Step(0.0, prev, ref);
  const Allocation a0 = alloc.Allocate(u0);
  c.Allocated(a0);
  const Vector3d w_dot = CalcTimeDerivatives(v, x, a0.motor_cmd).w_B_dot;
  prev.w_B = x.w_B - ts * w_dot;  // so (ω_k − ω_{k−1})/Ts is ω̇ at x under the held command
  IndiController c2(p, v);
  c2.Step(0.0, prev, ref);
  c2.Allocated(a0);
  const Wrench u = c2.Step(ts, x, ref);
  if (tau_mean) *tau_mean = c2.torque_estimate();
  return u;
}

TEST(Baselines, IndiIncrementOnAConsistentMeasurementIsTheInversion) {
  // τ = τ̂_f + J(α_des − Ω̇_f) with Ω̇ = J⁻¹(τ̂ − ω × Jω) measured (the filter's first output is its
  // input) gives τ = J α_des + ω × Jω: the dynamic inversion, whatever torque was flown before.
  const VehicleParams& v = Mambo();
  const FlatOutput ref = HoverAt(Vector3d(0.0, 0.0, -1.0), 0.2);
  State x = StateAt(Vector3d(0.05, -0.08, -0.97), QuaternionFromEulerZyx(0.1, -0.05, 0.3));
  x.v_I = Vector3d(0.1, 0.05, -0.02);
  x.w_B = Vector3d(0.3, -0.2, 0.1);
  Vector3d tau_mean;
  IndiController probe({}, v);
  probe.Step(0.0, x, ref);
  const Vector3d alpha_des = probe.angular_acceleration_command();
  const Wrench u = IndiWithConsistentHistory({}, x, ref, &tau_mean);
  const Vector3d ndi = v.inertia * alpha_des + x.w_B.cross(v.inertia * x.w_B);
  EXPECT_GT(tau_mean.norm(), 1e-4);  // a torque was flown before
  EXPECT_LT((u.tau_B - ndi).norm(), 1e-12 * ndi.norm()) << u.tau_B.transpose() << " vs " << ndi.transpose();
  // α_des is Lee's moment law divided by J, with ω²_n and 2ζω_n as the gains.
  const DesiredFrame& d = probe.desired();
  const Matrix3d R = x.q_IB.toRotationMatrix();
  const Vector3d wd = R.transpose() * d.R_IB * d.w_B;
  const TrackingGains g;
  const Vector3d w2(400.0, 400.0, 64.0), zw(2 * 0.8 * 20.0, 2 * 0.8 * 20.0, 2 * 0.8 * 8.0);
  (void)g;
  const Vector3d expected = -w2.cwiseProduct(AttitudeError(d.R_IB, R)) - zw.cwiseProduct(x.w_B - wd) - x.w_B.cross(wd) +
                            R.transpose() * d.R_IB * d.w_dot_B;
  EXPECT_LT((alpha_des - expected).norm(), 1e-12);
}

TEST(Baselines, IndiIdealLimitEigenvaluesAreTheCoupledPolynomialsRoots) {
  // INDI's outer loop feeds forward the reference only, like Mellinger–Kumar, so its ideal limit
  // (consistent measurement) has the same spectrum with k_R = J ω², k_Ω = 2 ζ ω J.
  const VehicleParams& v = Mambo();
  const FlatOutput ref = HoverAt(Vector3d(0.0, 0.0, -1.0), 0.0);
  const MatrixXd Jm = ClosedLoopJacobian([&](const State& x) { return IndiWithConsistentHistory({}, x, ref, nullptr); },
                                         StateAt(ref.p_I, Quaterniond::Identity()));
  ExpectSameSpectrum(Jm, CoupledSpectrum(GainsFor({}, v), v), 1e-5);
}

TEST(Baselines, IndiMotorModelIsTheFirstOrderLagAndItsFilterTustinsLowPass) {
  // GIVEN a 15 ms motor model, hovering, then a command step on rotor 1
  VehicleParams v = Mambo();
  v.motor_time_constant = 0.015;
  IndiController c({}, v);
  const FlatOutput ref = HoverAt(Vector3d(0.0, 0.0, -1.0), 0.0);
  const State x = StateAt(ref.p_I, Quaterniond::Identity());
  const double ts = 0.005;
  Allocation a;
  a.motor_cmd = Vector4d::Constant(236.0);
  c.Step(0.0, x, ref);
  c.Allocated(a);
  const double w0 = std::sqrt(v.command_to_speed_sq * 236.0), w1 = std::sqrt(v.command_to_speed_sq * 300.0);
  a.motor_cmd[0] = 300.0;
  for (int k = 1; k <= 4; ++k) {
    c.Step(k * ts, x, ref);
    c.Allocated(a);
  }
  c.Step(5 * ts, x, ref);
  // THEN after 4 periods at the new command ω̂1 = ω1 + (ω0 − ω1) e^{−4 Ts/τ} (exact discretisation)
  EXPECT_NEAR(c.rotor_speed_estimate()[0], w1 + (w0 - w1) * std::exp(-4 * ts / 0.015), 1e-9);
  EXPECT_NEAR(c.rotor_speed_estimate()[1], w0, 1e-9);
  // The filter: unit DC gain, poles at Tustin's images of ω(−ζ ± i√(1 − ζ²)).
  const LowPass2 f(20.0, 0.55, ts);
  EXPECT_NEAR((f.b0 + f.b1 + f.b2) / (1 + f.a1 + f.a2), 1.0, 1e-12);
  const cd s(-20 * 0.55, 20 * std::sqrt(1 - 0.55 * 0.55));
  const cd z = (1.0 + s * ts / 2.0) / (1.0 - s * ts / 2.0);
  EXPECT_LT(std::abs(z * z + f.a1 * z + f.a2), 1e-12);
}

}  // namespace
}  // namespace mambosim
