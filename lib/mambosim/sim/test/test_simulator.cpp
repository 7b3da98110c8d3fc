// The engine one step at a time: a stepped run is Simulate's bit for bit, every command level
// flies (a trivial controller holds hover and follows a step), the attitude and position levels
// on the FCS's inner loops reproduce the built-in PID to the bit, and VecSimulator's vehicles are
// lone Simulators.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>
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

// One vehicle of `s` flown by LevelController at `level` through a VecSimulator (`o` its options,
// `vo` its integrator) for the scenario's duration: the true state at every instant, and how it ended.
struct VecFlight {
  std::vector<State> states;
  RunStatus status = RunStatus::kCompleted;
};
VecFlight FlyVec(const Scenario& s, const SimOptions& o, CommandLevel level, const VecOptions& vo) {
  VecSimulator vec(1, s.plant(), s.model(), s.reference(), o, 0, InitialState(s), level, vo);
  LevelController c(level, s);
  c.Reset();
  std::vector<double> obs(kObservationSize), state(kStateSize), reward(1);
  bool terminated = false, truncated = false;
  vec.Reset(obs.data());
  VecFlight f;
  for (long k = 0; !terminated && !truncated; ++k) {
    vec.States(state.data());
    State x;
    x.p_I = Eigen::Map<const Vector3d>(state.data());
    x.v_I = Eigen::Map<const Vector3d>(state.data() + 3);
    x.q_IB = Quaterniond(state[6], state[7], state[8], state[9]);
    x.w_B = Eigen::Map<const Vector3d>(state.data() + 10);
    x.rotor_speed = Eigen::Map<const Vector4d>(state.data() + 13);
    f.states.push_back(x);
    const double t = static_cast<double>(k) * o.ts;
    const FlatReference ref = EvaluateFlatReference(s.reference(), t, s.plant().gravity, o.reference_attitude);
    const Command cmd = c.StepCommand(t, x, ref);  // the estimate is the truth on these scenarios
    vec.Step(cmd.u.data(), obs.data(), reward.data(), &terminated, &truncated);
  }
  f.status = vec.status(0);
  return f;
}

struct Divergence {
  double position = 0.0;  // m, max over the flight of |p_a − p_b|
  double attitude = 0.0;  // rad, max of the rotation angle between q_a and q_b
};
Divergence Compare(const VecFlight& a, const VecFlight& b) {
  Divergence d;
  EXPECT_EQ(a.states.size(), b.states.size());
  for (std::size_t k = 0; k < std::min(a.states.size(), b.states.size()); ++k) {
    d.position = std::max(d.position, (a.states[k].p_I - b.states[k].p_I).norm());
    d.attitude = std::max(d.attitude, Minus(a.states[k].q_IB, b.states[k].q_IB).norm());
  }
  return d;
}

VecOptions Rk4(int substeps) {
  VecOptions vo;
  vo.integrator = VecIntegrator::kRk4;
  vo.substeps = substeps;
  vo.threads = 1;
  return vo;
}

VecOptions Cvode() {
  VecOptions vo;
  vo.threads = 1;
  return vo;
}

