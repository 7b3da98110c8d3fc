// The Reference contract (trajectory/reference.h) over every implementation in this module: the
// flat outputs' derivatives are the exact time derivatives of the level below (TG-ELQR needs jerk
// and snap exactly), checked against central differences, built without YAML.
#include <cmath>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <mambosim/trajectory/min_snap.h>
#include <mambosim/trajectory/reference.h>
#include <mambosim/trajectory/takeoff.h>

namespace mambosim {
namespace {

struct Case {
  std::string name;
  std::function<std::shared_ptr<const Reference>()> make;
  double end;                  // s, the last instant checked
  std::vector<double> avoid;   // s, instants where a derivative may jump (a step, a joint)
};

LemniscateReference::Params Aggressive() {
  LemniscateReference::Params p;
  p.amplitude = 2.0;
  p.frequency = 1.2;
  p.z_amplitude = 0.4;
  p.z_frequency = 1.5;
  p.yaw = 0.7;
  return p;
}

CircleReference::Params YawingCircle() {
  CircleReference::Params p;
  p.radius = 1.5;
  p.frequency = -0.8;
  p.phase = 0.4;
  p.yaw = -1.0;
  p.yaw_rate = 0.6;
  return p;
}

WaypointParams Mission() {
  WaypointParams w;
  w.waypoints_I = {Vector3d(0, 0, -1), Vector3d(1, 0.5, -1.5), Vector3d(2, -0.5, -1.2), Vector3d(0.5, -1, -1)};
  w.yaw = {0.0, 1.0, 2.5, -2.8};  // the last turn takes the shorter way, through ±π
  return w;
}

constexpr double kRise = 3.0;  // s, the take-off segment

std::vector<Case> Cases() {
  std::vector<Case> c;
  c.push_back({"hover", [] { return std::make_shared<HoverReference>(Vector3d(0.3, -0.2, -1.0), 0.4); }, 5.0, {}});
  c.push_back({"step",
               [] {
                 return std::make_shared<StepReference>(Vector3d(0, 0, -1), 0.1, Vector3d(0.5, -0.2, 0.3), 0.5, 2.0);
               },
               5.0,
               {2.0}});
  c.push_back({"lemniscate (paper)", [] { return std::make_shared<LemniscateReference>(LemniscateReference::Params{}); },
               25.0, {}});
  c.push_back({"lemniscate (aggressive)", [] { return std::make_shared<LemniscateReference>(Aggressive()); }, 10.0, {}});
  c.push_back({"circle (yawing)", [] { return std::make_shared<CircleReference>(YawingCircle()); }, 10.0, {}});
  const WaypointParams mission = Mission();
  const double mission_end = WaypointReference(mission).ArrivalTimes().back();
  c.push_back({"waypoints", [mission] { return std::make_shared<WaypointReference>(mission); }, mission_end,
               {mission_end}});
  WaypointParams pinned = mission;
  pinned.free_end_snap = false;
  c.push_back({"waypoints (end snap 0)", [pinned] { return std::make_shared<WaypointReference>(pinned); }, mission_end,
               {}});
  // The take-off's snap may jump at the joint (takeoff.h); everything below it is continuous.
  c.push_back({"takeoff + lemniscate",
               [] {
                 auto flight = std::make_shared<const LemniscateReference>(LemniscateReference::Params{});
                 return std::make_shared<TakeoffReference>(flight, Vector3d(0, 0, -0.02), kRise);
               },
               kRise + 6.0,
               {kRise}});
  return c;
}

// Central differences with h = 1e-4 s: truncation h²/6 · |next derivative| ≲ 1e-7 for derivatives
// of order 10–1000 (the aggressive lemniscate's snap is ~40 m/s⁴, its next ~50), round-off
// ε |f| / h ≈ 1e-10 for |f| ≲ 100. A wrong derivative (a sign, a factor, a missing term) is off
// by its own size, orders above this.
constexpr double kH = 1e-4;
double Tol(double scale) { return 1e-6 * (1.0 + scale); }

TEST(ReferenceContract, EveryDerivativeIsTheCentralDifferenceOfTheOneBelow) {
  for (const Case& c : Cases()) {
    SCOPED_TRACE(c.name);
    const std::shared_ptr<const Reference> ref = c.make();
    constexpr int kSamples = 97;  // not a divisor of any period or knot spacing here
    for (int i = 0; i <= kSamples; ++i) {
      const double t = kH + (c.end - 2 * kH) * i / kSamples;
      bool near_jump = false;
      for (const double a : c.avoid) near_jump = near_jump || std::abs(t - a) < 2 * kH;
      if (near_jump) continue;
      const FlatOutput f = ref->Evaluate(t), fp = ref->Evaluate(t + kH), fm = ref->Evaluate(t - kH);
      const auto d = [](const Vector3d& up, const Vector3d& down) { return Vector3d((up - down) / (2 * kH)); };
      EXPECT_LT((d(fp.p_I, fm.p_I) - f.v_I).norm(), Tol(f.v_I.norm())) << "v at t = " << t;
      EXPECT_LT((d(fp.v_I, fm.v_I) - f.a_I).norm(), Tol(f.a_I.norm())) << "a at t = " << t;
      EXPECT_LT((d(fp.a_I, fm.a_I) - f.j_I).norm(), Tol(f.j_I.norm())) << "j at t = " << t;
      EXPECT_LT((d(fp.j_I, fm.j_I) - f.s_I).norm(), Tol(f.s_I.norm())) << "s at t = " << t;
      EXPECT_NEAR((fp.yaw - fm.yaw) / (2 * kH), f.yaw_rate, Tol(std::abs(f.yaw_rate))) << "yaw rate at t = " << t;
      EXPECT_NEAR((fp.yaw_rate - fm.yaw_rate) / (2 * kH), f.yaw_accel, Tol(std::abs(f.yaw_accel)))
          << "yaw acceleration at t = " << t;
    }
  }
}

TEST(ReferenceContract, BeforeTheStartEveryReferenceHoldsItsValueAtZero) {
  // Reference::Evaluate: t before 0 holds the boundary value (the engine's delay line and the
  // initial state evaluate at and before 0).
  for (const Case& c : Cases()) {
    SCOPED_TRACE(c.name);
    const std::shared_ptr<const Reference> ref = c.make();
    const FlatOutput at0 = ref->Evaluate(0.0), before = ref->Evaluate(-0.5);
    EXPECT_LT((before.p_I - at0.p_I).norm(), 1e-12);
    EXPECT_FALSE(ref->Name().empty());
  }
}

}  // namespace
}  // namespace mambosim
