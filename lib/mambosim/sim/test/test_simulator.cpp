// The engine one step at a time: a stepped run is Simulate's bit for bit, every command level
// flies (a trivial controller holds hover and follows a step), the attitude and position levels
// on the FCS's inner loops reproduce the built-in PID to the bit, and VecSimulator's vehicles are
// lone Simulators.
#include <cmath>
#include <cstring>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include <mambosim/control/pid.h>
#include <mambosim/math/so3.h>
#include <mambosim/scenario/config.h>
#include <mambosim/sim/simulator.h>
#include <mambosim/sim/vec_simulator.h>

namespace mambosim {
namespace {

Scenario LoadShipped(const std::string& name, const std::string& controller = "",
                     const std::vector<std::string>& overrides = {}) {
  LoadOptions o;
  o.controller = controller;
  o.overrides = overrides;
  o.search_dirs = {MAMBOSIM_SOURCE_DIR};
  return LoadScenario(std::string(MAMBOSIM_SOURCE_DIR) + "/scenarios/" + name + ".yaml", o);
}

State InitialState(const Scenario& s) { return s.initial_state(); }

SimResult Fly(const Scenario& s, Controller& c) { return Simulate(s.plant(), c, s.reference(), InitialState(s), s.sim()); }

// Bitwise equality of two doubles (−0 ≠ 0; the same NaN is equal).
bool Same(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void ExpectSameLogs(const SimResult& a, const SimResult& b) {
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.message, b.message);
  ASSERT_EQ(a.log.size(), b.log.size());
  for (std::size_t k = 0; k < a.log.size(); ++k) {
    const Sample &x = a.log[k], &y = b.log[k];
    bool same = Same(x.t, y.t);
    for (int i = 0; i < 3; ++i)
      same = same && Same(x.x.p_I[i], y.x.p_I[i]) && Same(x.x.v_I[i], y.x.v_I[i]) && Same(x.x.w_B[i], y.x.w_B[i]) &&
             Same(x.u.tau_B[i], y.u.tau_B[i]) && Same(x.x_est.p_I[i], y.x_est.p_I[i]);
    for (int i = 0; i < 4; ++i)
      same = same && Same(x.x.q_IB.coeffs()[i], y.x.q_IB.coeffs()[i]) && Same(x.motor_cmd[i], y.motor_cmd[i]) &&
             Same(x.x.rotor_speed[i], y.x.rotor_speed[i]);
    same = same && Same(x.u.thrust, y.u.thrust);
    ASSERT_TRUE(same) << "logs differ at sample " << k << " (t = " << x.t << " s)";
  }
}

// Steps a Simulator with a controller through the public API, as a stepping caller would.
SimResult Stepped(const Scenario& s, Controller& c) {
  Simulator sim(s.plant(), c.model(), s.reference(), s.sim());
  c.Reset();
  if (sim.Reset(InitialState(s))) {
    while (sim.Observe()) {
      if (!sim.Apply(c.StepCommand(sim.time(), sim.estimate(), sim.reference()))) break;
      c.Allocated(sim.allocation());
      if (!sim.Advance()) break;
    }
  }
  return sim.TakeResult();
}

TEST(Simulator, ASteppedRunIsSimulatesBitForBit) {
  // GIVEN shipped scenarios: nominal PID and TG-ELQR, and the hardware-like plant (estimator,
  // sensors, wind, aerodynamics) WHEN each is flown by Simulate and stepped by hand THEN the logs
  // are the same to the bit.
  for (const auto& [name, controller] : std::vector<std::pair<std::string, std::string>>{
           {"paper_lemniscate", "pid"}, {"paper_lemniscate", "tgelqr"}, {"hardware_like", "pid"}}) {
    SCOPED_TRACE(name + " " + controller);
    const Scenario s = LoadShipped(name, controller, {"duration=4"});
    auto a = s.MakeController(), b = s.MakeController();
    ExpectSameLogs(Fly(s, *a), Stepped(s, *b));
  }
}

TEST(Simulator, ResetStartsTheSameRunAgain) {
  const Scenario s = LoadShipped("hardware_like", "pid", {"duration=1"});
  auto c = s.MakeController();
  Simulator sim(s.plant(), c->model(), s.reference(), s.sim());
  std::vector<std::vector<Sample>> logs;
  for (int run = 0; run < 2; ++run) {
    c->Reset();
    ASSERT_TRUE(sim.Reset(InitialState(s)));
    while (sim.Observe() && sim.ApplyWrench(c->StepWithFlatState(sim.time(), sim.estimate(), sim.reference())) &&
           sim.Advance()) {
    }
    EXPECT_EQ(sim.result().status, RunStatus::kCompleted);
    logs.push_back(sim.result().log);
  }
  SimResult a, b;
  a.log = logs[0];
  b.log = logs[1];
  ExpectSameLogs(a, b);
}

// The scenario's PID gains, integrating at its control period.
PidParams PidGains(const Scenario& s) {
  PidParams p = s.config().controller.Params<PidParams>();
  p.ts = s.sim().ts;
  return p;
}

// A controller at another level on top of the built-in PID's pieces (the user's outer loop).
class LevelController final : public Controller {
 public:
  LevelController(CommandLevel level, const Scenario& s)
      : level_(level), pid_(PidGains(s), s.model()), model_(s.model()), allocator_(s.model(), s.model()),
        gains_(PidGains(s)),
        thrust_limit_(4.0 * gains_.thrust_limit_fraction * MaxRotorThrust(s.model())) {}
  CommandLevel level() const override { return level_; }
  Command StepCommand(double t, const State& x, const FlatReference& ref) override {
    const Vector3d euler = EulerZyxFromQuaternion(x.q_IB);
    switch (level_) {
      case CommandLevel::kMotors:
      case CommandLevel::kRotorSpeeds: {
        // The user mixes the PID's wrench with its own model.
        const Vector4d cmd = allocator_.Allocate(pid_.Step(t, x, ref.flat)).motor_cmd;
        if (level_ == CommandLevel::kMotors) return {level_, cmd};
        return {level_, allocator_.RotorSpeed(cmd)};
      }
      case CommandLevel::kWrench: return WrenchCommand(pid_.Step(t, x, ref.flat));
      case CommandLevel::kThrustRates: {
        // The FCS's position loop, then rates proportional to the attitude error.
        const AttitudeSetpoint sp = SimulinkPositionLoop(gains_, model_, thrust_limit_, x, euler, ref.flat.p_I);
        const Vector3d e(sp.roll - euler.x(), sp.pitch - euler.y(), WrapAngle(ref.flat.yaw - euler.z()));
        return {level_, Vector4d(sp.thrust, 6.0 * e.x(), 6.0 * e.y(), 3.0 * e.z())};
      }
      case CommandLevel::kAttitude: {
        const AttitudeSetpoint sp = SimulinkPositionLoop(gains_, model_, thrust_limit_, x, euler, ref.flat.p_I);
        return {level_, Vector4d(sp.thrust, sp.roll, sp.pitch, ref.flat.yaw)};
      }
      case CommandLevel::kVelocity: {
        const Vector3d v = (0.8 * (ref.flat.p_I - x.p_I)).cwiseMax(-1.0).cwiseMin(1.0);
        return {level_, Vector4d(v.x(), v.y(), v.z(), ref.flat.yaw)};
      }
      case CommandLevel::kPosition:
        return {level_, Vector4d(ref.flat.p_I.x(), ref.flat.p_I.y(), ref.flat.p_I.z(), ref.flat.yaw)};
    }
    return {};
  }
  // Only the wrench level is stepped through Step (Simulate's wrench path); the others never are.
  Wrench Step(double t, const State& x, const FlatOutput& ref) override {
    if (level_ != CommandLevel::kWrench) throw std::logic_error("StepCommand only");
    return pid_.Step(t, x, ref);
  }
  const VehicleParams& model() const override { return model_; }
  void Reset() override { pid_.Reset(); }
  std::string Name() const override { return ToString(level_); }

