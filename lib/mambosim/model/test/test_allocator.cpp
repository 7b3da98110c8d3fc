// The engine's control allocator (docs/design.md §3, §5): a wrench mixed with the controller's
// model, clamped to the hardware's command range, one definition of saturated, and the report
// back to the controller that an anti-windup reads.
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "mambo_table.h"
#include <mambosim/control/pid.h>
#include <mambosim/control/tgelqr.h>
#include <mambosim/model/allocator.h>
#include <mambosim/sim/engine.h>

namespace mambosim {
namespace {

VehicleParams Mambo() { return testing::MamboTableParams(); }

// Round-off of a 4×4 solve on thrusts ~0.15 N and commands ~240 (relative).
constexpr double kAlgebraRelTol = 1e-12;

// docs/design.md §2 inverted by hand: with xy the rotor offset and k/b the torque-to-thrust
// ratio, τ_x = xy(T1 − T2 − T3 + T4), τ_y = xy(T1 + T2 − T3 − T4), τ_z = −(k/b)(T1 − T2 + T3 − T4)
// and F = ΣT give T_i = F/4 + τ_x sx_i/(4 xy) + τ_y sy_i/(4 xy) − τ_z s_i b/(4 k), and the Simulink
// command map cmd = T/(b c).
Vector4d ClosedFormCommands(const VehicleParams& v, const Wrench& u) {
  const double xy = v.rotor_position_B[0].x();
  const double b_over_k = v.thrust_coefficient / v.torque_coefficient;
  const double sx[4] = {1, -1, -1, 1}, sy[4] = {1, 1, -1, -1}, s[4] = {1, -1, 1, -1};
  Vector4d cmd;
  for (int i = 0; i < 4; ++i) {
    const double T = u.thrust / 4 + u.tau_B.x() * sx[i] / (4 * xy) + u.tau_B.y() * sy[i] / (4 * xy) -
                     u.tau_B.z() * s[i] * b_over_k / 4;
    cmd[i] = T / (v.thrust_coefficient * v.command_to_speed_sq);
  }
  return cmd;
}

TEST(Allocator, AWrenchWithinTheLimitsRoundTripsToTheClosedForm) {
  const VehicleParams v = Mambo();
  const Allocator allocator(v, v);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> thrust(0.3, 0.9), torque(-2e-3, 2e-3), yaw_torque(-1e-4, 1e-4);
  for (int n = 0; n < 1000; ++n) {
    // GIVEN a feasible wrench around hover (0.62 N)
    const Wrench u{thrust(rng), Vector3d(torque(rng), torque(rng), yaw_torque(rng))};
    // WHEN it is allocated
    const Allocation a = allocator.Allocate(u);
    // THEN the commands are the closed form, strictly inside the range, not saturated
    const Vector4d expected = ClosedFormCommands(v, u);
    ASSERT_GT(expected.minCoeff(), v.command_min);
    ASSERT_LT(expected.maxCoeff(), v.command_max);
    EXPECT_LT((a.motor_cmd - expected).norm(), kAlgebraRelTol * expected.norm());
    EXPECT_FALSE(a.saturated);
    // AND the rotors spinning at the static map's speeds produce the wrench asked for
    const Wrench back = RotorWrench(v, allocator.RotorSpeed(a.motor_cmd));
    EXPECT_NEAR(back.thrust, u.thrust, kAlgebraRelTol * u.thrust);
    EXPECT_LT((back.tau_B - u.tau_B).norm(), kAlgebraRelTol * u.thrust * 0.05);  // arm ~0.04 m
  }
}

TEST(Allocator, AWrenchBeyondTheLimitsSaturatesAndSaysSo) {
  const VehicleParams v = Mambo();
  const Allocator allocator(v, v);
  const double max_thrust = 4 * MaxRotorThrust(v);  // N, every rotor at command_max
  // GIVEN twice the thrust the rotors have: every command at command_max
  Allocation a = allocator.Allocate(Wrench{2 * max_thrust, Vector3d::Zero()});
  EXPECT_EQ(a.motor_cmd, Vector4d::Constant(v.command_max));
  EXPECT_TRUE(a.saturated);
  // GIVEN no thrust: every command at command_min (the motors idle, they do not stop)
  a = allocator.Allocate(Wrench{});
  EXPECT_EQ(a.motor_cmd, Vector4d::Constant(v.command_min));
  EXPECT_TRUE(a.saturated);
  // GIVEN hover thrust with a yaw torque far beyond what the reaction torques give: rotors 1 and
  // 3 (clockwise, s = +1) are asked to go below the minimum, 2 and 4 above the maximum
  const double hover = v.mass * v.gravity;
  a = allocator.Allocate(Wrench{hover, Vector3d(0.0, 0.0, 0.1)});
  EXPECT_EQ(a.motor_cmd, Vector4d(v.command_min, v.command_max, v.command_min, v.command_max));
  EXPECT_TRUE(a.saturated);
  // The one definition: at or beyond an end of the range, per motor; strictly inside is not.
  EXPECT_EQ(allocator.Clamp(Vector4d(-5, 5, 300, 900)), Vector4d(10, 10, 300, 500));
  EXPECT_TRUE(allocator.Saturated(Vector4d(v.command_min, 200, 200, 200)));
  EXPECT_TRUE(allocator.Saturated(Vector4d(200, 200, 200, v.command_max)));
  EXPECT_TRUE(allocator.Saturated(Vector4d(200, 600, 200, 200)));
  EXPECT_FALSE(allocator.Saturated(Vector4d(std::nextafter(v.command_min, 1e3), 200, 200,
                                            std::nextafter(v.command_max, 0.0))));
}

TEST(Allocator, MixesWithTheControllersModelAndClampsWithTheHardware) {
  // GIVEN hardware_like's mismatch: the plant's rotors give 10 % less thrust (and torque) per ω²
  // than the controller believes, and (for this test) a model that believes in a narrower range
  const VehicleParams model_nominal = Mambo();
  PlantMismatch m;
  m.thrust = 0.9;
  m.torque = 0.9;
  const VehicleParams plant = ApplyMismatch(model_nominal, m);
  VehicleParams model = model_nominal;
  model.command_max = 400.0;
  const Allocator allocator(model, plant);
  // WHEN the controller asks for its model's hover wrench
  const double hover = model.mass * model.gravity;
  const Allocation a = allocator.Allocate(Wrench{hover, Vector3d::Zero()});
  // THEN the commands are the MODEL's hover command (the flight software does not know better)...
  EXPECT_LT((a.motor_cmd - Vector4d::Constant(Hover(model).command)).norm(), kAlgebraRelTol * 240);
  // ... so the plant delivers 0.9 of the wrench: the mismatch reaches the flight.
  const Wrench delivered = RotorWrench(plant, allocator.RotorSpeed(a.motor_cmd));
  EXPECT_NEAR(delivered.thrust, 0.9 * hover, kAlgebraRelTol * hover);
  // (Mixing with the plant's coefficients would have delivered the whole wrench: no mismatch.)
  const Wrench perfect = RotorWrench(plant, allocator.RotorSpeed(Allocator(plant, plant).Allocate(Wrench{hover, Vector3d::Zero()}).motor_cmd));
  EXPECT_NEAR(perfect.thrust, hover, kAlgebraRelTol * hover);
  // AND the range is the hardware's: a command of 450 passes, beyond the model's 400.
  const Allocation high = allocator.Allocate(Wrench{4 * 450 * model.thrust_coefficient * model.command_to_speed_sq, Vector3d::Zero()});
  EXPECT_NEAR(high.motor_cmd[0], 450.0, kAlgebraRelTol * 450);
  EXPECT_FALSE(high.saturated);
}

// ---- In the engine ----

SimOptions Short(double duration) {
  SimOptions o;
  o.duration = duration;
  o.termination.ground_z.reset();
  return o;
}

// Steps a real controller and records, in order, what the engine calls and what it reports.
class Probe final : public Controller {
 public:
  explicit Probe(Controller& inner) : inner_(inner) {}
  Wrench Step(double t, const State& x, const FlatOutput& ref) override {
    events.push_back('S');
    return inner_.Step(t, x, ref);
  }
  void Allocated(const Allocation& a) override {
    events.push_back('A');
    reports.push_back(a);
    inner_.Allocated(a);
    if (auto* tgelqr = dynamic_cast<TgElqrController*>(&inner_)) integral_z.push_back(tgelqr->position_integral().z());
  }
  const VehicleParams& model() const override { return inner_.model(); }
  void Reset() override { inner_.Reset(); }
  std::string Name() const override { return "probe"; }