TEST(VecSimulatorRk4, FollowsCvodeAtEveryLevel) {
  // GIVEN hover, a 1 m step and the aggressive lemniscate (10 s each), flown at every command
  // level by the same outer loop WHEN integrated by the batched RK4 (default substeps) and by
  // CVODE at the shipped tolerances THEN both complete and their positions stay within 1 mm and
  // attitudes within 0.5 mrad of each other. (Measured ≤ 0.50 mm and 0.12 mrad: nearly all of it
  // CVODE's own error at its tolerances, see ConvergesAtFourthOrderToATightCvode.)
  constexpr double kPositionBound = 1e-3, kAttitudeBound = 5e-4;
  std::printf("%-22s %-13s %12s %12s\n", "scenario", "level", "max |dp| m", "max dθ rad");
  for (const std::string name : {"hover", "step_x", "lemniscate_aggressive"}) {
    const Scenario s = LoadShipped(name, "pid", {"duration=10"});
    for (std::size_t l = 0; l < CommandLevelNames().size(); ++l) {
      const auto level = static_cast<CommandLevel>(l);
      SCOPED_TRACE(name + " " + ToString(level));
      const VecFlight cvode = FlyVec(s, s.sim(), level, Cvode());
      const VecFlight rk4 = FlyVec(s, s.sim(), level, Rk4(kDefaultRk4Substeps));
      ASSERT_EQ(cvode.status, RunStatus::kCompleted);
      ASSERT_EQ(rk4.status, RunStatus::kCompleted);
      ASSERT_EQ(rk4.states.size(), 2001u);
      const Divergence d = Compare(rk4, cvode);
      std::printf("%-22s %-13s %12.3e %12.3e\n", name.c_str(), ToString(level), d.position, d.attitude);
      EXPECT_LT(d.position, kPositionBound);
      EXPECT_LT(d.attitude, kAttitudeBound);
    }
  }
}

TEST(VecSimulatorRk4, ConvergesAtFourthOrderToATightCvode) {
  // GIVEN the aggressive lemniscate (10 s) at the motor, thrust-rate and velocity levels (the
  // attitude, position and wrench levels fly what the motor level does, bit for bit), and as the
  // reference CVODE at rtol 1e-12, atol 1e-14, re-initialised at every control instant (where the
  // held command jumps; the shipped kContinue keeps its history across the jump and stalls ~7e-7 m
  // from the converged flight however tight its tolerances) WHEN flown with 1, 2, 4, 8, 16 RK4
  // steps per period THEN (a) against a 64-step RK4 flight each halving of the step cuts the
  // position error 14–20× (order 4: 16×), (b) against the tight CVODE, 1 → 2 steps cuts it > 10×
  // and every RK4 flight is closer to it than CVODE at the shipped tolerances is.
  const Scenario s = LoadShipped("lemniscate_aggressive", "pid", {"duration=10"});
  SimOptions tight = s.sim();
  tight.integration.cvode.rtol = 1e-12;
  tight.integration.cvode.atol = 1e-14;
  tight.integration.cvode.restart = CvodeRestart::kReinit;
  for (const CommandLevel level : {CommandLevel::kMotors, CommandLevel::kThrustRates, CommandLevel::kVelocity}) {
    SCOPED_TRACE(ToString(level));
    const VecFlight ref = FlyVec(s, tight, level, Cvode());
    const VecFlight fine = FlyVec(s, s.sim(), level, Rk4(64));
    const Divergence shipped = Compare(FlyVec(s, s.sim(), level, Cvode()), ref);
    std::printf("%-8s cvode (shipped) vs tight cvode: |dp| %.3e m, dθ %.3e rad; rk4x64 vs tight cvode: %.3e m\n",
                ToString(level), shipped.position, shipped.attitude, Compare(fine, ref).position);
    std::vector<double> self, cvode;
    for (const int k : {1, 2, 4, 8, 16}) {
      const VecFlight f = FlyVec(s, s.sim(), level, Rk4(k));
      const Divergence d = Compare(f, ref);
      self.push_back(Compare(f, fine).position);
      cvode.push_back(d.position);
      std::printf("%-8s rk4x%-2d vs tight cvode: |dp| %.3e m, dθ %.3e rad; vs rk4x64: |dp| %.3e m%s\n", ToString(level),
                  k, d.position, d.attitude, self.back(),
                  self.size() > 1 ? (" (ratio " + std::to_string(self[self.size() - 2] / self.back()) + ")").c_str() : "");
      EXPECT_LT(d.position, shipped.position / 100.0) << k;
    }
    for (std::size_t j = 1; j < self.size(); ++j) {
      EXPECT_GT(self[j - 1] / self[j], 14.0) << j;
      EXPECT_LT(self[j - 1] / self[j], 20.0) << j;
    }
    EXPECT_GT(cvode[0] / cvode[1], 10.0);
  }
}