 private:
  CommandLevel level_;
  PidController pid_;
  VehicleParams model_;
  Allocator allocator_;
  PidParams gains_;
  double thrust_limit_;
};

double MaxError(const SimResult& r) {
  double e = 0.0;
  for (const Sample& s : r.log) e = std::max(e, (s.x.p_I - s.ref.p_I).norm());
  return e;
}

TEST(CommandLevels, EveryLevelHoldsHoverAndFollowsAStep) {
  constexpr double kHoverTol = 1e-6;  // m: started on the reference, only round-off moves it
  constexpr double kSettledTol = 0.05;  // m, 19 s after a 1 m step (the PID settles in ~5 s)
  const Scenario hover = LoadShipped("hover", "pid", {"duration=5"});
  const Scenario step = LoadShipped("step_x", "pid");
  for (std::size_t l = 0; l < CommandLevelNames().size(); ++l) {
    const auto level = static_cast<CommandLevel>(l);
    SCOPED_TRACE(ToString(level));
    LevelController c(level, hover);
    const SimResult h = Fly(hover, c);
    EXPECT_EQ(h.status, RunStatus::kCompleted) << h.message;
    EXPECT_LT(MaxError(h), kHoverTol);
    LevelController d(level, step);
    const SimResult r = Fly(step, d);
    ASSERT_EQ(r.status, RunStatus::kCompleted) << r.message;
    const Sample& end = r.log.back();
    EXPECT_LT((end.x.p_I - end.ref.p_I).norm(), kSettledTol) << "x = " << end.x.p_I.transpose();
    EXPECT_GT(end.x.p_I.x(), 0.9);
  }
}

TEST(CommandLevels, AttitudeAndPositionLevelsOnTheFcsLoopsAreThePidToTheBit) {
  // GIVEN the FCS's position loop as a user's outer loop at the attitude level, and the
  // reference as a position setpoint WHEN flown THEN every sample's state and motor command is
  // the built-in PID's (the logged wrench is too: the inner loop computes it the same way).
  for (const std::string name : {"step_x", "paper_lemniscate", "hardware_like"}) {
    SCOPED_TRACE(name);
    const Scenario s = LoadShipped(name, "pid", {"duration=6"});
    auto pid = s.MakeController();
    const SimResult want = Fly(s, *pid);
    for (const CommandLevel level : {CommandLevel::kAttitude, CommandLevel::kPosition}) {
      SCOPED_TRACE(ToString(level));
      LevelController c(level, s);
      ExpectSameLogs(Fly(s, c), want);
    }
  }
}

TEST(CommandLevels, MotorLevelFliesTheMotorCommandsGiven) {
  // The PID's wrench mixed by the user is the allocator's mix: the same flight, bit for bit.
  const Scenario s = LoadShipped("step_x", "pid", {"duration=4"});
  auto pid = s.MakeController();
  const SimResult want = Fly(s, *pid);
  LevelController c(CommandLevel::kMotors, s);
  const SimResult got = Fly(s, c);
  ASSERT_EQ(got.log.size(), want.log.size());
  for (std::size_t k = 0; k < got.log.size(); ++k) {
    ASSERT_EQ(got.log[k].motor_cmd, want.log[k].motor_cmd) << k;
    ASSERT_EQ(got.log[k].x.p_I, want.log[k].x.p_I) << k;
  }
}

TEST(VecSimulator, EachVehicleIsALoneSimulator) {
  // GIVEN 20 vehicles of the hardware-like scenario, each reseeded, on 2 threads, stepped at the
  // position level with the reference as setpoint WHEN compared with each flown alone THEN the
  // observations are the same to the bit, and the seeds make the vehicles differ.
  const Scenario s = LoadShipped("hardware_like", "pid", {"duration=0.5"});
  const std::size_t n = 20;
  auto make = [&](std::size_t i) {
    return std::make_unique<Simulator>(s.plant(), s.model(), s.reference(), Reseeded(s.sim(), 100 + i));
  };
  VecSimulator vec(n, make, InitialState(s), CommandLevel::kPosition, 2);
  std::vector<double> obs(n * kObservationSize), reward(n), actions(n * 4);
  std::vector<char> term(n), trunc(n);
  vec.Reset(obs.data());
  std::vector<std::unique_ptr<Simulator>> lone;
  for (std::size_t i = 0; i < n; ++i) {
    lone.push_back(make(i));
    ASSERT_TRUE(lone[i]->Reset(InitialState(s)) && lone[i]->Observe());
  }
  bool all_done = false;
  for (int step = 0; !all_done; ++step) {
    for (std::size_t i = 0; i < n; ++i) {
      const double* o = obs.data() + i * kObservationSize;
      for (int j = 0; j < 4; ++j) actions[4 * i + j] = j < 3 ? o[13 + j] : o[22];
    }
    vec.Step(actions.data(), obs.data(), reward.data(), reinterpret_cast<bool*>(term.data()),
             reinterpret_cast<bool*>(trunc.data()));
    all_done = true;
    for (std::size_t i = 0; i < n; ++i) {
      Simulator& l = *lone[i];
      const Command c{CommandLevel::kPosition, Eigen::Map<const Vector4d>(actions.data() + 4 * i)};
      if (!l.done() && l.Apply(c) && l.Advance()) l.Observe();
      double want[kObservationSize];
      WriteObservation(l, want);
      for (int j = 0; j < kObservationSize; ++j)
        ASSERT_TRUE(Same(want[j], obs[i * kObservationSize + j])) << "vehicle " << i << " step " << step << " obs " << j;
      all_done = all_done && l.done();
      EXPECT_EQ(static_cast<bool>(trunc[i]), l.done() && RanToEnd(l.result().status));
    }
  }
  EXPECT_NE(obs[0], obs[kObservationSize]) << "vehicles 0 and 1 flew the same noise";
  for (std::size_t i = 0; i < n; ++i) EXPECT_TRUE(trunc[i]) << i;
}

}  // namespace
}  // namespace mambosim
