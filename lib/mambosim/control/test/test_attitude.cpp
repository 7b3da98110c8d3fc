// Quaternion PD attitude controller (paper Eqs 31–32 corrected, docs/design.md §5.2): sign
// invariance, the short way round from large errors, the error convention, and the documented
// settling time of the Mambo gains.

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include <mambosim/control/attitude.h>
#include <mambosim/math/so3.h>

namespace mambosim {
namespace {

// The Mambo inertia (docs/design.md §2).
const Matrix3d kInertia = Vector3d(5.82857e-5, 7.16914e-5, 1.0e-4).asDiagonal();
constexpr double kAlgebraTol = 1e-12;  // round-off of O(1e-2) torques and O(1) quaternions

// Closed-loop attitude dynamics, integrated with RK4 at a step well below the 1/ω_n = 50 ms time
// scale (truncation ~ (ω_n dt)⁴ ≈ 1e-11 relative).
constexpr double kSimDt = 1e-4;  // s

using TorqueLaw =
    std::function<Vector3d(const Quaterniond& q_IB, const Vector3d& w_B)>;

struct AttitudeSample {
  double t;
  Quaterniond q_IB;
  Vector3d w_B;
};

// J ẇ = τ − w × J w,  q̇ = ½ q ⊗ (0, w); the torque law is evaluated at every RK4 stage.
std::vector<AttitudeSample> Simulate(const TorqueLaw& law, const Quaterniond& q0, double duration) {
  const Matrix3d J_inv = kInertia.inverse();
  struct Rate {
    Vector4d q_dot;
    Vector3d w_dot;
  };
  auto deriv = [&](const Vector4d& q, const Vector3d& w) {
    const Quaterniond qq(q[0], q[1], q[2], q[3]);
    const Vector3d tau = law(qq.normalized(), w);
    const Quaterniond qd = qq * Quaterniond(0.0, w.x(), w.y(), w.z());
    return Rate{0.5 * Vector4d(qd.w(), qd.x(), qd.y(), qd.z()),
                J_inv * (tau - w.cross(kInertia * w))};
  };
  Vector4d q(q0.w(), q0.x(), q0.y(), q0.z());
  Vector3d w = Vector3d::Zero();
  std::vector<AttitudeSample> out;
  const int steps = static_cast<int>(std::lround(duration / kSimDt));
  out.reserve(steps + 1);
  out.push_back({0.0, q0, w});
  for (int k = 0; k < steps; ++k) {
    const double h = kSimDt;
    const Rate k1 = deriv(q, w);
    const Rate k2 = deriv(q + h / 2 * k1.q_dot, w + h / 2 * k1.w_dot);
    const Rate k3 = deriv(q + h / 2 * k2.q_dot, w + h / 2 * k2.w_dot);
    const Rate k4 = deriv(q + h * k3.q_dot, w + h * k3.w_dot);
    q += h / 6 * (k1.q_dot + 2 * k2.q_dot + 2 * k3.q_dot + k4.q_dot);
    w += h / 6 * (k1.w_dot + 2 * k2.w_dot + 2 * k3.w_dot + k4.w_dot);
    q.normalize();
    out.push_back({(k + 1) * h, Quaterniond(q[0], q[1], q[2], q[3]), w});
  }
  return out;
}

TorqueLaw Regulate(const AttitudeController& c, const Quaterniond& q_target) {
  return [&c, q_target](const Quaterniond& q, const Vector3d& w) {
    return c.Torque(q, w, q_target, Vector3d::Zero());
  };
}

TEST(AttitudeGains, DefaultsAreTheDocumentedMamboDesign) {
  // K_P = 2 J ω_n², K_D = 2 ζ ω_n J with ω_n = (20, 20, 8) rad/s, ζ = 0.8 (attitude.h).
  const AttitudeGains defaults;
  const AttitudeGains designed =
      AttitudeGainsFromBandwidth(kInertia, Vector3d(20.0, 20.0, 8.0), 0.8);
  EXPECT_LT((defaults.k_p - designed.k_p).cwiseAbs().maxCoeff(), kAlgebraTol);
  EXPECT_LT((defaults.k_d - designed.k_d).cwiseAbs().maxCoeff(), kAlgebraTol);
}

TEST(AttitudeController, SignFlippedQuaternionsGiveTheSameTorque) {
  // GIVEN random attitudes, targets, rates (fixed seed)
  const AttitudeController c(AttitudeGains{}, kInertia);
  std::mt19937 rng(11);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int trial = 0; trial < 100; ++trial) {
    const Quaterniond q(Vector4d(n(rng), n(rng), n(rng), n(rng)).normalized());
    const Quaterniond q_t(Vector4d(n(rng), n(rng), n(rng), n(rng)).normalized());
    const Vector3d w(n(rng), n(rng), n(rng)), w_cmd(n(rng), n(rng), n(rng));
    const Quaterniond q_neg(-q.w(), -q.x(), -q.y(), -q.z());
    const Quaterniond q_t_neg(-q_t.w(), -q_t.x(), -q_t.y(), -q_t.z());
    // THEN q vs −q (and target vs −target) command the same torque
    const Vector3d tau = c.Torque(q, w, q_t, w_cmd);
    EXPECT_LT((c.Torque(q_neg, w, q_t, w_cmd) - tau).norm(), kAlgebraTol);
    EXPECT_LT((c.Torque(q, w, q_t_neg, w_cmd) - tau).norm(), kAlgebraTol);
  }
}

TEST(AttitudeController, SmallErrorIsMeasuredInTheBodyFrameOfTheTarget) {
  // GIVEN a tilted, yawed target and an attitude rotated from it by a small body-frame δθ
  const AttitudeController c(AttitudeGains{}, kInertia);
  const Quaterniond q_t = QuaternionFromEulerZyx(0.4, -0.3, 1.2);
  const Vector3d dtheta(1e-3, -2e-3, 1.5e-3);
  const Quaterniond q = q_t * Exp(dtheta);
  // WHEN the torque is computed at zero rate error
  const Vector3d tau = c.Torque(q, Vector3d::Zero(), q_t, Vector3d::Zero());
  // THEN τ = −K_P δθ/2 per body axis (q_e = q_target* ⊗ q); the paper's q_target ⊗ q would mix in
  // the target attitude itself. The cubic remainder of sin(|δθ|/2) is ~K_P |δθ|³/48 ≈ 1e-11.
  constexpr double kSmallAngleTol = 1e-10;  // N·m
  EXPECT_LT((tau + AttitudeGains{}.k_p.cwiseProduct(dtheta / 2)).norm(), kSmallAngleTol);
}

TEST(AttitudeController, RateErrorAndFeedForward) {
  AttitudeGains g;
  g.gyroscopic_feedforward = true;
  const AttitudeController c(g, kInertia);
  const Quaterniond q = QuaternionFromEulerZyx(0.1, 0.2, 0.3);
  const Vector3d w(1.0, -2.0, 3.0), w_cmd(0.5, 0.5, 0.5);
  // On the target attitude only the rate term and the gyroscopic feed-forward remain.
  const Vector3d expected = -g.k_d.cwiseProduct(w - w_cmd) + w.cross(kInertia * w);
  EXPECT_LT((c.Torque(q, w, q, w_cmd) - expected).norm(), kAlgebraTol);
}

TEST(AttitudeClosedLoop, ConvergesToATiltedYawedTarget) {
  // GIVEN level flight and a target 29° roll, −23° pitch, 57° yaw away
  const AttitudeController c(AttitudeGains{}, kInertia);
  const Quaterniond q_t = QuaternionFromEulerZyx(0.5, -0.4, 1.0);
  // WHEN the loop runs for 3 s (≥ 6 yaw settling times)
  const auto traj = Simulate(Regulate(c, q_t), Quaterniond::Identity(), 3.0);
  // THEN it sits on the target (the paper's q_e = q_target ⊗ q would settle on q_target*)
  constexpr double kFinalTol = 1e-4;  // rad; e^(−ζ ω_n t) at ω_n = 8 rad/s, t = 3 s ≈ 5e-9
  EXPECT_LT(Minus(traj.back().q_IB, q_t).norm(), kFinalTol);
}

// Rotation angle between q and the identity target, in [0, π].
double Angle(const Quaterniond& q) { return Minus(q, Quaterniond::Identity()).norm(); }

TEST(AttitudeClosedLoop, LargeErrorsRotateTheShortWayAndNeverUnwind) {
  const AttitudeController c(AttitudeGains{}, kInertia);
  constexpr double kTheta0 = 170.0 * M_PI / 180.0;
  // A small rise of the angle would be a numerical wobble; unwinding would pass through π.
  constexpr double kAngleRiseTol = 1e-9;  // rad
  constexpr double kFinalTol = 1e-3;      // rad, after 4 s (≥ 8 yaw settling times)
  for (const Vector3d& axis :
       {Vector3d(1.0, 0.0, 0.0), Vector3d(0.0, 0.0, 1.0), Vector3d(1.0, -2.0, 0.5).normalized()}) {
    // GIVEN a 170° error, represented by q0 and by −q0 (the same attitude)
    const Quaterniond q0 = Exp(kTheta0 * axis);
    const Quaterniond q0_neg(-q0.w(), -q0.x(), -q0.y(), -q0.z());
    for (const Quaterniond& start : {q0, q0_neg}) {
      // WHEN the closed loop regulates to the identity
      const auto traj = Simulate(Regulate(c, Quaterniond::Identity()), start, 4.0);
      // THEN the error angle never grows (it does not go through 180°) and reaches zero
      double max_angle = 0.0;
      for (const auto& s : traj) max_angle = std::max(max_angle, Angle(s.q_IB));
      EXPECT_LE(max_angle, kTheta0 + kAngleRiseTol) << "axis " << axis.transpose();
      EXPECT_LT(Angle(traj.back().q_IB), kFinalTol) << "axis " << axis.transpose();
    }
  }
}

TEST(AttitudeClosedLoop, WithoutSignumTheLoopUnwindsThroughHalfATurn) {
  // The contrast that shows the previous test can fail: dropping sgn(q_e,w), the −q0
  // representation of a 170° error is driven the long way, through 180°.
  const AttitudeGains g;
  const Vector3d axis(1.0, 0.0, 0.0);
  const Quaterniond q0 = Exp(170.0 * M_PI / 180.0 * axis);
  const Quaterniond q0_neg(-q0.w(), -q0.x(), -q0.y(), -q0.z());
  const TorqueLaw no_sgn = [&g](const Quaterniond& q, const Vector3d& w) {
    return Vector3d(-g.k_p.cwiseProduct(q.vec()) - g.k_d.cwiseProduct(w));
  };
  const auto traj = Simulate(no_sgn, q0_neg, 2.0);
  double max_angle = 0.0;
  for (const auto& s : traj) max_angle = std::max(max_angle, Angle(s.q_IB));
  constexpr double kNearHalfTurn = 179.0 * M_PI / 180.0;
  EXPECT_GT(max_angle, kNearHalfTurn);
}

TEST(AttitudeClosedLoop, GainsGiveTheDocumentedSettlingTime) {
  // Linear second-order loop at ζ = 0.8 from an offset at rest: |θ(t)| ≤ 2 % θ0 for all
  // t ≥ t_s = 3.756/ω_n (exact for ζ = 0.8; attitude.h): 0.188 s roll/pitch, 0.469 s yaw.
  const AttitudeController c(AttitudeGains{}, kInertia);
  const Vector3d natural_frequency(20.0, 20.0, 8.0);  // rad/s, attitude.h
  constexpr double kSettlingTimeOmega = 3.75584;      // t_s ω_n at ζ = 0.8, 2 % band
  // A 5° step keeps sin(θ/2) within 3e-4 of θ/2, and the sample spacing is 1e-4 s: 1 % of t_s
  // covers both (the 1.5 % overshoot stays inside the 2 % band, so t_s is continuous in the gains).
  constexpr double kSettlingRelTol = 0.01;
  constexpr double kTheta0 = 5.0 * M_PI / 180.0;
  for (int axis = 0; axis < 3; ++axis) {
    // GIVEN a 5° offset about one principal axis
    const Quaterniond q0 = Exp(kTheta0 * Vector3d::Unit(axis));
    // WHEN regulated to the identity
    const auto traj = Simulate(Regulate(c, Quaterniond::Identity()), q0, 1.5);
    double settling = 0.0;
    for (const auto& s : traj) {
      if (Angle(s.q_IB) > 0.02 * kTheta0) settling = s.t;
    }
    // THEN the 2 % settling time is the documented one
    const double expected = kSettlingTimeOmega / natural_frequency[axis];
    EXPECT_NEAR(settling, expected, kSettlingRelTol * expected) << "axis " << axis;
  }
}

}  // namespace
}  // namespace mambosim