TEST(VecSimulatorRk4, TheDelayLineAndTheStaticMapFollowCvode) {
  // An actuation delay of two periods, and the static map (τ_m = 0), on the step.
  for (const std::string set : {"actuator.delay_steps=2", "vehicle.motor_time_constant=0"}) {
    SCOPED_TRACE(set);
    const Scenario s = LoadShipped("step_x", "pid", {"duration=10", set});
    for (const CommandLevel level : {CommandLevel::kMotors, CommandLevel::kPosition}) {
      const VecFlight cvode = FlyVec(s, s.sim(), level, Cvode());
      const VecFlight rk4 = FlyVec(s, s.sim(), level, Rk4(kDefaultRk4Substeps));
      ASSERT_EQ(rk4.status, RunStatus::kCompleted);
      const Divergence d = Compare(rk4, cvode);
      std::printf("%s %s: max |dp| %.3e m, dθ %.3e rad\n", set.c_str(), ToString(level), d.position, d.attitude);
      EXPECT_LT(d.position, 5e-4);
      EXPECT_LT(d.attitude, 5e-4);
    }
  }
}

TEST(VecSimulatorRk4, ManyVehiclesOnTwoThreadsAreEachVehicleAlone) {
  // GIVEN 37 vehicles (two blocks and a part, split across 2 threads), each at the position level
  // with its own setpoint, and vehicle 5 given a NaN command at step 3 WHEN compared with each
  // vehicle flown alone THEN every observation and reward is the same to the bit, vehicle 5 ends
  // controller_failed and stays as it was, the others run on.
  const Scenario s = LoadShipped("hover", "pid", {"duration=0.5"});
  const std::size_t n = 37;
  VecOptions two = Rk4(2);
  two.threads = 2;
  VecSimulator vec(n, s.plant(), s.model(), s.reference(), s.sim(), 0, InitialState(s), CommandLevel::kPosition, two);
  std::vector<std::unique_ptr<VecSimulator>> lone;
  for (std::size_t i = 0; i < n; ++i)
    lone.push_back(std::make_unique<VecSimulator>(1, s.plant(), s.model(), s.reference(), s.sim(), 0, InitialState(s),
                                                  CommandLevel::kPosition, Rk4(2)));
  std::vector<double> obs(n * kObservationSize), reward(n), actions(n * 4), want(kObservationSize);
  std::vector<char> term(n), trunc(n);
  vec.Reset(obs.data());
  for (std::size_t i = 0; i < n; ++i) lone[i]->Reset(want.data());
  for (int step = 0; step < 101; ++step) {
    for (std::size_t i = 0; i < n; ++i) {
      const double d = 0.01 * static_cast<double>(i);
      actions[4 * i] = d, actions[4 * i + 1] = -d, actions[4 * i + 2] = -1.0 - d, actions[4 * i + 3] = d;
      if (i == 5 && step == 3) actions[4 * i] = std::nan("");
    }
    vec.Step(actions.data(), obs.data(), reward.data(), reinterpret_cast<bool*>(term.data()),
             reinterpret_cast<bool*>(trunc.data()));
    for (std::size_t i = 0; i < n; ++i) {
      double r;
      bool te, tr;
      lone[i]->Step(actions.data() + 4 * i, want.data(), &r, &te, &tr);
      for (int j = 0; j < kObservationSize; ++j)
        ASSERT_TRUE(Same(want[j], obs[i * kObservationSize + j])) << "vehicle " << i << " step " << step << " obs " << j;
      ASSERT_TRUE(Same(r, reward[i]));
      ASSERT_EQ(te, static_cast<bool>(term[i]));
      ASSERT_EQ(tr, static_cast<bool>(trunc[i]));
    }
  }
  EXPECT_EQ(vec.status(5), RunStatus::kControllerFailed);
  EXPECT_TRUE(term[5]);
  for (std::size_t i = 0; i < n; ++i) {
    if (i != 5) {
      EXPECT_TRUE(trunc[i]) << i;
    }
  }
  EXPECT_NE(obs[0], obs[kObservationSize]);
}

