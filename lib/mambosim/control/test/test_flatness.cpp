// Differential-flatness trajectory generator (docs/design.md §5.2): the open-loop replay acceptance
// check, general yaw, the minimum-tilt option, and the degenerate cases.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include <mambosim/control/flatness.h>
#include <mambosim/math/so3.h>
#include <mambosim/trajectory/reference.h>

namespace mambosim {
namespace {

constexpr double kMass = 0.063;    // kg, the Mambo (docs/design.md §2)
constexpr double kGravity = 9.81;  // m/s²

// Fixed-step RK4 replay: dt = 1e-4 s over 10 s. The inputs are smooth in t and are evaluated at
// the RK4 stage times, so the global error is O(dt⁴) ≈ 1e-16 × (derivative bounds) — far below
// the tolerance; round-off over 1e5 steps stays near 1e-12 m.
constexpr double kReplayDt = 1e-4;     // s
constexpr double kReplayDuration = 10.0;  // s
// docs/design.md §5.2 acceptance: the replay reproduces p(t) to < 1e-6 m.
constexpr double kReplayTol = 1e-6;       // m
// The replayed attitude must match q_ref to the same order (rad); any error in (p, q, r) shows up
// in the attitude first.
constexpr double kReplayAttitudeTol = 1e-6;  // rad
// With r forced to 0 the replay must visibly fail: "≫ 1e-3 m" (brief), i.e. a sign or typo in the
// yaw-rate formula cannot hide inside integration noise.
constexpr double kDriftFloor = 1e-2;  // m
// Algebraic identities at hover, exact up to a few ulps.
constexpr double kAlgebraTol = 1e-12;

struct ReplayState {
  Vector3d p_I;
  Vector3d v_I;
  Vector4d q;  // (w, x, y, z) of q_IB
};

struct ReplayRate {
  Vector3d p_dot, v_dot;
  Vector4d q_dot;
};

Quaterniond ToQuat(const Vector4d& q) { return Quaterniond(q[0], q[1], q[2], q[3]); }

// Rigid-body equations driven by the flatness inputs (F_ref(t), w_ref(t)):
//   ṗ = v,  v̇ = g e3 − (F_ref/m) R_IB e3,  q̇ = ½ q ⊗ (0, w_ref).
ReplayRate ReplayDerivative(const Reference& ref, AttitudeMode mode, bool zero_yaw_rate, double t,
                            const ReplayState& s) {
  const FlatState fs = FlatToState(ref.Evaluate(t), kMass, kGravity, mode);
  Vector3d w_B = fs.w_B;
  if (zero_yaw_rate) w_B.z() = 0.0;  // the paper's Eq. 7
  const Quaterniond q = ToQuat(s.q);
  const Matrix3d R_IB = q.normalized().toRotationMatrix();
  ReplayRate d;
  d.p_dot = s.v_I;
  d.v_dot = kGravity * Vector3d::UnitZ() - (fs.thrust / kMass) * (R_IB * Vector3d::UnitZ());
  const Quaterniond qd = q * Quaterniond(0.0, w_B.x(), w_B.y(), w_B.z());
  d.q_dot = 0.5 * Vector4d(qd.w(), qd.x(), qd.y(), qd.z());
  return d;
}

ReplayState Advance(const ReplayState& s, const ReplayRate& d, double h) {
  return {s.p_I + h * d.p_dot, s.v_I + h * d.v_dot, s.q + h * d.q_dot};
}

struct ReplayResult {
  double max_position_error = 0.0;  // m, over the whole replay
  double max_attitude_error = 0.0;  // rad
};

ReplayResult Replay(const Reference& ref, AttitudeMode mode, bool zero_yaw_rate) {
  const FlatState s0 = FlatToState(ref.Evaluate(0.0), kMass, kGravity, mode);
  ReplayState s{s0.p_I, s0.v_I, Vector4d(s0.q_IB.w(), s0.q_IB.x(), s0.q_IB.y(), s0.q_IB.z())};
  ReplayResult r;
  const int steps = static_cast<int>(std::lround(kReplayDuration / kReplayDt));
  for (int k = 0; k < steps; ++k) {
    const double t = k * kReplayDt, h = kReplayDt;
    const ReplayRate k1 = ReplayDerivative(ref, mode, zero_yaw_rate, t, s);
    const ReplayRate k2 = ReplayDerivative(ref, mode, zero_yaw_rate, t + h / 2, Advance(s, k1, h / 2));
    const ReplayRate k3 = ReplayDerivative(ref, mode, zero_yaw_rate, t + h / 2, Advance(s, k2, h / 2));
    const ReplayRate k4 = ReplayDerivative(ref, mode, zero_yaw_rate, t + h, Advance(s, k3, h));
    s.p_I += h / 6 * (k1.p_dot + 2 * k2.p_dot + 2 * k3.p_dot + k4.p_dot);
    s.v_I += h / 6 * (k1.v_dot + 2 * k2.v_dot + 2 * k3.v_dot + k4.v_dot);
    s.q += h / 6 * (k1.q_dot + 2 * k2.q_dot + 2 * k3.q_dot + k4.q_dot);
    s.q.normalize();
    const FlatState ref_state = FlatToState(ref.Evaluate(t + h), kMass, kGravity, mode);
    r.max_position_error = std::max(r.max_position_error, (s.p_I - ref_state.p_I).norm());
    r.max_attitude_error =
        std::max(r.max_attitude_error, Minus(ToQuat(s.q), ref_state.q_IB).norm());
  }
  return r;
}

// The paper's benchmark lemniscate (docs/design.md §4).
LemniscateReference PaperLemniscate(double yaw = 0.0) {
  LemniscateParams p;
  p.center_I = Vector3d(0.0, 0.0, -1.0);
  p.amplitude = 1.5;
  p.frequency = 0.5;
  p.z_amplitude = 0.3;
  p.z_frequency = 0.6;
  p.yaw = yaw;
  return LemniscateReference(p);
}

TEST(FlatnessReplay, LemniscateReproducesPositionAndAttitude) {
  // GIVEN the paper's lemniscate and the heading attitude (ψ = 0)
  const LemniscateReference ref = PaperLemniscate();
  // WHEN the rigid body is integrated open loop with (F_ref, w_ref) from x_ref(0)
  const ReplayResult r = Replay(ref, AttitudeMode::kHeading, /*zero_yaw_rate=*/false);
  // THEN it stays on the reference position and attitude
  EXPECT_LT(r.max_position_error, kReplayTol);
  EXPECT_LT(r.max_attitude_error, kReplayAttitudeTol);
  RecordProperty("max_position_error_m", std::to_string(r.max_position_error));
}

TEST(FlatnessReplay, ZeroYawRateOfPaperEq7Drifts) {
  // GIVEN the same lemniscate, but the paper's r = 0 (Eq. 7) instead of the heading yaw rate.
  // At ψ = 0 the true r = q (y_c·z_B)/(y_c·y_b) is only a product of pitch rate and roll tilt,
  // so the drift is centimetres; metres need ψ̇ ≠ 0 (docs/design.md §5.2).
  const LemniscateReference ref = PaperLemniscate();
  // WHEN it is replayed open loop
  const ReplayResult r = Replay(ref, AttitudeMode::kHeading, /*zero_yaw_rate=*/true);
  // THEN the position drifts by far more than integration error (measured: 2.2 cm)
  EXPECT_GT(r.max_position_error, kDriftFloor);
  RecordProperty("max_position_error_m", std::to_string(r.max_position_error));
  std::printf("[ info     ] lemniscate replay with r = 0 drifts %.4g m, attitude %.4g rad\n",
              r.max_position_error, r.max_attitude_error);

  // AND on a yawing circle (ψ̇ = 0.4 rad/s) the same mistake loses the trajectory by metres
  CircleParams p;
  p.frequency = 1.0;
  p.yaw_rate = 0.4;
  const ReplayResult rc = Replay(CircleReference(p), AttitudeMode::kHeading, true);
  constexpr double kYawingDriftFloor = 1.0;  // m
  EXPECT_GT(rc.max_position_error, kYawingDriftFloor);
  std::printf("[ info     ] yawing-circle replay with r = 0 drifts %.4g m\n", rc.max_position_error);
}

TEST(FlatnessReplay, CircleWithYawRateReproducesPosition) {
  // GIVEN a circle flown while yawing at a constant rate (nonzero ψ and ψ̇)
  CircleParams p;
  p.center_I = Vector3d(0.5, -0.5, -1.2);
  p.radius = 1.0;
  p.frequency = 1.0;
  p.phase = 0.3;
  p.yaw = 0.7;
  p.yaw_rate = 0.4;
  const CircleReference ref(p);
  // WHEN replayed open loop
  const ReplayResult r = Replay(ref, AttitudeMode::kHeading, /*zero_yaw_rate=*/false);
  // THEN it reproduces the reference
  EXPECT_LT(r.max_position_error, kReplayTol);
  EXPECT_LT(r.max_attitude_error, kReplayAttitudeTol);
}

TEST(FlatnessReplay, AggressiveLemniscateWithHeadingReproducesPosition) {
  // GIVEN the aggressive lemniscate (ω = 1 rad/s, ~18° tilt) with a constant heading of 1.2 rad
  LemniscateParams p;
  p.frequency = 1.0;
  p.yaw = 1.2;
  const LemniscateReference ref(p);
  // WHEN replayed open loop  THEN it reproduces the reference
  const ReplayResult r = Replay(ref, AttitudeMode::kHeading, /*zero_yaw_rate=*/false);
  EXPECT_LT(r.max_position_error, kReplayTol);
  EXPECT_LT(r.max_attitude_error, kReplayAttitudeTol);
}

TEST(FlatnessReplay, MinimumTiltModeReproducesPosition) {
  // GIVEN the paper's zero-yaw minimum-tilt attitude option
  const LemniscateReference ref = PaperLemniscate();
  // WHEN replayed open loop  THEN it reproduces the reference
  const ReplayResult r = Replay(ref, AttitudeMode::kMinimumTilt, /*zero_yaw_rate=*/false);
  EXPECT_LT(r.max_position_error, kReplayTol);
  EXPECT_LT(r.max_attitude_error, kReplayAttitudeTol);
}

TEST(Flatness, MinimumTiltAttitudeHasNoTwistAboutE3) {
  // The minimum-tilt attitude is Exp(θ n) with n ⟂ e3: its quaternion has a zero z component,
  // and it maps e3 onto the thrust direction z_B = ā/‖ā‖.
  const LemniscateReference ref = PaperLemniscate();
  for (double t = 0.0; t < 10.0; t += 0.37) {
    const FlatOutput f = ref.Evaluate(t);
    const FlatState s = FlatToState(f, kMass, kGravity, AttitudeMode::kMinimumTilt);
    const Vector3d a_bar = kGravity * Vector3d::UnitZ() - f.a_I;
    EXPECT_NEAR(s.q_IB.z(), 0.0, kAlgebraTol) << "t = " << t;
    EXPECT_NEAR((s.q_IB * Vector3d::UnitZ() - a_bar.normalized()).norm(), 0.0, kAlgebraTol);
    EXPECT_NEAR(s.thrust, kMass * a_bar.norm(), kAlgebraTol);
  }
}

TEST(Flatness, HeadingAttitudeHasReferenceYawAndRatesMatchAttitudeDerivative) {
  // GIVEN a yawing circle
  CircleParams p;
  p.frequency = 1.2;
  p.yaw = -2.5;
  p.yaw_rate = 0.8;
  const CircleReference ref(p);
  // Central difference of q_ref over ±h: truncation (h²/6)|ẅ| ~ 1e-8 rad/s for these rates,
  // round-off 1e-16/h ~ 1e-11.
  constexpr double h = 1e-4;
  constexpr double kRateFdTol = 1e-7;  // rad/s
  for (double t = 0.1; t < 6.0; t += 0.29) {
    const FlatOutput f = ref.Evaluate(t);
    const FlatState s = FlatToState(f, kMass, kGravity, AttitudeMode::kHeading);
    // THEN the ZYX yaw of q_ref is the reference yaw
    EXPECT_NEAR(WrapAngle(EulerZyxFromQuaternion(s.q_IB).z() - f.yaw), 0.0, kAlgebraTol);
    // AND w_ref is the body rate of q_ref: w_B = Log(q(t−h)* ⊗ q(t+h)) / 2h
    const Quaterniond q_minus = FlatToState(ref.Evaluate(t - h), kMass, kGravity).q_IB;
    const Quaterniond q_plus = FlatToState(ref.Evaluate(t + h), kMass, kGravity).q_IB;
    const Vector3d w_fd = Minus(q_plus, q_minus) / (2 * h);
    EXPECT_LT((s.w_B - w_fd).norm(), kRateFdTol) << "t = " << t;
    EXPECT_GT(std::abs(s.w_B.z()), 0.1);  // the yaw rate really is exercised
  }
}

TEST(Flatness, HoverGivesLevelAttitudeWeightAndZeroRates) {
  // GIVEN a hover with heading ψ
  for (const double yaw : {0.0, 0.9, -2.8}) {
    FlatOutput f;
    f.p_I = Vector3d(1.0, 2.0, -1.5);
    f.yaw = yaw;
    for (const AttitudeMode mode : {AttitudeMode::kHeading, AttitudeMode::kMinimumTilt}) {
      const FlatState s = FlatToState(f, kMass, kGravity, mode);
      // THEN thrust balances weight, the body rates and body velocity vanish
      EXPECT_NEAR(s.thrust, kMass * kGravity, kAlgebraTol);
      EXPECT_NEAR(s.w_B.norm(), 0.0, kAlgebraTol);
      EXPECT_NEAR(s.v_B.norm(), 0.0, kAlgebraTol);
      // AND the attitude is level: R_z(ψ) with heading, identity with minimum tilt
      const Quaterniond expected = mode == AttitudeMode::kHeading
                                       ? Quaterniond(Eigen::AngleAxisd(yaw, Vector3d::UnitZ()))
                                       : Quaterniond::Identity();
      EXPECT_NEAR(Minus(s.q_IB, expected).norm(), 0.0, kAlgebraTol);
    }
  }
}

TEST(Flatness, AngularAccelerationAtTheStartIsTheRightSidedDerivative) {
  // GIVEN two yawing circles where the second is the first shifted by t1: ref2(t) = ref1(t + t1)
  // for t ≥ 0, but ref2 holds its t = 0 value for t < 0 (reference.h)
  CircleParams p1;
  p1.frequency = 1.0;
  p1.yaw = 0.2;
  p1.yaw_rate = 0.5;
  const double t1 = 0.7;
  CircleParams p2 = p1;
  p2.phase = p1.phase + p1.frequency * t1;
  p2.yaw = p1.yaw + p1.yaw_rate * t1;
  const CircleReference ref1(p1), ref2(p2);
  // WHEN the angular acceleration is taken at ref2's start and at ref1's interior time t1
  const Vector3d at_start = FlatAngularAcceleration(ref2, 0.0, kMass, kGravity);
  const Vector3d interior = FlatAngularAcceleration(ref1, t1, kMass, kGravity);
  // THEN they agree: both stencils are O(h²) with h = 1e-5 s (truncation ~1e-11 rad/s²), with
  // round-off ε|w|/h ~ 1e-11 rad/s². A central difference straddling t = 0 would return half the
  // value, an error of ~0.03 rad/s² here.
  constexpr double kAngularAccelTol = 1e-7;  // rad/s²
  EXPECT_GT(interior.norm(), 0.01);
  EXPECT_LT((at_start - interior).norm(), kAngularAccelTol)
      << "start " << at_start.transpose() << " interior " << interior.transpose();
}

TEST(Flatness, FreeFallThrows) {
  // GIVEN a commanded acceleration equal to gravity: no thrust direction exists
  FlatOutput f;
  f.a_I = kGravity * Vector3d::UnitZ();
  // THEN both attitude modes reject it
  EXPECT_THROW(FlatToState(f, kMass, kGravity, AttitudeMode::kHeading), FlatnessError);
  EXPECT_THROW(FlatToState(f, kMass, kGravity, AttitudeMode::kMinimumTilt), FlatnessError);
  // AND so does a specific thrust just under the threshold
  f.a_I.x() = 0.5 * kMinSpecificThrust;
  EXPECT_THROW(FlatToState(f, kMass, kGravity), FlatnessError);
}

}  // namespace
}  // namespace mambosim
