// Ground contact, take-off and ground effect (docs/design.md §11): the normal force holds the
// weight at rest, Coulomb friction decelerates a slide at μ g, a hard drop ends "crashed" with
// valid outputs, a gentle touch-down "landed", and a landed start takes off and tracks.
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <mambosim/scenario/output.h>
#include <mambosim/model/ground.h>
#include <mambosim/sim/engine.h>
#include "test_helpers.h"
#include <mambosim/trajectory/takeoff.h>

namespace mambosim {
namespace {
using testing::LoadShipped;
using testing::ConstantCommand;

const std::string kGround = "ground={}";

// The hover scenario with ground contact, its plant, ground and options.
struct GroundCase {
  ScenarioConfig config;
  VehicleParams plant;
  GroundPlane ground;
};
GroundCase Case(std::vector<std::string> sets = {}) {
  sets.push_back(kGround);
  GroundCase g;
  g.config = LoadShipped("hover", "pid", sets);
  g.plant = BuildPlant(g.config);
  g.ground = BuildGround(g.config);
  return g;
}

// Thrust of four rotors at command c (static map).
double Thrust(const VehicleParams& v, double cmd) { return 4.0 * v.thrust_coefficient * v.command_to_speed_sq * cmd; }

TEST(Ground, AtRestTheNormalForceHoldsTheWeight) {
  // GIVEN the Mambo resting level on the ground with its rotors idling
  GroundCase g = Case();
  const double weight = g.plant.mass * g.plant.gravity - Thrust(g.plant, g.plant.command_min);
  State x0;
  x0.p_I = Vector3d(0.0, 0.0, g.ground.z - g.ground.feet_B[0].z() + RestingPenetration(g.ground, weight));
  x0.rotor_speed.setConstant(std::sqrt(g.plant.command_to_speed_sq * g.plant.command_min));
  ConstantCommand idle(g.plant, Vector4d::Constant(g.plant.command_min));
  const HoverReference ref(x0.p_I, 0.0);
  // WHEN 2 s pass
  const SimResult r = Simulate(g.plant, idle, ref, x0, [&] {
    SimOptions o = BuildSimOptions(g.config);
    o.duration = 2.0;
    return o;
  }());
  // THEN it stays where it is: the normal force is the weight less the idle thrust, and the run
  // ends "landed" (on the ground at the end).
  ASSERT_EQ(r.status, RunStatus::kLanded) << r.message;
  const State& last = r.log.back().x;
  // The equilibrium is exact in closed form; what remains is integration error (atol 1e-8).
  EXPECT_LT((last.p_I - x0.p_I).norm(), 1e-7);
  EXPECT_NEAR(CalcGroundContact(g.ground, last).normal_force, weight, 1e-5 * weight);
  EXPECT_NE(r.message.find("never airborne"), std::string::npos);
}

TEST(Ground, ASlideDeceleratesAtMuG) {
  // GIVEN the vehicle at rest on the ground, pushed to 1 m/s north
  GroundCase g = Case();
  const double normal = g.plant.mass * g.plant.gravity - Thrust(g.plant, g.plant.command_min);
  State x0;
  x0.p_I = Vector3d(0.0, 0.0, g.ground.z - g.ground.feet_B[0].z() + RestingPenetration(g.ground, normal));
  x0.v_I = Vector3d(1.0, 0.0, 0.0);
  x0.rotor_speed.setConstant(std::sqrt(g.plant.command_to_speed_sq * g.plant.command_min));
  ConstantCommand idle(g.plant, Vector4d::Constant(g.plant.command_min));
  const HoverReference ref(x0.p_I, 0.0);
  SimOptions o = BuildSimOptions(g.config);
  o.duration = 0.5;
  const SimResult r = Simulate(g.plant, idle, ref, x0, o);
  // THEN Coulomb friction decelerates it at μ N / m while it slides fast (|v| ≫ slip_speed the
  // regularised friction is μ N (1 − v_s²/(2v²)): ≤ 0.5 % low above 0.5 m/s).
  const double decel = g.ground.friction * normal / g.plant.mass;
  for (const Sample& s : r.log) {
    const double v_expected = 1.0 - decel * s.t;
    if (v_expected < 0.5) break;
    EXPECT_NEAR(s.x.v_I.x(), v_expected, 0.005 * (1.0 - v_expected) + 1e-4) << "t = " << s.t;
  }
}

TEST(Ground, AHardDropEndsCrashedWithValidOutputs) {
  // GIVEN the PID hovering 1 m up, thrown down at 6 m/s: it cannot stop in time
  const ScenarioConfig c = LoadShipped("hover", "pid", {kGround, "initial_state.velocity_offset=[0, 0, 6]"});
  const auto dir = std::filesystem::temp_directory_path() / ("mambosim_hard_drop_" + std::to_string(::getpid()));
  const RunResult r = RunToDirectory(dir.string(), c);
  // THEN the run ends "crashed" at the impact, and every output is complete and valid
  EXPECT_EQ(r.report.status, RunStatus::kCrashed);
  EXPECT_NE(r.report.message.find("hard impact"), std::string::npos) << r.report.message;
  EXPECT_LT(r.report.simulated_time, 0.5);
  const std::string metrics = testing::ReadFile(dir / "metrics.json");
  EXPECT_NE(metrics.find("\"status\": \"crashed\""), std::string::npos);
  const std::string csv = testing::ReadFile(dir / "timeseries.csv");
  EXPECT_EQ(csv.back(), '\n');
  EXPECT_GT(std::count(csv.begin(), csv.end(), '\n'), 10);
  std::filesystem::remove_all(dir);
}

TEST(Ground, AGentleTouchDownLands) {
  // GIVEN the vehicle 3 cm above its resting height, thrust 5 % below its weight
  GroundCase g = Case();
  const double hover_cmd = Hover(g.plant).command;
  State x0;
  x0.p_I = Vector3d(0.0, 0.0, g.ground.z - g.ground.feet_B[0].z() - 0.03);
  x0.rotor_speed.setConstant(std::sqrt(g.plant.command_to_speed_sq * 0.95 * hover_cmd));
  ConstantCommand descend(g.plant, Vector4d::Constant(0.95 * hover_cmd));
  const HoverReference ref(x0.p_I, 0.0);
  SimOptions o = BuildSimOptions(g.config);
  o.duration = 2.0;
  const SimResult r = Simulate(g.plant, descend, ref, x0, o);
  // THEN it touches down at √(2 · 0.05 g · 0.03) ≈ 0.17 m/s and the run ends "landed"
  ASSERT_EQ(r.status, RunStatus::kLanded) << r.message;
  EXPECT_NE(r.message.find("touched down"), std::string::npos);
  EXPECT_LT(r.log.back().x.v_I.norm(), 1e-3);
}

TEST(Ground, TheTakeoffSegmentJoinsTheFlightSmoothly) {
  // GIVEN the paper lemniscate after a 3 s take-off from the ground below its start
  LemniscateParams lp;
  const Vector3d start(0.0, 0.0, -0.02);
  const TakeoffReference ref(std::make_unique<LemniscateReference>(lp), start, 3.0);
  const LemniscateReference flight(lp);
  // THEN it starts at rest at the ground point, meets the flight's p, v, a, j at the joint and
  // then is the flight shifted by 3 s; inside, its derivatives are those of its position
  const FlatOutput s0 = ref.Evaluate(0.0);
  EXPECT_LT((s0.p_I - start).norm(), 1e-15);
  EXPECT_LT(s0.v_I.norm() + s0.a_I.norm() + s0.j_I.norm(), 1e-15);
  const FlatOutput before = ref.Evaluate(3.0 - 1e-9), joint = flight.Evaluate(0.0);
  EXPECT_LT((before.p_I - joint.p_I).norm(), 1e-8);
  EXPECT_LT((before.v_I - joint.v_I).norm(), 1e-7);
  EXPECT_LT((before.a_I - joint.a_I).norm(), 1e-6);
  EXPECT_LT((before.j_I - joint.j_I).norm(), 1e-5);
  EXPECT_EQ(ref.Evaluate(5.0).p_I, flight.Evaluate(2.0).p_I);
  constexpr double kH = 1e-5;  // central differences: error ~h² · (next derivative) ≈ 1e-9
  for (const double t : {0.4, 1.5, 2.7}) {
    const FlatOutput a = ref.Evaluate(t - kH), b = ref.Evaluate(t + kH), m = ref.Evaluate(t);
    EXPECT_LT(((b.p_I - a.p_I) / (2 * kH) - m.v_I).norm(), 1e-7);
    EXPECT_LT(((b.v_I - a.v_I) / (2 * kH) - m.a_I).norm(), 1e-7);
    EXPECT_LT(((b.a_I - a.a_I) / (2 * kH) - m.j_I).norm(), 1e-6);
    EXPECT_LT(((b.j_I - a.j_I) / (2 * kH) - m.s_I).norm(), 1e-6);
  }
}

TEST(Ground, ALandedStartTakesOffAndTracks) {
  for (const std::string controller : {"pid", "tgelqr"}) {
    // GIVEN the paper lemniscate flown from the ground (scenarios/takeoff_lemniscate.yaml)
    const ScenarioConfig c = LoadShipped("takeoff_lemniscate", controller);
    const RunResult r = RunScenario(c);
    // THEN it starts on the ground, lifts off, and completes the flight airborne ...
    ASSERT_EQ(r.report.status, RunStatus::kCompleted) << controller << ": " << r.report.message;
    EXPECT_NE(CalcGroundContact(BuildGround(c), r.sim.log.front().x).normal_force, 0.0);
    // ... tracking the lemniscate after the take-off about as it does from an airborne start:
    // TG-ELQR meets the lemniscate's full state at the joint (within 10 % + 1 mm); the PID, which
    // lags the moving reference by ~0.45 m, starts it from rest instead of on it (within 20 %;
    // measured 0.513 m against 0.455 m)
    const RunResult airborne = RunScenario(LoadShipped("paper_lemniscate", controller));
    const double allowed = controller == "pid" ? 1.2 : 1.1;
    EXPECT_LT(r.report.metrics.rmse_position_3d, allowed * airborne.report.metrics.rmse_position_3d + 1e-3)
        << controller;
  }
}

TEST(Ground, ALandedStartOnTheSimulinkEstimateTakesOffAndTracks) {
  for (const std::string controller : {"pid", "tgelqr", "tgelqr_integral"}) {
    // GIVEN hardware_like flown from the ground (scenarios/hardware_like_takeoff.yaml): the
    // controller sees only the Simulink estimate, and on the ground the sonar is below its
    // minimum range and the optical flow below its minimum height
    const ScenarioConfig c = LoadShipped("hardware_like_takeoff", controller);
    const RunResult r = RunScenario(c);
    ASSERT_EQ(r.report.status, RunStatus::kCompleted) << controller << ": " << r.report.message;
    const Sample& first = r.sim.log.front();
    EXPECT_NE(CalcGroundContact(BuildGround(c), first.x).normal_force, 0.0);
    EXPECT_FALSE(first.sensors.sonar_valid);
    EXPECT_FALSE(first.sensors.flow_valid);
    // THEN below 0.4 m the estimated horizontal velocity holds (MathWorks: no acceleration input
    // while the flow is unusable) instead of integrating the accelerometer's bias, while the
    // vehicle lifts off
    for (const Sample& s : r.sim.log) {
      if (s.t > 0.5) break;
      EXPECT_EQ(s.x_est.v_I.head<2>().norm(), 0.0) << controller << " t " << s.t;
    }
    // AND after the take-off it tracks, as well as the airborne start does (hardware_like, the
    // same seeds) plus what the estimate cannot know: the vehicle's horizontal travel while the
    // velocity was held near the ground becomes a position offset that nothing observes later
    // (x, y are integrated, no absolute fix); it is at most the take-off segment's horizontal
    // excursion (0.70 m: it backs away to meet the lemniscate's start velocity).
    double excursion = 0.0;
    for (const Sample& s : r.sim.log)
      if (s.t <= c.takeoff->duration) excursion = std::max(excursion, (s.ref.p_I - first.ref.p_I).head<2>().norm());
    const RunResult airborne = RunScenario(LoadShipped("hardware_like", controller));
    EXPECT_LT(r.report.metrics.rmse_position_3d, airborne.report.metrics.rmse_position_3d + excursion) << controller;
  }
}

TEST(Ground, GroundEffectIsCheesemanBennett) {
  const double r = 0.033;
  EXPECT_NEAR(GroundEffectGain(r, r), 16.0 / 15.0, 1e-15);
  EXPECT_NEAR(GroundEffectGain(r, 2 * r), 64.0 / 63.0, 1e-15);
  EXPECT_NEAR(GroundEffectGain(r, 0.1 * r), 4.0 / 3.0, 1e-15);  // clamped at z = r/2
  EXPECT_LT(GroundEffectGain(r, 1.0) - 1.0, 1e-4);
}

TEST(Ground, ConfigurationErrors) {
  EXPECT_THROW(LoadShipped("hover", "", {"initial_state.mode=on_ground"}), ConfigError);
  EXPECT_THROW(LoadShipped("hover", "", {kGround, "takeoff.duration=2"}), ConfigError);
  EXPECT_THROW(LoadShipped("hover", "", {kGround, "termination.ground_z=null"}), ConfigError);
  EXPECT_EQ(ResolvedYaml(LoadShipped("hover")).find("ground:"), std::string::npos);
}

}  // namespace
}  // namespace mambosim