TEST(VecSimulatorRk4, EndsRunsAsCvodeDoes) {
  // Motors at their minimum: the vehicle falls and strikes the ground on both integrators at the
  // same instant; a run started below the ground ends at reset.
  const Scenario s = LoadShipped("hover", "pid", {"duration=5"});
  const VecFlight cvode_fall = [&] {
    VecSimulator vec(1, s.plant(), s.model(), s.reference(), s.sim(), 0, InitialState(s), CommandLevel::kMotors, Cvode());
    VecFlight f;
    std::vector<double> obs(kObservationSize), reward(1);
    bool te = false, tr = false;
    vec.Reset(obs.data());
    const Vector4d low = Vector4d::Constant(10.0);
    while (!te && !tr) {
      vec.Step(low.data(), obs.data(), reward.data(), &te, &tr);
      f.states.emplace_back();
    }
    f.status = vec.status(0);
    return f;
  }();
  VecSimulator vec(1, s.plant(), s.model(), s.reference(), s.sim(), 0, InitialState(s), CommandLevel::kMotors, Rk4(1));
  std::vector<double> obs(kObservationSize), reward(1);
  bool te = false, tr = false;
  vec.Reset(obs.data());
  std::size_t steps = 0;
  const Vector4d low = Vector4d::Constant(10.0);
  while (!te && !tr) {
    vec.Step(low.data(), obs.data(), reward.data(), &te, &tr);
    ++steps;
  }
  EXPECT_EQ(cvode_fall.status, RunStatus::kCrashed);
  EXPECT_EQ(vec.status(0), RunStatus::kCrashed);
  EXPECT_TRUE(te);
  EXPECT_EQ(steps, cvode_fall.states.size());
  // Stepping an ended vehicle leaves it as it is.
  const std::vector<double> before = obs;
  vec.Step(low.data(), obs.data(), reward.data(), &te, &tr);
  EXPECT_EQ(obs, before);

  State below = InitialState(s);
  below.p_I.z() = 0.5;
  VecSimulator under(3, s.plant(), s.model(), s.reference(), s.sim(), 0, below, CommandLevel::kMotors, Rk4(1));
  std::vector<double> obs3(3 * kObservationSize);
  under.Reset(obs3.data());
  EXPECT_EQ(under.status(2), RunStatus::kCrashed);
}

TEST(VecSimulatorRk4, RefusesWhatItDoesNotFly) {
  // The hardware-like scenario (onboard estimator on noisy sensors, wind, ground contact...) is
  // refused naming what the batched path lacks; so is a substep count below 1.
  const Scenario hw = LoadShipped("hardware_like", "pid");
  try {
    VecSimulator vec(4, hw.plant(), hw.model(), hw.reference(), hw.sim(), 0, InitialState(hw), CommandLevel::kWrench,
                     Rk4(1));
    FAIL() << "hardware_like accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("estimator.type"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("integrator cvode"), std::string::npos) << e.what();
  }
  const Scenario s = LoadShipped("hover", "pid");
  EXPECT_THROW(VecSimulator(4, s.plant(), s.model(), s.reference(), s.sim(), 0, InitialState(s), CommandLevel::kWrench,
                            Rk4(0)),
               std::invalid_argument);
  SimOptions windy = s.sim();
  windy.environment.wind = WindParams{};
  EXPECT_NE(BatchUnsupported(s.plant(), windy).find("wind"), std::string::npos);
  EXPECT_EQ(BatchUnsupported(s.plant(), s.sim()), "");
}

}  // namespace
}  // namespace mambosim
