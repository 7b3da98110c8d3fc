// Exp/Log and ⊕/⊖ on unit quaternions: round trips, double cover, small angles (docs/design.md §1, §10).
#include <random>

#include <gtest/gtest.h>

#include <mambosim/math/so3.h>

namespace mambosim {
namespace {

// Exp/Log are a few dozen flops: round-off only.
constexpr double kAlgebraTol = 1e-12;

Vector3d RandomVector(std::mt19937_64& rng, double scale) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  return scale * Vector3d(u(rng), u(rng), u(rng));
}

Quaterniond RandomQuaternion(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized();
}

TEST(So3, ExpLogRoundTripRandomAndTiny) {
  std::mt19937_64 rng(42);
  for (double scale : {3.0, 1.0, 1e-2, 1e-5, 1e-9, 1e-15}) {
    for (int i = 0; i < 200; ++i) {
      Vector3d theta = RandomVector(rng, scale);
      if (theta.norm() >= M_PI) theta *= 0.99 * M_PI / theta.norm();
      const Vector3d back = Log(Exp(theta));
      EXPECT_LT((back - theta).norm(), kAlgebraTol * std::max(1.0, theta.norm())) << "scale " << scale;
      EXPECT_NEAR(Exp(theta).norm(), 1.0, kAlgebraTol);
    }
  }
}

TEST(So3, LogExpRoundTripAndDoubleCover) {
  std::mt19937_64 rng(7);
  for (int i = 0; i < 500; ++i) {
    const Quaterniond q = RandomQuaternion(rng);
    const Quaterniond neg(-q.w(), -q.x(), -q.y(), -q.z());
    // q and −q are the same rotation: the same Log.
    EXPECT_LT((Log(q) - Log(neg)).norm(), kAlgebraTol);
    EXPECT_LE(Log(q).norm(), M_PI + kAlgebraTol);
    const Quaterniond back = Exp(Log(q));
    EXPECT_LT(back.angularDistance(q), 1e-7);  // angularDistance uses acos: ~sqrt(eps)
    EXPECT_LT((back.toRotationMatrix() - q.toRotationMatrix()).norm(), kAlgebraTol);
  }
}

TEST(So3, SmallAngleBranchesAreContinuous) {
  // Either side of the Taylor switch the functions agree to round-off.
  const Vector3d axis = Vector3d(1.0, -2.0, 0.5).normalized();
  for (double a : {0.99e-4, 1.01e-4}) {
    const Quaterniond q = Exp(a * axis);
    EXPECT_NEAR(q.w(), std::cos(a / 2), 1e-16);
    EXPECT_LT((q.vec() - std::sin(a / 2) * axis).norm(), 1e-18);
    EXPECT_LT((Log(q) - a * axis).norm(), 1e-18);
  }
  EXPECT_EQ(Log(Quaterniond::Identity()), Vector3d::Zero());
  EXPECT_TRUE(Exp(Vector3d::Zero()).isApprox(Quaterniond::Identity()));
}

TEST(So3, PlusThenMinusReturnsTheIncrement) {
  std::mt19937_64 rng(11);
  for (int i = 0; i < 500; ++i) {
    const Quaterniond q = RandomQuaternion(rng);
    Vector3d d = RandomVector(rng, i % 2 ? 2.0 : 1e-6);
    const Quaterniond p = Plus(q, d);
    EXPECT_LT((Minus(p, q) - d).norm(), kAlgebraTol);
    // ⊕ is a right (body-frame) perturbation: q ⊕ d = q ⊗ Exp(d).
    EXPECT_LT((p.coeffs() - (q * Exp(d)).coeffs()).norm(), kAlgebraTol);
    // Sign of either argument does not matter.
    const Quaterniond neg_p(-p.w(), -p.x(), -p.y(), -p.z());
    EXPECT_LT((Minus(neg_p, q) - d).norm(), kAlgebraTol);
  }
}

TEST(So3, SkewIsTheCrossProduct) {
  std::mt19937_64 rng(3);
  for (int i = 0; i < 100; ++i) {
    const Vector3d a = RandomVector(rng, 5.0), b = RandomVector(rng, 5.0);
    EXPECT_LT((Skew(a) * b - a.cross(b)).norm(), kAlgebraTol);
  }
}

TEST(So3, EulerZyxRoundTripAndConvention) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 300; ++i) {
    const double roll = 3.0 * u(rng), pitch = 1.5 * u(rng), yaw = 3.0 * u(rng);
    const Vector3d e = EulerZyxFromQuaternion(QuaternionFromEulerZyx(roll, pitch, yaw));
    EXPECT_NEAR(e.x(), roll, 1e-9);
    EXPECT_NEAR(e.y(), pitch, 1e-9);
    EXPECT_NEAR(e.z(), yaw, 1e-9);
  }
  // Positive pitch (nose up in FRD/NED) tilts the body x axis up, i.e. toward −z of I.
  const Vector3d x_b = QuaternionFromEulerZyx(0, 0.3, 0) * Vector3d::UnitX();
  EXPECT_LT(x_b.z(), 0.0);
}

TEST(So3, WrapAngle) {
  EXPECT_NEAR(WrapAngle(3 * M_PI / 2), -M_PI / 2, kAlgebraTol);
  EXPECT_NEAR(WrapAngle(-3 * M_PI / 2), M_PI / 2, kAlgebraTol);
  EXPECT_NEAR(WrapAngle(0.25), 0.25, kAlgebraTol);
  EXPECT_NEAR(WrapAngle(7 * M_PI), -M_PI, kAlgebraTol);
}

}  // namespace
}  // namespace mambosim
