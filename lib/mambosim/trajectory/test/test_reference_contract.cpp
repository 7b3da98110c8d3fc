// The Reference contract (trajectory/reference.h) over every registered reference type
// (trajectory/reference_types.h) and the take-off segment: the flat outputs' derivatives are the
// exact time derivatives of the level below (TG-ELQR needs jerk and snap exactly), checked against
// central differences on references built in code, by the registry's makers; and each type's
// parameters round-trip through resolved.yaml (every member declared by its visit). A type
// registered without a case here fails the first test: the contract covers every registration.
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <mambosim/scenario/config.h>
#include <mambosim/trajectory/min_snap.h>
#include <mambosim/trajectory/reference.h>
#include <mambosim/trajectory/reference_types.h>
#include <mambosim/trajectory/takeoff.h>

namespace mambosim {
namespace {
namespace fs = std::filesystem;

struct Case {
  std::string name;
  std::optional<ReferenceParams> params;  // a registered type's parameters, made by its maker
  std::function<std::shared_ptr<const Reference>()> make;  // else this (a reference no type names)
  double end;                  // s, the last instant checked
  std::vector<double> avoid;   // s, instants where a derivative may jump (a step, a joint)

  std::shared_ptr<const Reference> Make() const { return params ? MakeReference(*params) : make(); }
};

Case Registered(std::string name, ReferenceParams params, double end, std::vector<double> avoid = {}) {
  return {std::move(name), std::move(params), nullptr, end, std::move(avoid)};
}

HoverParams Offset() {
  HoverParams p;
  p.position_I = Vector3d(0.3, -0.2, -1.0);
  p.yaw = 0.4;
  return p;
}

StepParams Diagonal() {
  StepParams p;
  p.position_I = Vector3d(0, 0, -1);
  p.yaw = 0.1;
  p.step_I = Vector3d(0.5, -0.2, 0.3);
  p.step_yaw = 0.5;
  p.step_time = 2.0;
  return p;
}

LemniscateParams Aggressive() {
  LemniscateParams p;
  p.amplitude = 2.0;
  p.frequency = 1.2;
  p.z_amplitude = 0.4;
  p.z_frequency = 1.5;
  p.yaw = 0.7;
  return p;
}

CircleParams YawingCircle() {
  CircleParams p;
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
  c.push_back(Registered("hover", Offset(), 5.0));
  c.push_back(Registered("step", Diagonal(), 5.0, {2.0}));
  c.push_back(Registered("lemniscate (paper)", LemniscateParams{}, 25.0));
  c.push_back(Registered("lemniscate (aggressive)", Aggressive(), 10.0));
  c.push_back(Registered("circle (yawing)", YawingCircle(), 10.0));
  const WaypointParams mission = Mission();
  const double mission_end = WaypointReference(mission).ArrivalTimes().back();
  c.push_back(Registered("waypoints", mission, mission_end, {mission_end}));
  WaypointParams pinned = mission;
  pinned.free_end_snap = false;
  pinned.max_speed = 0.8;
  pinned.max_acceleration = 1.3;
  pinned.min_segment_time = 0.3;
  c.push_back(Registered("waypoints (end snap 0)", pinned, WaypointReference(pinned).ArrivalTimes().back()));
  WaypointParams timed = mission;
  timed.times = {0.0, 2.5, 4.0, 7.0};
  c.push_back(Registered("waypoints (given times)", timed, 7.0, {7.0}));
  WaypointParams stretched = mission;
  stretched.time_factor = 1.7;
  const double stretched_end = WaypointReference(stretched).ArrivalTimes().back();
  c.push_back(Registered("waypoints (time factor)", stretched, stretched_end, {stretched_end}));
  // The take-off's snap may jump at the joint (takeoff.h); everything below it is continuous.
  c.push_back({"takeoff + lemniscate", std::nullopt,
               [] {
                 auto flight = std::make_shared<const LemniscateReference>(LemniscateParams{});
                 return std::make_shared<TakeoffReference>(flight, Vector3d(0, 0, -0.02), kRise);
               },
               kRise + 6.0,
               {kRise}});
  return c;
}

TEST(ReferenceContract, EveryRegisteredTypeHasACaseAndADoc) {
  std::set<std::string> covered;
  for (const Case& c : Cases())
    if (c.params) covered.insert(ReferenceTypeName(*c.params));
  ASSERT_GE(ReferenceTypeNames().size(), 5u);
  for (std::size_t i = 0; i < ReferenceTypeNames().size(); ++i) {
    const std::string name = ReferenceTypeNames()[i];
    EXPECT_TRUE(covered.count(name)) << "registered reference type '" << name << "' has no case in this contract";
    EXPECT_FALSE(std::string(ReferenceTypeDoc(i)).empty()) << name;
    // The registration's defaults are its alternative, and name it.
    const ReferenceParams defaults = DefaultReferenceParams(i);
    EXPECT_EQ(defaults.index(), i);
    EXPECT_EQ(std::string(ReferenceTypeName(defaults)), name);
  }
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
    const std::shared_ptr<const Reference> ref = c.Make();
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
    const std::shared_ptr<const Reference> ref = c.Make();
    const FlatOutput at0 = ref->Evaluate(0.0), before = ref->Evaluate(-0.5);
    EXPECT_LT((before.p_I - at0.p_I).norm(), 1e-12);
    EXPECT_FALSE(ref->Name().empty());
  }
}

TEST(ReferenceContract, EveryRegisteredTypeRoundTripsThroughResolvedYaml) {
  // GIVEN each case's parameters as the reference of the shipped hover scenario
  const fs::path dir = fs::temp_directory_path() / ("mambosim_reference_contract_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  ScenarioConfig base = LoadScenarioConfig(std::string(MAMBOSIM_SOURCE_DIR) + "/scenarios/hover.yaml");
  for (const Case& c : Cases()) {
    if (!c.params) continue;
    SCOPED_TRACE(c.name);
    ScenarioConfig config = base;
    config.reference = *c.params;
    config.sim.duration = 2.0;  // within every case's thrust range
    // WHEN written to resolved.yaml and loaded back
    const std::string text = ResolvedYaml(config);
    const fs::path file = dir / "resolved.yaml";
    std::ofstream(file) << text;
    const ScenarioConfig loaded = LoadScenarioConfig(file.string());
    // THEN it is the same type, it writes the same text, and it is the same reference bit for bit
    // (a member its visit does not declare would come back as its default)
    EXPECT_EQ(loaded.reference.index(), c.params->index());
    EXPECT_EQ(ResolvedYaml(loaded), text);
    const std::shared_ptr<const Reference> original = c.Make(), reloaded = MakeReference(loaded.reference);
    for (int i = 0; i <= 40; ++i) {
      const double t = c.end * i / 40.0;
      const FlatOutput a = original->Evaluate(t), b = reloaded->Evaluate(t);
      EXPECT_EQ(a.p_I, b.p_I) << "t = " << t;
      EXPECT_EQ(a.v_I, b.v_I) << "t = " << t;
      EXPECT_EQ(a.a_I, b.a_I) << "t = " << t;
      EXPECT_EQ(a.j_I, b.j_I) << "t = " << t;
      EXPECT_EQ(a.s_I, b.s_I) << "t = " << t;
      EXPECT_EQ(a.yaw, b.yaw) << "t = " << t;
      EXPECT_EQ(a.yaw_rate, b.yaw_rate) << "t = " << t;
    }
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace mambosim