  std::string events;
  std::vector<Allocation> reports;
  std::vector<double> integral_z;  // m·s, ξ_z after each step

 private:
  Controller& inner_;
};

TEST(Allocator, TheEngineReportsEveryAllocationBeforeTheNextStep) {
  // GIVEN the PID on a plant 10 % weaker than its model, with the static motor map
  VehicleParams model = Mambo();
  model.motor_time_constant = 0.0;
  PlantMismatch m;
  m.thrust = 0.9;
  const VehicleParams plant = ApplyMismatch(model, m);
  PidController pid(PidParams{}, model);
  Probe probe(pid);
  const HoverReference ref(Vector3d(0, 0, -1), 0.0);
  const State x0 = InitialStateOnReference(plant, ref, 0.0);
  const SimResult r = Simulate(plant, probe, ref, x0, Short(0.5));
  ASSERT_EQ(r.status, RunStatus::kCompleted);
  // THEN each step is followed by its allocation's report, and the log holds what was reported
  ASSERT_EQ(probe.reports.size(), r.log.size());
  EXPECT_EQ(probe.events, [&] { std::string e; for (std::size_t k = 0; k < r.log.size(); ++k) e += "SA"; return e; }());
  const Allocator allocator(model, plant);
  for (std::size_t k = 0; k < r.log.size(); ++k) {
    EXPECT_EQ(probe.reports[k].motor_cmd, r.log[k].motor_cmd);
    EXPECT_EQ(probe.reports[k].saturated, r.log[k].saturated);
    EXPECT_EQ(r.log[k].motor_cmd, allocator.Allocate(r.log[k].u).motor_cmd);
  }
  // AND the plant got the model's commands: from the rotor speeds of the next instant it
  // delivered 0.9 of the thrust asked for (all commands inside the range here)
  for (std::size_t k = 0; k + 1 < r.log.size(); ++k) {
    ASSERT_FALSE(r.log[k].saturated);
    EXPECT_NEAR(RotorWrench(plant, r.log[k + 1].x.rotor_speed).thrust, 0.9 * r.log[k].u.thrust,
                kAlgebraRelTol * r.log[k].u.thrust);
  }
}

TEST(Allocator, SaturationReportedByTheEngineReachesTgElqrConditionalIntegration) {
  // GIVEN TG-ELQR with integral action on a plant whose rotors give 40 % of the believed thrust:
  // even every motor at command_max (0.52 N) cannot hold the weight (0.62 N), it sinks, the
  // position error δp_z > 0 grows and the commands saturate
  const VehicleParams model = Mambo();
  PlantMismatch m;
  m.thrust = 0.4;
  const VehicleParams plant = ApplyMismatch(model, m);
  const HoverReference ref(Vector3d(0, 0, -1), 0.0);
  const State x0 = InitialStateOnReference(plant, ref, 0.0);
  for (const bool conditional : {true, false}) {
    TgElqrParams params;
    params.integral_action = true;
    params.conditional_integration = conditional;
    params.integral_limit = Vector3d::Constant(10.0);  // m·s: out of the way
    TgElqrController tgelqr(params, model);
    Probe probe(tgelqr);
    // WHEN it flies for 1 s
    const SimResult r = Simulate(plant, probe, ref, x0, Short(1.0));
    ASSERT_EQ(r.status, RunStatus::kCompleted);
    // THEN at every step after a saturated report ξ_z does not grow with conditional integration,
    // and does grow without it: the engine's report is what the anti-windup acts on
    int frozen = 0, grew = 0;
    for (std::size_t k = 1; k < probe.reports.size(); ++k) {
      if (!probe.reports[k - 1].saturated) continue;
      if (probe.integral_z[k] == probe.integral_z[k - 1]) ++frozen;
      if (probe.integral_z[k] > probe.integral_z[k - 1]) ++grew;
    }
    const int saturated_steps = frozen + grew;
    EXPECT_GT(saturated_steps, 100);  // of 200: the test exercises the saturated regime
    if (conditional) {
      EXPECT_EQ(grew, 0);
    } else {
      EXPECT_EQ(frozen, 0);
    }
  }
}

TEST(Allocator, ThePidsAntiWindupIsItsOwnAsInSimulink) {
  // The Simulink FCS's attitude integrators limit themselves (clamp ±2 and the feedback of their
  // delayed output, docs/design.md §5.1); the motors' saturation is not an input of that
  // controller. GIVEN two PIDs told opposite things about saturation
  const VehicleParams v = Mambo();
  PidController told_saturated(PidParams{}, v), told_free(PidParams{}, v);
  Allocation saturated, free;
  saturated.saturated = true;
  State x;
  x.p_I = Vector3d(0.5, -0.3, -0.8);
  FlatOutput ref;
  ref.p_I = Vector3d(0, 0, -1);
  for (int k = 0; k < 400; ++k) {
    const Wrench a = told_saturated.Step(k * 0.005, x, ref);
    const Wrench b = told_free.Step(k * 0.005, x, ref);
    // THEN they command the same wrench, bit for bit
    ASSERT_EQ(a.thrust, b.thrust) << k;
    ASSERT_EQ(a.tau_B, b.tau_B) << k;
    told_saturated.Allocated(saturated);
    told_free.Allocated(free);
  }
}

}  // namespace
}  // namespace mambosim
